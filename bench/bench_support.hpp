#pragma once

// What every hps benchmark shares: the solver backends to compare, the
// shipped scenario files, and the "report medians" convention.

#include <string>
#include <string_view>
#include <vector>

#include <benchmark/benchmark.h>

#include "hps/io/scenario_file.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/mpc_options.hpp"
#include "hps/uq/study/scenario.hpp"
#include "hps/models/registry.hpp"

namespace hps::bench {

// Every benchmark that runs a solver runs once per backend in this list, side
// by side (the backend's name is part of the benchmark's name).
inline const std::vector<mpc::SolverKind> kBackends = {mpc::SolverKind::Slsqp, mpc::SolverKind::Sqp};

// The two benchmark systems of docs/scenarios.md, read from the files hps ships.
struct ScenarioFile {
  const char* name;  // in benchmark names
  const char* file;  // under models/
};
inline constexpr ScenarioFile kScenarioFiles[] = {{"cstr", "cstr_paper.toml"}, {"vdp", "vdp_paper.toml"}};

// Throws io::ScenarioError if the file does not load: a benchmark of a
// scenario that does not exist should not run at all.
inline uq::Scenario load(const ScenarioFile& f) {
  return io::load_scenario(std::string(HPS_SOURCE_DIR) + "/models/" + f.file, models::builtin_models());
}

// The scenario with its solver replaced by `backend` (the file names one).
inline uq::Scenario with_backend(uq::Scenario scenario, mpc::SolverKind backend) {
  scenario.mpc.solver = backend;
  return scenario;
}

// The scenario's nominal closed loop (θ at the means), the reference the
// single-solve benchmarks take their states and iteration counts from.
inline mpc::ClosedLoopResult nominal_closed_loop(const uq::Scenario& s) {
  mpc::ClosedLoop loop(s.model, s.problem, s.mpc);
  return loop.run(s.nominal_theta);
}

// Medians: each benchmark runs `repetitions` times and reports only the
// aggregates (mean, median, stddev, cv). A --benchmark_repetitions flag on the
// command line overrides the per-benchmark default (a value set in code would
// otherwise win over the flag).
namespace detail {
inline bool& repetitions_from_command_line() {
  static bool given = false;
  return given;
}
}  // namespace detail

// Call before benchmark::Initialize (which removes the flags it knows).
inline void note_command_line(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]).starts_with("--benchmark_repetitions")) detail::repetitions_from_command_line() = true;
  }
}

inline benchmark::internal::Benchmark* report_medians(benchmark::internal::Benchmark* b, int repetitions) {
  if (!detail::repetitions_from_command_line()) b->Repetitions(repetitions);
  return b->ReportAggregatesOnly(true);
}

// The usual main(), for the binaries that register their benchmarks in code.
template <class Register>
int run_main(int argc, char** argv, Register register_benchmarks) {
  note_command_line(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_benchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace hps::bench
