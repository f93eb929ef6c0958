// Scenarios for Python: read from TOML text by the engine's reader (the same
// errors as the program's), and edited as TOML, so that every check stays
// the reader's.

#include "tools/python/bindings.hpp"

#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

#include "hps/io/scenario_file.hpp"
#include "hps/io/scenario_json.hpp"
#include "hps/models/registry.hpp"

namespace hps::python {
namespace {

// A Python value as a TOML node: bool, int, float, str, lists and dicts of them.
std::unique_ptr<toml::node> to_toml(const py::handle& value, const std::string& key) {
  if (py::isinstance<py::bool_>(value)) return std::make_unique<toml::value<bool>>(value.cast<bool>());
  if (py::isinstance<py::int_>(value)) return std::make_unique<toml::value<std::int64_t>>(value.cast<std::int64_t>());
  if (py::isinstance<py::float_>(value)) return std::make_unique<toml::value<double>>(value.cast<double>());
  if (py::isinstance<py::str>(value)) return std::make_unique<toml::value<std::string>>(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    auto table = std::make_unique<toml::table>();
    for (const auto& [k, v] : value.cast<py::dict>()) {
      const std::string name = py::str(k);
      table->insert_or_assign(name, std::move(*to_toml(v, key + "." + name)));
    }
    return table;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    auto array = std::make_unique<toml::array>();
    for (const auto& v : value) array->push_back(std::move(*to_toml(v, key)));
    return array;
  }
  throw std::invalid_argument(key + ": cannot be set to a Python " +
                              std::string(py::str(value.get_type().attr("__name__"))) +
                              " (expected bool, int, float, str, or a list or dict of them)");
}

}  // namespace

Scenario::Scenario(std::string text_in, std::string source_in)
    : text(std::move(text_in)),
      source(std::move(source_in)),
      scenario(io::parse_scenario(text, source, models::builtin_models())) {}

std::string with_setting(const std::string& text, const std::string& source, const std::string& dotted_key,
                         const py::handle& value) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw io::ScenarioError(source, static_cast<int>(e.source().begin.line), "",
                            "not valid TOML: " + std::string(e.description()));
  }
  toml::table* table = &root;
  std::istringstream parts(dotted_key);
  std::vector<std::string> names;
  for (std::string part; std::getline(parts, part, '.');) names.push_back(part);
  if (names.empty()) throw std::invalid_argument("an empty key");
  for (std::size_t i = 0; i + 1 < names.size(); ++i) {
    toml::node* child = table->get(names[i]);
    if (!child) child = &table->insert_or_assign(names[i], toml::table{}).first->second;
    table = child->as_table();
    if (!table) throw std::invalid_argument(dotted_key + ": " + names[i] + " is not a table");
  }
  if (value.is_none()) {
    table->erase(names.back());
  } else {
    table->insert_or_assign(names.back(), std::move(*to_toml(value, dotted_key)));
  }
  std::ostringstream out;
  out << root << '\n';
  return out.str();
}

void bind_scenario(py::module_& m) {
  py::class_<Scenario, std::shared_ptr<Scenario>>(m, "Scenario")
      .def(py::init<std::string, std::string>(), py::arg("text"), py::arg("source"))
      .def_readonly("text", &Scenario::text)
      .def_readonly("source", &Scenario::source)
      .def("settings_json", [](const Scenario& s) { return io::scenario_json(s.scenario).dump(); })
      .def_property_readonly("model", [](const Scenario& s) { return s.scenario.model->info().name; })
      .def_property_readonly("quantities", [](const Scenario& s) { return s.scenario.quantity_names(); })
      .def_property_readonly("parameters", [](const Scenario& s) { return s.scenario.model->info().parameter_names; })
      .def_property_readonly("uncertain",
                             [](const Scenario& s) {
                               std::vector<std::string> names;
                               for (const auto& u : s.scenario.uncertain) names.push_back(u.name);
                               return names;
                             })
      .def_property_readonly("warnings", [](const Scenario& s) { return s.scenario.warnings; });
  m.def("with_setting", &with_setting, py::arg("text"), py::arg("source"), py::arg("key"), py::arg("value"),
        "The scenario text with one setting (a dotted key) replaced; None removes it.");
}

}  // namespace hps::python
