// Random strictly convex QPs against active-set enumeration.

#include "hps/qp/qp.hpp"
#include "tests/qp/reference_qp.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hps::qp {
namespace {

QpOptions test_options() {
  QpOptions options;
  options.validate_input = true;
  return options;
}

// Agreement tolerance for z scales with how degenerate the instance is:
// an interior point reaches ~tol/margin, the reference is exact.
double z_tolerance(double margin) { return margin > 1e-3 ? 1e-8 : 1e-5; }

TEST(QpRandom, MatchesActiveSetEnumeration) {
  std::mt19937_64 rng(20240611);
  std::uniform_int_distribution<int> size(1, 8);
  int compared = 0, with_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = size(rng);
    const int me = std::uniform_int_distribution<int>(0, std::max(0, n - 2))(rng);
    const int mi = std::uniform_int_distribution<int>(0, 2)(rng);
    const QpProblem problem = testing::random_strictly_convex_qp(n, me, mi, rng);
    const testing::ReferenceSolution ref = testing::enumerate_active_sets(problem);
    ASSERT_TRUE(ref.found) << "trial " << trial;
    ASSERT_EQ(ref.kkt_points, 1) << "strictly convex: the KKT point is unique (trial " << trial
                                 << ")";

    InteriorPointSolver solver(problem.dimensions());
    QpSolution solution(problem.dimensions());
    const QpSummary summary = solver.solve(test_options(), problem, &solution);
    ASSERT_EQ(summary.status, QpStatus::Solved) << "trial " << trial << ": "
                                                << summary.full_report();
    EXPECT_LE(summary.iterations, 30) << "trial " << trial;
    const double tol = z_tolerance(ref.margin);
    EXPECT_LE((solution.z - ref.solution.z).lpNorm<Eigen::Infinity>(), tol)
        << "trial " << trial << " margin " << ref.margin;
    if (ref.margin > 1e-3) {
      // Multipliers are unique too for a nondegenerate strictly convex QP
      // when the active constraint rows are independent (always, here).
      EXPECT_LE((solution.y - ref.solution.y).lpNorm<Eigen::Infinity>(), 1e-6) << trial;
      EXPECT_LE((solution.lambda - ref.solution.lambda).lpNorm<Eigen::Infinity>(), 1e-6) << trial;
      EXPECT_LE((solution.bound_lower - ref.solution.bound_lower).lpNorm<Eigen::Infinity>(), 1e-6)
          << trial;
      EXPECT_LE((solution.bound_upper - ref.solution.bound_upper).lpNorm<Eigen::Infinity>(), 1e-6)
          << trial;
    }
    const QpKktResiduals kkt = kkt_residuals(problem, solution);
    EXPECT_LE(kkt.stationarity, 1e-8) << trial;
    EXPECT_LE(kkt.equality, 1e-8) << trial;
    EXPECT_LE(kkt.inequality, 1e-8) << trial;
    EXPECT_LE(kkt.bounds, 1e-8) << trial;
    EXPECT_LE(kkt.dual_feasibility, 1e-8) << trial;
    EXPECT_LE(kkt.complementarity, 1e-8) << trial;
    EXPECT_NEAR(summary.objective, problem.objective(ref.solution.z),
                1e-8 * std::max(1.0, std::abs(summary.objective)));
    ++compared;
    with_active += (ref.solution.bound_lower.sum() + ref.solution.bound_upper.sum() +
                    ref.solution.lambda.sum()) > 0.0;
  }
  EXPECT_EQ(compared, 300);
  EXPECT_GE(with_active, 200) << "the generator must make constraints active";
}

}  // namespace
}  // namespace hps::qp
