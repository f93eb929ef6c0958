#include "hps/io/equation_model_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "hps/io/expression_parser.hpp"
#include "hps/io/toml_string_position.hpp"
#include "hps/mpc/equation_model.hpp"
#include "hps/mpc/steady_state.hpp"

namespace hps::io {
namespace {

enum class Kind { State, Input, Parameter, Constant, Intermediate };

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::State: return "state";
    case Kind::Input: return "input";
    case Kind::Parameter: return "parameter";
    case Kind::Constant: return "constant";
    case Kind::Intermediate: return "intermediate";
  }
  return "name";
}

std::string with_article(Kind k) {
  return std::string(k == Kind::Input || k == Kind::Intermediate ? "an " : "a ") + kind_name(k);
}

struct Symbol {
  Kind kind = Kind::Constant;
  int line = 0;
  std::optional<double> constant;  // a constant, or an intermediate made of constants only
  int index = -1;                  // the symbol number otherwise
  bool involves_input = false;
};

bool is_identifier(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}


// A table's keys in the order the file gives them (toml++ keeps them
// sorted), because constants and intermediates may use only earlier ones.
std::vector<std::string> in_file_order(const toml::table& table) {
  std::vector<std::pair<std::pair<int, int>, std::string>> keyed;
  for (const auto& [key, value] : table) {
    const auto& begin = key.source().begin;
    keyed.push_back({{static_cast<int>(begin.line), static_cast<int>(begin.column)}, std::string(key.str())});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::string> out;
  for (auto& k : keyed) out.push_back(std::move(k.second));
  return out;
}

class EquationReader {
 public:
  EquationReader(TomlSection& model, std::string_view document, std::vector<std::string>& warnings)
      : model_(model), document_(document), warnings_(warnings) {}

  std::shared_ptr<const mpc::Model> read() {
    info_.name = model_.string("name");
    info_.description = model_.optional_string("description").value_or("equation model");
    info_.time_unit = model_.optional_string("time_unit").value_or("s");
    const bool newton_target = model_.has("target");
    read_states(newton_target);
    read_inputs();
    read_parameters();
    note_later_names("constants");
    note_later_names("intermediates");
    read_constants();
    read_intermediates();
    system_.equations = read_outputs("equations", Kind::State, info_.state_names, all_symbols(), "equation");
    if (model_.has("steady_input")) {
      system_.steady_inputs = read_outputs("steady_input", Kind::Input, info_.input_names, steady_symbols(),
                                           "steady-input expression");
    }
    system_.info = info_;
    std::shared_ptr<const mpc::EquationModel> model;
    try {
      model = std::make_shared<mpc::EquationModel>(system_);
    } catch (const std::invalid_argument& e) {
      model_.fail("", e.what());
    }
    if (newton_target) model = find_target(*model);
    return model;
  }

 private:
  // The inline tables of an array key (states = [{...}, {...}]).
  template <class Read>
  void read_list(const std::string& key, const char* what, Read read) {
    const toml::node& node = model_.node(key);
    const toml::array* array = node.as_array();
    if (!array || array->empty()) {
      model_.fail(key, std::string("expected an array of ") + what + ", e.g. [{ name = \"x\", ... }, ...]");
    }
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::table* table = array->get(i)->as_table();
      if (!table) model_.fail(key, "entry " + std::to_string(i + 1) + " is not a table { name = ..., ... }");
      TomlSection entry(*table, model_.full_key(key) + "[" + std::to_string(i + 1) + "]", model_.file());
      read(entry);
      entry.finish();
    }
  }

  void read_states(bool newton_target) {
    std::vector<double> targets, lower, upper;
    read_list("states", "states", [&](TomlSection& e) {
      define(e, "name", Kind::State, static_cast<int>(info_.state_names.size()));
      info_.state_units.push_back(e.optional_string("unit").value_or(""));
      if (newton_target && e.has("target")) {
        e.fail("target", "given here and found by [model.target] as well: keep one");
      }
      if (!newton_target) {
        if (!e.has("target")) e.fail("target", "missing (required unless [model.target] finds the target by Newton)");
        targets.push_back(e.number("target"));
      }
      lower.push_back(e.number("lower"));
      upper.push_back(e.number("upper"));
    });
    const auto n = static_cast<Eigen::Index>(info_.state_names.size());
    info_.target_state = newton_target ? Eigen::VectorXd(Eigen::VectorXd::Zero(n))
                                        : Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(targets.data(), n));
    info_.state_lower = Eigen::Map<Eigen::VectorXd>(lower.data(), n);
    info_.state_upper = Eigen::Map<Eigen::VectorXd>(upper.data(), n);
  }

  void read_inputs() {
    std::vector<double> lower, upper;
    const int nx = info_.nx();
    read_list("inputs", "inputs", [&](TomlSection& e) {
      define(e, "name", Kind::Input, nx + static_cast<int>(info_.input_names.size()));
      info_.input_units.push_back(e.optional_string("unit").value_or(""));
      lower.push_back(e.number("lower"));
      upper.push_back(e.number("upper"));
    });
    const auto n = static_cast<Eigen::Index>(info_.input_names.size());
    info_.input_lower = Eigen::Map<Eigen::VectorXd>(lower.data(), n);
    info_.input_upper = Eigen::Map<Eigen::VectorXd>(upper.data(), n);
  }

  void read_parameters() {
    std::vector<double> nominal;
    const int base = info_.nx() + info_.nu();
    if (!model_.has("parameters")) {
      info_.nominal_parameters.resize(0);
      return;
    }
    read_list("parameters", "parameters", [&](TomlSection& e) {
      define(e, "name", Kind::Parameter, base + static_cast<int>(info_.parameter_names.size()));
      info_.parameter_units.push_back(e.optional_string("unit").value_or(""));
      nominal.push_back(e.number("nominal"));
    });
    info_.nominal_parameters =
        Eigen::Map<Eigen::VectorXd>(nominal.data(), static_cast<Eigen::Index>(nominal.size()));
  }

  // A name from an entry's `name` key, checked and entered in the table.
  void define(TomlSection& e, const std::string& key, Kind kind, int index) {
    const std::string name = e.string(key);
    enter(name, kind, index, std::nullopt, e.line_of(key), [&](const std::string& why) { e.fail(key, why); });
    std::vector<std::string>& names = kind == Kind::State   ? info_.state_names
                                      : kind == Kind::Input ? info_.input_names
                                                            : info_.parameter_names;
    names.push_back(name);
  }

  template <class Fail>
  void enter(const std::string& name, Kind kind, int index, std::optional<double> constant, int line, Fail fail) {
    if (!is_identifier(name)) {
      fail("expected a name of letters, digits and '_' that starts with a letter or '_', got " + io::quoted(name));
    }
    if (expr::find_function(name)) fail(io::quoted(name) + " is the name of a function");
    if (const auto it = symbols_.find(name); it != symbols_.end()) {
      fail(io::quoted(name) + " is defined twice: it is already the " + kind_name(it->second.kind) + " on line " +
           std::to_string(it->second.line));
    }
    Symbol s{kind, line, constant, index, kind == Kind::Input};
    if (index >= 0) {
      if (static_cast<int>(involves_input_.size()) <= index) involves_input_.resize(static_cast<std::size_t>(index) + 1);
      s.involves_input = s.involves_input || involves_input_[static_cast<std::size_t>(index)];
      involves_input_[static_cast<std::size_t>(index)] = s.involves_input;
    }
    symbols_[name] = s;
    later_.erase(name);
  }

  void note_later_names(const std::string& key) {
    if (!model_.table().contains(key)) return;
    const toml::table* table = model_.table().get(key)->as_table();
    if (!table) return;
    for (const auto& [k, v] : *table) later_[std::string(k.str())] = static_cast<int>(k.source().begin.line);
  }

  std::optional<SymbolMeaning> later(std::string_view name) const {
    const auto it = later_.find(std::string(name));
    if (it == later_.end()) return std::nullopt;
    return SymbolMeaning{std::nullopt, -1,
                         io::quoted(name) + " is not defined before this point (it is defined on line " +
                             std::to_string(it->second) + "): constants and intermediates may use only those above them"};
  }

  SymbolLookup all_symbols() const {
    return [this](std::string_view name) -> std::optional<SymbolMeaning> {
      const auto it = symbols_.find(std::string(name));
      if (it == symbols_.end()) return later(name);
      return SymbolMeaning{it->second.constant, it->second.index, {}};
    };
  }

  SymbolLookup constant_symbols() const {
    return [this](std::string_view name) -> std::optional<SymbolMeaning> {
      const auto it = symbols_.find(std::string(name));
      if (it == symbols_.end()) return later(name);
      if (it->second.kind != Kind::Constant) {
        return SymbolMeaning{std::nullopt, -1,
                             "a constant cannot use the " + std::string(kind_name(it->second.kind)) + " " +
                                 io::quoted(name) + " (an expression of states, inputs or parameters belongs under "
                                                "[model.intermediates])"};
      }
      return SymbolMeaning{it->second.constant, -1, {}};
    };
  }

  // u_s(θ) holds at the target: the states stand for the target, and no
  // input may enter (directly or through an intermediate).
  SymbolLookup steady_symbols() const {
    return [this](std::string_view name) -> std::optional<SymbolMeaning> {
      const auto it = symbols_.find(std::string(name));
      if (it == symbols_.end()) return std::nullopt;
      if (it->second.involves_input) {
        const std::string why =
            it->second.kind == Kind::Input ? "the input " + io::quoted(name)
                                           : "the intermediate " + io::quoted(name) + ", which involves an input";
        return SymbolMeaning{std::nullopt, -1, "the steady input u_s(theta) cannot depend on " + why};
      }
      return SymbolMeaning{it->second.constant, it->second.index, {}};
    };
  }

  // One expression: a string value, parsed with `lookup`; errors and
  // warnings point at the line and column inside the string.
  expr::Expression expression(TomlSection& section, const std::string& key, const SymbolLookup& lookup) {
    const toml::node& node = section.node(key);
    const auto text = node.value<std::string_view>();
    if (!text || !node.is_string()) section.fail(key, "expected an expression in a string, e.g. \"k * x\"");
    const auto& begin = node.source().begin;
    const SourcePoint start{static_cast<int>(begin.line), static_cast<int>(begin.column)};
    try {
      ParsedExpression parsed = parse_expression(*text, lookup);
      for (const ExpressionWarning& w : parsed.warnings) {
        const SourcePoint at = string_character_position(document_, start, w.offset);
        warnings_.push_back(section.file() + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) + ": " +
                            section.full_key(key) + ": " + w.message);
      }
      return std::move(parsed.expression);
    } catch (const ExpressionError& e) {
      const SourcePoint at = string_character_position(document_, start, e.offset());
      throw ScenarioError(section.file(), at.line, at.column, section.full_key(key), e.what());
    }
  }

  void read_constants() {
    auto section = model_.optional_section("constants");
    if (!section) return;
    for (const std::string& name : in_file_order(section->table())) {
      const toml::node& node = section->node(name);
      double value = 0.0;
      if (node.is_number()) {
        value = section->number(name);  // rejects inf and nan
      } else if (node.is_string()) {
        value = *expression(*section, name, constant_symbols()).constant();
      } else {
        section->fail(name, "expected a number or an expression of earlier constants in a string");
      }
      enter(name, Kind::Constant, -1, value, section->line_of(name),
            [&](const std::string& why) { section->fail(name, why); });
    }
    section->finish();
  }

  void read_intermediates() {
    auto section = model_.optional_section("intermediates");
    if (!section) return;
    const int base = info_.nx() + info_.nu() + info_.ntheta();
    for (const std::string& name : in_file_order(section->table())) {
      expr::Expression e = expression(*section, name, all_symbols());
      const auto fail = [&](const std::string& why) { section->fail(name, why); };
      if (const auto c = e.constant()) {
        enter(name, Kind::Intermediate, -1, *c, section->line_of(name), fail);
      } else if (const auto a = e.alias()) {
        enter(name, Kind::Intermediate, *a, std::nullopt, section->line_of(name), fail);
      } else {
        const int index = base + static_cast<int>(system_.intermediates.size());
        bool uses_input = false;
        for (const expr::ExpressionStep& step : e.steps) {
          if (step.operation == expr::Operation::Push) {
            uses_input = uses_input || involves_input_[static_cast<std::size_t>(step.symbol)];
          }
        }
        if (static_cast<int>(involves_input_.size()) <= index) involves_input_.resize(static_cast<std::size_t>(index) + 1);
        involves_input_[static_cast<std::size_t>(index)] = uses_input;
        enter(name, Kind::Intermediate, index, std::nullopt, section->line_of(name), fail);
        system_.intermediates.push_back(std::move(e));
      }
    }
    section->finish();
  }

  // One expression per state (or input), keyed by its name.
  std::vector<expr::Expression> read_outputs(const std::string& key, Kind kind, const std::vector<std::string>& names,
                                            const SymbolLookup& lookup, const char* what) {
    TomlSection section = model_.section(key);
    for (const std::string& k : section.keys()) {
      if (std::find(names.begin(), names.end(), k) != names.end()) continue;
      const auto it = symbols_.find(k);
      std::string known;
      for (const auto& n : names) known += " " + n;
      section.fail(k, "no " + std::string(kind_name(kind)) + " is named " + io::quoted(k) +
                          (it != symbols_.end() ? " (" + io::quoted(k) + " is " + with_article(it->second.kind) + ")" : "") +
                          "; the " + kind_name(kind) + "s are:" + known);
    }
    std::vector<expr::Expression> out;
    for (const std::string& n : names) {
      if (!section.has(n)) section.fail("", "the " + std::string(kind_name(kind)) + " " + io::quoted(n) + " has no " + what);
      out.push_back(expression(section, n, lookup));
    }
    section.finish();
    return out;
  }

  // [model.target]: the target is the steady state F(x, input, θ̄) = 0 that
  // Newton's method reaches from `start`, at the nominal parameters.
  std::shared_ptr<const mpc::EquationModel> find_target(const mpc::EquationModel& provisional) {
    TomlSection t = model_.section("target");
    const Eigen::VectorXd input = t.vector("input"), start = t.vector("start");
    if (input.size() != info_.nu()) t.fail("input", "expected " + std::to_string(info_.nu()) + " numbers, one per input");
    if (start.size() != info_.nx()) t.fail("start", "expected " + std::to_string(info_.nx()) + " numbers, one per state");
    t.finish();
    try {
      const Eigen::VectorXd target = mpc::find_steady_state(provisional, input, info_.nominal_parameters, start);
      return std::make_shared<mpc::EquationModel>(provisional.with_target(target));
    } catch (const std::invalid_argument& e) {
      t.fail("start", e.what());
    }
  }

  TomlSection& model_;
  std::string_view document_;
  std::vector<std::string>& warnings_;
  mpc::ModelInfo info_;
  mpc::EquationSystem system_;
  std::map<std::string, Symbol> symbols_;
  std::map<std::string, int> later_;  // constants and intermediates not read yet, with their lines
  std::vector<bool> involves_input_;  // by symbol number
};

}  // namespace

bool defines_equation_model(const TomlSection& model) { return model.table().contains("equations"); }

std::shared_ptr<const mpc::Model> read_equation_model(TomlSection& model, std::string_view document,
                                                      std::vector<std::string>& warnings) {
  return EquationReader(model, document, warnings).read();
}

}  // namespace hps::io
