// Warm starts: same answer as a cold start, and fewer iterations where the
// guess is good.

#include "hps/qp/qp.hpp"
#include "tests/qp/mpc_like_qp.hpp"
#include "tests/qp/reference_qp.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hps::qp {
namespace {

TEST(QpWarmStart, GivesTheColdAnswerFromAnyGuess) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const QpProblem p = testing::random_strictly_convex_qp(6, 2, 1, rng);
    InteriorPointSolver solver(p.dimensions());
    QpSolution cold(p.dimensions());
    ASSERT_TRUE(solver.solve({}, p, &cold).solved());
    for (const WarmStart warm : {WarmStart::Primal, WarmStart::PrimalDual}) {
      // A poor guess: far outside the bounds, negative multipliers.
      QpSolution guess(p.dimensions());
      guess.z = 10.0 * Eigen::VectorXd::NullaryExpr(6, [&] { return normal(rng); });
      guess.y = Eigen::VectorXd::NullaryExpr(2, [&] { return normal(rng); });
      guess.lambda.setConstant(-1.0);
      guess.bound_lower.setConstant(5.0);
      QpOptions options;
      options.warm_start = warm;
      const QpSummary summary = solver.solve(options, p, &guess);
      ASSERT_TRUE(summary.solved()) << trial << summary.full_report();
      EXPECT_TRUE(summary.warm_started);
      EXPECT_LE((guess.z - cold.z).lpNorm<Eigen::Infinity>(), 1e-7) << trial;
    }
  }
}

TEST(QpWarmStart, FromTheSolutionOfANearbyProblemSavesIterations) {
  // The SQP's case: the previous QP's solution for a slightly different QP.
  std::mt19937_64 rng(22);
  long cold_iterations = 0, warm_iterations = 0;
  for (int trial = 0; trial < 20; ++trial) {
    QpProblem p = testing::mpc_qp(testing::vdp_case(), rng, 0.05);
    InteriorPointSolver solver(p.dimensions());
    QpSolution previous(p.dimensions()), cold(p.dimensions());
    ASSERT_TRUE(solver.solve({}, p, &previous).solved());
    // Perturb the data a little: the next SQP iterate's linearization.
    p.g *= 1.0 + 1e-3;
    p.b *= 1.0 + 1e-3;
    const QpSummary cold_summary = solver.solve({}, p, &cold);
    QpOptions options;
    options.warm_start = WarmStart::PrimalDual;
    options.warm_start_margin = 1e-3;
    const QpSummary warm_summary = solver.solve(options, p, &previous);
    ASSERT_TRUE(cold_summary.solved());
    ASSERT_TRUE(warm_summary.solved()) << warm_summary.full_report();
    EXPECT_LE((previous.z - cold.z).lpNorm<Eigen::Infinity>(), 1e-7);
    cold_iterations += cold_summary.iterations;
    warm_iterations += warm_summary.iterations;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

}  // namespace
}  // namespace hps::qp

namespace hps::qp {
namespace {

TEST(QpWarmStart, ANonFiniteGuessFallsBackToAColdStart) {
  std::mt19937_64 rng(23);
  const QpProblem p = testing::mpc_qp(testing::cstr_case(), rng, 0.05);
  InteriorPointSolver solver(p.dimensions());
  QpSolution guess(p.dimensions());
  guess.z[3] = std::nan("");
  QpOptions options;
  options.warm_start = WarmStart::PrimalDual;
  const QpSummary summary = solver.solve(options, p, &guess);
  EXPECT_TRUE(summary.solved()) << summary.full_report();
  EXPECT_FALSE(summary.warm_started);
  EXPECT_TRUE(guess.z.allFinite());
}

}  // namespace
}  // namespace hps::qp
