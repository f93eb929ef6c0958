// gPC moments of whole studies with the SQP against SLSQP runs: the
// quantity hps reports, after 36 or 400 closed loops.

#include <gtest/gtest.h>

#include <cstdio>

#include "engine/uq/run.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::mpc {
namespace {

uq::Result gpc_run(uq::Scenario s, const MpcOptions& solver, const uq::RunOptions& options) {
  s.mpc = solver;
  uq::RunSummary summary;
  uq::Result r = uq::run(s, options, &summary);
  EXPECT_EQ(summary.failed_samples, 0) << solver_name(solver.solver);
  return r;
}

// The largest difference of mean and standard deviation over all instants,
// as a fraction of each quantity's range (max − min of its mean over time).
double moment_gap(const uq::Result& a, const uq::Result& b, const char* what) {
  double worst = 0.0;
  for (int q = 0; q < a.quantity_count(); ++q) {
    const double range = a.mean.row(q).maxCoeff() - a.mean.row(q).minCoeff();
    const double mean_gap = (a.mean.row(q) - b.mean.row(q)).cwiseAbs().maxCoeff() / range;
    const double std_gap =
        (a.variance.row(q).cwiseSqrt() - b.variance.row(q).cwiseSqrt()).cwiseAbs().maxCoeff() / range;
    std::printf("  %s %-3s: mean %.1e, std %.1e of the range %.3g\n", what, a.quantities[q].c_str(), mean_gap, std_gap,
                range);
    worst = std::max({worst, mean_gap, std_gap});
  }
  return worst;
}

MpcOptions sqp() {
  MpcOptions o;
  o.solver = SolverKind::Sqp;
  return o;
}

TEST(SqpMoments, VanDerPolFullGridEqualsTheSlsqpRun) {
  const uq::Scenario s = testing::shipped_scenario("vdp_paper.toml");  // 20 × 20 Gauss–Legendre nodes, order 19
  uq::RunOptions o = s.study;
  o.threads = 2;
  const uq::Result slsqp = gpc_run(s, MpcOptions{}, o), with_sqp = gpc_run(s, sqp(), o);
  // Measured: ≤ 3e-8.
  EXPECT_LT(moment_gap(slsqp, with_sqp, "vdp sqp vs slsqp"), 1e-5);
}

TEST(SqpMoments, CstrEqualsATightSlsqpRunAndTheDefaultOneToItsAccuracy) {
  // 3 × 3 nodes here to keep the test short; the 6 × 6 grid behaves alike
  // (BENCHMARKS.md: SQP vs default SLSQP on 6 × 6, 2.2e-4 for u1).
  const uq::Scenario s = testing::shipped_scenario("cstr_paper.toml");
  uq::RunOptions o = s.study;
  o.gpc.points = {3};
  o.gpc.order = 2;
  o.threads = 2;
  MpcOptions tight;  // stall stop kept (at 1e-9): without it whole loops fail near the target
  tight.relative_cost_tolerance = 1e-14;
  tight.constraint_tolerance = 1e-11;
  tight.stall_step_tolerance = 1e-9;
  tight.max_iterations = 5000;
  const uq::Result with_sqp = gpc_run(s, sqp(), o);
  EXPECT_LT(moment_gap(gpc_run(s, tight, o), with_sqp, "cstr sqp vs tight slsqp"), 1e-5);
  // SLSQP at its defaults stops on the cost, ~1e-3 short in scaled z along
  // weakly curved directions (u1 near the horizon's end): its moments are
  // off by up to ~2e-4 of the range, mostly u1's.
  EXPECT_LT(moment_gap(gpc_run(s, MpcOptions{}, o), with_sqp, "cstr sqp vs default slsqp"), 1e-3);
}

}  // namespace
}  // namespace hps::mpc
