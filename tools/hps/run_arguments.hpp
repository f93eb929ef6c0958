#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/uq/run_options.hpp"
#include "engine/uq/scenario.hpp"

namespace hps::cli {

// The study options every study command shares (run, compare, converge),
// as given on the command line; unset ones keep the scenario's values.
struct StudyArguments {
  std::string method, order, grid, level, samples, seed, sampling, threads, solver;
  std::vector<int> points;
  bool progress = true;

  void add_to(CLI::App& command, bool with_method_options);
  // The scenario's study settings with these overrides applied.
  uq::RunOptions apply(const uq::Scenario& scenario) const;
};

}  // namespace hps::cli
