// gPC moments of whole studies with the SQP against SLSQP runs: the
// quantity hps reports, after 36 or 400 closed loops.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "hps/uq/run.hpp"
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

// The largest difference over time of the mean and of the variance, each as
// a fraction of that moment's range over time in `reference` (the measure
// by which hps's defaults are tied to what it prints: BENCHMARKS.md, "SLSQP's default
// stopping settings").
double moment_gap(const uq::Result& reference, const uq::Result& other, const char* what) {
  double worst = 0.0;
  for (int q = 0; q < reference.quantity_count(); ++q) {
    const auto gap = [&](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      const double range = a.row(q).maxCoeff() - a.row(q).minCoeff();
      return (a.row(q) - b.row(q)).cwiseAbs().maxCoeff() / range;
    };
    const double mean_gap = gap(reference.mean, other.mean), var_gap = gap(reference.variance, other.variance);
    std::printf("  %s %-3s: mean %.1e, variance %.1e of the range\n", what, reference.quantities[q].c_str(), mean_gap,
                var_gap);
    worst = std::max({worst, mean_gap, var_gap});
  }
  return worst;
}

MpcOptions with_solver(SolverKind solver) {
  MpcOptions o;
  o.solver = solver;
  return o;
}

// SLSQP at its default stopping settings gives the SQP's gPC moments to
// 5e-5 of each range on both paper scenarios, on their full grids (measured:
// CSTR 6 x 6 8.1e-6 mean, 1.5e-5 variance; Van der Pol 20 x 20 < 1e-8).
TEST(SqpMoments, VanDerPolFullGridSlsqpAtItsDefaultsEqualsTheSqp) {
  const uq::Scenario s = testing::shipped_scenario("vdp_paper.toml");  // 20 x 20 Gauss nodes, order 19
  uq::RunOptions o = s.study;
  o.threads = 2;
  const uq::Result sqp = gpc_run(s, with_solver(SolverKind::Sqp), o);
  EXPECT_LT(moment_gap(sqp, gpc_run(s, with_solver(SolverKind::Slsqp), o), "vdp slsqp vs sqp"), 5e-5);
}

TEST(SqpMoments, CstrFullGridSlsqpAtItsDefaultsEqualsTheSqp) {
  const uq::Scenario s = testing::shipped_scenario("cstr_paper.toml");  // 6 x 6 Gauss-Hermite nodes, order 5
  uq::RunOptions o = s.study;
  o.threads = 2;
  const uq::Result sqp = gpc_run(s, with_solver(SolverKind::Sqp), o);
  EXPECT_LT(moment_gap(sqp, gpc_run(s, with_solver(SolverKind::Slsqp), o), "cstr slsqp vs sqp"), 5e-5);
}

}  // namespace
}  // namespace hps::mpc
