// One MPC solve, MpcController::solve, at the nominal θ, per backend:
//   cold/step:0    the first solve of a closed loop (cold start at x(0));
//   warm/step:k    a solve warm-started from the previous step's solution, as
//                  inside the closed loop, at k = K/10 (in the transient) and
//                  k = K/2 (near the target);
//   cold/step:k    the same problem from a cold start (what warm starting saves).
//
// A controller's warm-start state (its previous solution) can be neither
// copied nor set, so every timed warm solve is preceded, outside the timed
// region, by reset() and a replay of solves 0..k-1 from the nominal closed
// loop's recorded states (the plant is deterministic, so these are the states
// the loop measured). The replay makes the warm cases slow to run (CSTR at
// K/2: 60 untimed solves per timed one), hence their fixed iteration count.
// The warm cases and cold/step:0 check that their solve took as many
// iterations as the same step inside the closed loop, i.e. that they
// reproduced the loop's problem and start (a cold start at k > 0 differs from
// the loop's by design; its loop_iterations counter is for comparison).

#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "bench/bench_support.hpp"
#include "hps/mpc/mpc_controller.hpp"

namespace {

struct SolveCase {
  hps::uq::Scenario scenario;           // with the backend under test
  hps::mpc::ClosedLoopResult reference;  // its nominal closed loop
  std::unique_ptr<hps::mpc::MpcController> controller;
  int step = 0;
  bool warm = false;
};

void solve(benchmark::State& state, SolveCase& c) {
  const hps::uq::Scenario& s = c.scenario;
  const hps::mpc::ClosedLoopResult& ref = c.reference;
  hps::mpc::MpcController& controller = *c.controller;
  const Eigen::VectorXd x = ref.states.col(c.step);
  hps::mpc::MpcStepStats stats;
  double iterations = 0, converged = 0, retried = 0;
  for (auto _ : state) {
    state.PauseTiming();
    controller.reset(s.nominal_theta, ref.terminal);
    if (c.warm) {
      for (int j = 0; j < c.step; ++j) controller.solve(j, ref.times(j), ref.states.col(j));
    }
    state.ResumeTiming();
    stats = controller.solve(c.step, ref.times(c.step), x);
    iterations += stats.iterations;
    converged += stats.converged;
    retried += stats.retried;
  }
  const hps::mpc::MpcStepStats& in_loop = ref.summary.steps[c.step];
  if (stats.warm_started != c.warm) {
    state.SkipWithError("the solve was not started as intended (warm/cold)");
  } else if ((c.warm || c.step == 0) && stats.iterations != in_loop.iterations) {
    state.SkipWithError(("the solve took " + std::to_string(stats.iterations) + " iterations, the closed loop's step " +
                         std::to_string(in_loop.iterations) + ": it did not reproduce the loop's problem")
                            .c_str());
  }
  using benchmark::Counter;
  state.counters["iterations"] = Counter(iterations, Counter::kAvgIterations);  // per solve, all attempts
  state.counters["converged"] = Counter(converged, Counter::kAvgIterations);
  state.counters["retried"] = Counter(retried, Counter::kAvgIterations);
  state.counters["loop_iterations"] = in_loop.iterations;  // the same step inside the closed loop
  state.SetLabel(stats.message);
}

void register_benchmarks() {
  for (const auto& file : hps::bench::kScenarioFiles) {
    const hps::uq::Scenario loaded = hps::bench::load(file);
    for (const hps::mpc::SolverKind backend : hps::bench::kBackends) {
      const hps::uq::Scenario s = hps::bench::with_backend(loaded, backend);
      const hps::mpc::ClosedLoopResult reference = hps::bench::nominal_closed_loop(s);
      if (reference.failed) throw std::runtime_error(std::string(file.name) + ": nominal closed loop failed: " + reference.failure);
      // K/10 is in the transient (for the CSTR among the loop's hardest
      // solves), K/2 near the target.
      const int early = s.problem.steps() / 10, mid = s.problem.steps() / 2;
      const struct {
        int step;
        bool warm;
      } cases[] = {{0, false}, {early, true}, {early, false}, {mid, true}, {mid, false}};
      for (const auto& k : cases) {
        auto c = std::make_shared<SolveCase>();
        c->scenario = s;
        c->reference = reference;
        c->controller = std::make_unique<hps::mpc::MpcController>(s.model, s.problem, s.mpc);
        c->step = k.step;
        c->warm = k.warm;
        const std::string name = std::string("MpcSolve/") + file.name + "/" + hps::mpc::solver_name(backend) + "/" +
                                 (k.warm ? "warm" : "cold") + "/step:" + std::to_string(k.step);
        auto* b = benchmark::RegisterBenchmark(name.c_str(), [c](benchmark::State& state) { solve(state, *c); });
        hps::bench::report_medians(b, 5)->Unit(benchmark::kMicrosecond);
        if (k.warm) b->Iterations(10);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) { return hps::bench::run_main(argc, argv, register_benchmarks); }
