// One nominal closed loop per scenario and backend: mpc::ClosedLoop::run at θ
// = the means (what `hps simulate` runs), K + 1 MPC solves and K plant
// intervals. The ClosedLoop (controller, optimizer, plant) is built once,
// outside the timed region, as a worker of a study builds it once.

#include <algorithm>
#include <stdexcept>
#include <string>

#include "bench/bench_support.hpp"

namespace {

void closed_loop(benchmark::State& state, const hps::uq::Scenario& s) {
  hps::mpc::ClosedLoop loop(s.model, s.problem, s.mpc);
  hps::mpc::ClosedLoopResult r;
  double solves = 0, iterations = 0, qp_iterations = 0, retries = 0, failed = 0, solve_seconds = 0;
  int max_iterations = 0;
  for (auto _ : state) {
    r = loop.run(s.nominal_theta);
    solves += r.summary.solves();
    iterations += r.summary.total_iterations();
    qp_iterations += static_cast<double>(r.summary.total_qp_iterations());
    retries += r.summary.retries();
    failed += r.failed;
    solve_seconds += r.summary.total_seconds();
    max_iterations = std::max(max_iterations, r.summary.max_iterations());
  }
  if (r.failed) state.SkipWithError(("the nominal closed loop failed: " + r.failure).c_str());
  using benchmark::Counter;
  state.counters["solves"] = Counter(solves, Counter::kAvgIterations);
  state.counters["mean_iterations"] = solves > 0 ? iterations / solves : 0.0;  // per solve
  state.counters["max_iterations"] = max_iterations;                           // of any solve
  // Active set: working-set changes; interior point: its iterations.
  state.counters["qp_iterations"] = solves > 0 ? qp_iterations / solves : 0.0;  // per solve
  state.counters["retries"] = Counter(retries, Counter::kAvgIterations);
  state.counters["failed"] = Counter(failed, Counter::kAvgIterations);
  // Time inside MpcController::solve per solve (the rest is the plant and the
  // loop's bookkeeping).
  state.counters["us_per_solve"] = solves > 0 ? 1e6 * solve_seconds / solves : 0.0;
}

void register_benchmarks() {
  for (const auto& file : hps::bench::kScenarioFiles) {
    const hps::uq::Scenario loaded = hps::bench::load(file);
    for (const hps::mpc::SolverKind backend : hps::bench::kBackends) {
      const std::string name = std::string("ClosedLoop/") + file.name + "/" + hps::mpc::solver_name(backend);
      auto* b = benchmark::RegisterBenchmark(name.c_str(), [s = hps::bench::with_backend(loaded, backend)](
                                                               benchmark::State& state) { closed_loop(state, s); });
      hps::bench::report_medians(b, 5)->Unit(benchmark::kMillisecond);
    }
    // The SQP with its QPs on the interior-point method only (the default is
    // the active-set method): what the QP solver is worth in a closed loop.
    hps::uq::Scenario ipm = hps::bench::with_backend(loaded, hps::mpc::SolverKind::Sqp);
    ipm.mpc.sqp.qp_solver = hps::mpc::SqpQpSolver::InteriorPoint;
    const std::string name = std::string("ClosedLoop/") + file.name + "/sqp-interior-point";
    auto* b = benchmark::RegisterBenchmark(name.c_str(), [s = ipm](benchmark::State& state) { closed_loop(state, s); });
    hps::bench::report_medians(b, 5)->Unit(benchmark::kMillisecond);
    // The plant watching its last state between instants (an event with
    // check = "integration"): on the dense output, and at the accepted steps only.
    for (const bool interpolate : {true, false}) {
      hps::uq::Scenario watched = hps::bench::with_backend(loaded, hps::mpc::SolverKind::Sqp);
      watched.mpc.plant_watch.state = watched.model->nx() - 1;
      watched.mpc.plant_watch.interpolate = interpolate;
      const std::string watch_name =
          std::string("ClosedLoop/") + file.name + (interpolate ? "/sqp-watching-dense" : "/sqp-watching-steps");
      auto* w = benchmark::RegisterBenchmark(watch_name.c_str(),
                                             [s = watched](benchmark::State& state) { closed_loop(state, s); });
      hps::bench::report_medians(w, 5)->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) { return hps::bench::run_main(argc, argv, register_benchmarks); }
