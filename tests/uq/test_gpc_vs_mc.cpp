#include <gtest/gtest.h>

#include <cmath>

#include "hps/uq/run.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::uq {
namespace {

// The paper's validation, on this engine: gPC on the 6 × 6 Hermite grid and
// an independent Monte Carlo agree within the Monte Carlo standard errors,
// for every state and input at every instant. Both runs use the SQP backend:
// it reaches the same optimum as SLSQP (tests/mpc/test_sqp_moments.cpp) about
// 25 times faster, which buys a larger Monte Carlo in less time.
TEST(GpcVsMonteCarlo, CstrMomentsAgreeWithinStandardErrors) {
  Scenario s = testing::shipped_scenario("cstr_paper.toml");
  s.mpc.solver = mpc::SolverKind::Sqp;
  RunOptions gpc = s.study, mc = s.study;
  mc.method = Method::MonteCarlo;
  mc.mc.samples = 400;
  mc.mc.seed = 7;
  RunSummary gs, ms;
  const Result g = run(s, gpc, &gs), m = run(s, mc, &ms);
  ASSERT_EQ(gs.failed_samples, 0);
  ASSERT_EQ(ms.failed_samples, 0);
  // Solver noise floor: the closed loops are accurate to ~1e-6 of each
  // quantity's characteristic size (the solvers' termination), so differences
  // below it are not statistical.
  Eigen::VectorXd scale(4);
  scale << s.problem.state_scale, s.problem.input_scale;
  double worst_mean = 0, worst_var = 0;
  for (int q = 0; q < 4; ++q) {
    const double floor = 1e-6 * scale(q);
    for (int k = 0; k < g.instant_count(); ++k) {
      const double mean_gap = std::abs(g.mean(q, k) - m.mean(q, k));
      const double var_gap = std::abs(g.variance(q, k) - m.variance(q, k));
      const double mean_bound = 4.5 * m.mean_standard_error(q, k) + floor;
      const double var_bound = 4.5 * m.variance_standard_error(q, k) + floor * floor + 2 * floor * std::sqrt(m.variance(q, k));
      worst_mean = std::max(worst_mean, mean_gap / mean_bound);
      worst_var = std::max(worst_var, var_gap / var_bound);
      EXPECT_LE(mean_gap, mean_bound) << g.quantities[q] << " at t = " << g.times(k);
      EXPECT_LE(var_gap, var_bound) << g.quantities[q] << " at t = " << g.times(k);
    }
  }
  RecordProperty("worst_mean_gap_over_bound", std::to_string(worst_mean));
  RecordProperty("worst_variance_gap_over_bound", std::to_string(worst_var));
  std::printf("worst gap / bound: mean %.3f, variance %.3f\n", worst_mean, worst_var);
}

}  // namespace
}  // namespace hps::uq
