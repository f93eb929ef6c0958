#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>
#include <Eigen/Dense>

#include "hps/io/scenario_error.hpp"

namespace hps::io {

// Typed, checked access to one table of a scenario file. Every read names
// the key's full path in its error, and finish() rejects keys nobody read
// (a misspelt key is an error, not a silent default).
class TomlSection {
 public:
  TomlSection(const toml::table& table, std::string path, std::string file);

  const std::string& path() const { return path_; }
  const toml::table& table() const { return table_; }
  bool has(const std::string& key) const {
    asked_.insert(key);
    return table_.contains(key);
  }
  std::vector<std::string> keys() const;
  bool is_string(const std::string& key) const {
    const toml::node* node = table_.get(key);
    return node && node->is_string();
  }

  double number(const std::string& key);
  std::optional<double> optional_number(const std::string& key);
  std::int64_t integer(const std::string& key);
  std::optional<std::int64_t> optional_integer(const std::string& key);
  // An integer that fits an int (the settings' ranges are their own
  // validate()'s; this only keeps a huge value from wrapping around).
  int int_value(const std::string& key);
  std::optional<int> optional_int(const std::string& key);
  std::string string(const std::string& key);
  std::optional<std::string> optional_string(const std::string& key);
  std::optional<bool> optional_boolean(const std::string& key);
  // An array of numbers.
  Eigen::VectorXd vector(const std::string& key);
  // A square matrix given as rows ([[..], [..]]) or as its diagonal ([..]).
  Eigen::MatrixXd matrix_or_diagonal(const std::string& key);
  // One integer for all, or one per entry.
  std::vector<int> integers(const std::string& key);

  TomlSection section(const std::string& key);
  std::optional<TomlSection> optional_section(const std::string& key);

  // The value of a required key, for readers of their own value types.
  const toml::node& node(const std::string& key) { return require(key); }
  // Marks a key as read without reading it (its caller handles it).
  void accept(const std::string& key) {
    asked_.insert(key);
    used_.insert(key);
  }
  // Throws for every key that was not read.
  void finish() const;

  // Throws ScenarioError for `key` (or the table itself when empty).
  [[noreturn]] void fail(const std::string& key, const std::string& expectation) const;
  std::string full_key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }
  int line_of(const std::string& key) const;

 private:
  const toml::node& require(const std::string& key);

  const toml::table& table_;
  std::string path_;
  std::string file_;
  std::set<std::string> used_;
  mutable std::set<std::string> asked_;  // every key looked for, for the unknown-key message
};

}  // namespace hps::io
