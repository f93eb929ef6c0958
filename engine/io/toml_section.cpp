#include "hps/io/toml_section.hpp"

#include <limits>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace hps::io {
namespace {

std::string type_of(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

// Levenshtein distance, for telling a missing key from a misspelt one.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

TomlSection::TomlSection(const toml::table& table, std::string path, std::string file)
    : table_(table), path_(std::move(path)), file_(std::move(file)) {}

std::vector<std::string> TomlSection::keys() const {
  std::vector<std::string> out;
  for (const auto& [key, value] : table_) out.emplace_back(key.str());
  return out;
}

int TomlSection::line_of(const std::string& key) const {
  if (const toml::node* node = table_.get(key)) return static_cast<int>(node->source().begin.line);
  return static_cast<int>(table_.source().begin.line);
}

void TomlSection::fail(const std::string& key, const std::string& expectation) const {
  throw ScenarioError(file_, line_of(key), key.empty() ? path_ : full_key(key), expectation);
}

const toml::node& TomlSection::require(const std::string& key) {
  used_.insert(key);
  asked_.insert(key);
  const toml::node* node = table_.get(key);
  if (!node) {
    // A misspelt required key would otherwise be reported only as missing,
    // its own line never shown: the unknown-key check comes after.
    const std::size_t close = key.size() >= 8 ? 2 : 1;
    for (const auto& [other, value] : table_) {
      const std::string name(other.str());
      if (key.size() >= 3 && !used_.count(name) && edit_distance(key, name) <= close) {
        fail(key, "missing (required); line " + std::to_string(value.source().begin.line) + " has '" + name +
                      "', not a key here: a misspelling?");
      }
    }
    fail(key, "missing (required)");
  }
  return *node;
}

double TomlSection::number(const std::string& key) {
  const toml::node& node = require(key);
  if (!node.is_number()) fail(key, "expected a number, got " + type_of(node));
  const double value = *node.value<double>();
  if (!std::isfinite(value)) fail(key, "expected a finite number");
  return value;
}

std::optional<double> TomlSection::optional_number(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return number(key);
}

std::int64_t TomlSection::integer(const std::string& key) {
  const toml::node& node = require(key);
  if (!node.is_integer()) fail(key, "expected an integer, got " + type_of(node));
  return *node.value<std::int64_t>();
}

std::optional<std::int64_t> TomlSection::optional_integer(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return integer(key);
}

int TomlSection::int_value(const std::string& key) {
  const std::int64_t value = integer(key);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    fail(key, "expected an integer in [" + std::to_string(std::numeric_limits<int>::min()) + ", " +
                  std::to_string(std::numeric_limits<int>::max()) + "], got " + std::to_string(value));
  }
  return static_cast<int>(value);
}

std::optional<int> TomlSection::optional_int(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return int_value(key);
}

std::string TomlSection::string(const std::string& key) {
  const toml::node& node = require(key);
  if (!node.is_string()) fail(key, "expected a string, got " + type_of(node));
  return std::string(*node.value<std::string_view>());
}

std::optional<std::string> TomlSection::optional_string(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return string(key);
}

std::optional<bool> TomlSection::optional_boolean(const std::string& key) {
  if (!has(key)) return std::nullopt;
  const toml::node& node = require(key);
  if (!node.is_boolean()) fail(key, "expected true or false, got " + type_of(node));
  return *node.value<bool>();
}

Eigen::VectorXd TomlSection::vector(const std::string& key) {
  const toml::node& node = require(key);
  const toml::array* array = node.as_array();
  if (!array) fail(key, "expected an array of numbers, got " + type_of(node));
  Eigen::VectorXd v(static_cast<Eigen::Index>(array->size()));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& entry = *array->get(i);
    if (!entry.is_number()) fail(key, "expected an array of numbers, entry " + std::to_string(i + 1) + " is " + type_of(entry));
    v(static_cast<Eigen::Index>(i)) = *entry.value<double>();
    if (!std::isfinite(v(static_cast<Eigen::Index>(i)))) fail(key, "expected finite numbers");
  }
  return v;
}

Eigen::MatrixXd TomlSection::matrix_or_diagonal(const std::string& key) {
  const toml::node& node = require(key);
  const toml::array* array = node.as_array();
  if (!array || array->empty()) fail(key, "expected a diagonal [a, b, ...] or a square matrix [[...], [...]]");
  if (!array->get(0)->is_array()) return vector(key).asDiagonal();
  const auto n = static_cast<Eigen::Index>(array->size());
  Eigen::MatrixXd m(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const toml::array* row = array->get(static_cast<std::size_t>(i))->as_array();
    if (!row || static_cast<Eigen::Index>(row->size()) != n) {
      fail(key, "expected a square matrix: row " + std::to_string(i + 1) + " does not have " + std::to_string(n) + " numbers");
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const toml::node& entry = *row->get(static_cast<std::size_t>(j));
      if (!entry.is_number()) fail(key, "expected numbers in the matrix, got " + type_of(entry));
      m(i, j) = *entry.value<double>();
    }
  }
  return m;
}

std::vector<int> TomlSection::integers(const std::string& key) {
  const toml::node& node = require(key);
  const auto checked = [&](const toml::node& entry) {
    if (!entry.is_integer()) fail(key, "expected an integer or an array of integers, got " + type_of(entry));
    const auto v = *entry.value<std::int64_t>();
    if (v < 1 || v > 1000000) fail(key, "expected integers in [1, 1e6]");
    return static_cast<int>(v);
  };
  if (const toml::array* array = node.as_array()) {
    if (array->empty()) fail(key, "expected at least one integer");
    std::vector<int> out;
    for (const auto& entry : *array) out.push_back(checked(entry));
    return out;
  }
  return {checked(node)};
}

TomlSection TomlSection::section(const std::string& key) {
  const toml::node& node = require(key);
  const toml::table* table = node.as_table();
  if (!table) fail(key, "expected a table [" + full_key(key) + "], got " + type_of(node));
  return TomlSection(*table, full_key(key), file_);
}

std::optional<TomlSection> TomlSection::optional_section(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return section(key);
}

void TomlSection::finish() const {
  for (const auto& [key, value] : table_) {
    const std::string name(key.str());
    if (used_.count(name)) continue;
    std::string known;
    for (const auto& k : asked_) {
      if (!known.empty()) known += ", ";
      known += k;
    }
    throw ScenarioError(file_, static_cast<int>(key.source().begin.line), full_key(name),
                        known.empty() ? std::string("unknown key") : "unknown key (expected one of: " + known + ")");
  }
}

}  // namespace hps::io
