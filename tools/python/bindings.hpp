#pragma once

// The parts of the _hps extension module (one file per concept), and the
// objects they share.

#include <memory>
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"
#include "hps/uq/analysis/surrogate_analysis.hpp"

namespace hps::python {

namespace py = pybind11;

// A scenario as Python holds it: its TOML text and where it came from (what
// pickling keeps), and the engine's reading of them.
struct Scenario {
  Scenario(std::string text, std::string source);
  std::string text, source;
  uq::Scenario scenario;
};

// A finished study: everything its tables are made of. Arrays handed to
// Python point into it and keep it alive.
struct StudyResult {
  uq::Scenario scenario;
  std::string scenario_text;
  uq::RunOptions options;
  uq::Result result;
  uq::RunSummary summary;
  std::optional<uq::SurrogateAnalysis> surrogate;
  std::string folder;  // where its files were written, or empty
};

// The scenario text with one setting replaced (Scenario.set in Python).
std::string with_setting(const std::string& text, const std::string& source, const std::string& dotted_key,
                         const py::handle& value);

void bind_scenario(py::module_& m);
void bind_result(py::module_& m);
void bind_run(py::module_& m);
void bind_risk(py::module_& m);

}  // namespace hps::python
