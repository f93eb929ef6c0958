#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "hps/mpc/mpc_options.hpp"
#include "hps/uq/run_options.hpp"
#include "hps/uq/scenario.hpp"

namespace hps::cli {

// The study options every study command shares (run, compare, converge),
// as given on the command line; unset ones keep the scenario's values.
struct StudyArguments {
  std::optional<uq::Method> method;
  std::optional<int> order, level, threads, points_along, points_across;
  // --kinks, --regression and --tolerance choose an algorithm, --max-runs
  // alone the automatic choice; none of them keeps the scenario's.
  bool kinks = false, regression = false, control_variate = false;
  std::optional<uq::GpcAlgorithm> algorithm;
  std::optional<uq::Sampling> design;
  std::optional<int> max_degree;
  std::optional<uq::GridKind> grid;
  std::vector<int> points;
  std::optional<long long> samples, max_runs;
  std::optional<double> tolerance;
  std::optional<std::uint64_t> seed;
  std::optional<uq::Sampling> sampling;
  std::optional<mpc::SolverKind> solver;
  bool progress = true;  // --no-progress clears it; the command then sets no observer

  void add_to(CLI::App& command, bool with_method_options);
  // The scenario's study settings with these overrides applied.
  uq::RunOptions apply(const uq::Scenario& scenario) const;
};

}  // namespace hps::cli
