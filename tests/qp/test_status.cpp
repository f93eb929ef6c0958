// Infeasible, unbounded, degenerate and badly posed problems: the right
// status within the iteration cap, or the right answer.

#include "hps/qp/qp.hpp"
#include "tests/qp/mpc_like_qp.hpp"
#include "tests/qp/reference_qp.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "hps/formatted.hpp"

namespace hps::qp {
namespace {

struct Result {
  QpSummary summary;
  QpSolution solution;
};

Result run(const QpProblem& problem, QpOptions options = {}) {
  options.validate_input = true;
  InteriorPointSolver solver(problem.dimensions());
  Result r{{}, QpSolution(problem.dimensions())};
  r.summary = solver.solve(options, problem, &r.solution);
  EXPECT_LE(r.summary.iterations, options.max_iterations);
  return r;
}

// The returned certificate must prove infeasibility by itself.
void expect_farkas_certificate(const QpProblem& p, const QpSolution& s) {
  Eigen::VectorXd ray = -s.bound_lower + s.bound_upper;
  double value = 0.0;
  if (p.num_equalities() > 0) {
    ray += p.A.transpose() * s.y;
    value += p.b.dot(s.y);
  }
  if (p.num_inequalities() > 0) {
    ray += p.C.transpose() * s.lambda;
    value += p.d.dot(s.lambda);
    EXPECT_GE(s.lambda.minCoeff(), 0.0);
  }
  for (int i = 0; i < p.num_variables(); ++i) {
    EXPECT_GE(s.bound_lower[i], 0.0);
    EXPECT_GE(s.bound_upper[i], 0.0);
    if (std::isfinite(p.lower[i])) value -= p.lower[i] * s.bound_lower[i];
    else EXPECT_EQ(s.bound_lower[i], 0.0);
    if (std::isfinite(p.upper[i])) value += p.upper[i] * s.bound_upper[i];
    else EXPECT_EQ(s.bound_upper[i], 0.0);
  }
  EXPECT_LE(ray.lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_LT(value, -1e-3);
}

TEST(QpStatus, ContradictoryEqualityAndBoundsIsInfeasible) {
  // z0 + z1 = 3 with 0 ≤ z ≤ 1.
  QpProblem p(QpDimensions{2, 1, 0, {}});
  p.H.setIdentity();
  p.A << 1, 1;
  p.b << 3;
  p.lower.setZero();
  p.upper.setOnes();
  for (const bool blocks : {false, true}) {
    p.block_sizes = blocks ? std::vector<int>{1, 1} : std::vector<int>{};
    const Result r = run(p);
    EXPECT_EQ(r.summary.status, QpStatus::Infeasible) << r.summary.full_report();
    expect_farkas_certificate(p, r.solution);
  }
}

TEST(QpStatus, InconsistentEqualitiesAreInfeasible) {
  QpProblem p(QpDimensions{3, 2, 0, {}});
  p.H.setIdentity();
  p.A << 1, 2, 3, 1, 2, 3;
  p.b << 1, 2;
  const Result r = run(p);
  EXPECT_EQ(r.summary.status, QpStatus::Infeasible) << r.summary.full_report();
  expect_farkas_certificate(p, r.solution);
}

TEST(QpStatus, InequalityAgainstBoundsIsInfeasible) {
  // z0 + z1 ≤ −1 with z ≥ 0, in the MPC's shape too (the terminal row made unreachable).
  QpProblem p(QpDimensions{2, 0, 1, {}});
  p.H.setIdentity();
  p.C << 1, 1;
  p.d << -1;
  p.lower.setZero();
  Result r = run(p);
  EXPECT_EQ(r.summary.status, QpStatus::Infeasible) << r.summary.full_report();
  expect_farkas_certificate(p, r.solution);

  std::mt19937_64 rng(4);
  QpProblem mpc = testing::mpc_qp(testing::cstr_case(), rng, 0.05);
  mpc.d[0] = -100.0;  // Vf(X_{N−1}) far below zero: impossible within the state box
  r = run(mpc);
  EXPECT_EQ(r.summary.status, QpStatus::Infeasible) << r.summary.full_report();
  expect_farkas_certificate(mpc, r.solution);
}

TEST(QpStatus, CrossedBoundsAreInfeasibleAtOnce) {
  QpProblem p(QpDimensions{2, 0, 0, {}});
  p.H.setIdentity();
  p.lower << 0, 2;
  p.upper << 1, 1;
  const Result r = run(p);
  EXPECT_EQ(r.summary.status, QpStatus::Infeasible);
  EXPECT_EQ(r.summary.iterations, 0);
  expect_farkas_certificate(p, r.solution);
}

TEST(QpStatus, LinearDescentWithoutBoundIsUnbounded) {
  // min −z0 + z1² s.t. z0 ≥ 0: z0 → ∞.
  QpProblem p(QpDimensions{2, 0, 0, {}});
  p.H(1, 1) = 2.0;
  p.g << -1, 0;
  p.lower[0] = 0.0;
  for (const bool blocks : {false, true}) {
    p.block_sizes = blocks ? std::vector<int>{1, 1} : std::vector<int>{};
    const Result r = run(p);
    EXPECT_EQ(r.summary.status, QpStatus::Unbounded) << r.summary.full_report();
    // The ray: Hz ≈ 0, z0 > 0, gᵀz < 0.
    EXPECT_NEAR(r.solution.z[0], 1.0, 1e-6);
    EXPECT_NEAR(r.solution.z[1], 0.0, 1e-6);
  }
}

TEST(QpStatus, SingularHessianWithDescentInItsNullSpaceIsUnbounded) {
  // H = [1 1; 1 1] is singular along (1, −1); g has a component along it; equality keeps z2 fixed.
  QpProblem p(QpDimensions{3, 1, 0, {}});
  p.H.topLeftCorner(2, 2).setOnes();
  p.H(2, 2) = 1.0;
  p.g << 1, -1, 0;
  p.A << 0, 0, 1;
  p.b << 2;
  const Result r = run(p);
  EXPECT_EQ(r.summary.status, QpStatus::Unbounded) << r.summary.full_report();
  const Eigen::VectorXd& d = r.solution.z;
  EXPECT_LE((p.H * d).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT(p.g.dot(d), -0.5);
}

TEST(QpStatus, SingularHessianButBoundedIsSolved) {
  // H singular (zero on z1, z2); bounds and an equality bound the problem.
  QpProblem p(QpDimensions{3, 1, 0, {}});
  p.H(0, 0) = 1.0;
  p.g << -1, 1, -2;
  p.A << 0, 1, 1;
  p.b << 1;
  p.lower << -infinity(), 0, -infinity();
  p.upper << infinity(), infinity(), 5;
  // Optimum: z0 = 1; z1 + z2 = 1, minimize z1 − 2 z2 = 1 − 3 z2 ⇒ z2 = 5, z1 = −4 < 0 ⇒ z1 = 0, z2 = 1.
  const Result r = run(p);
  ASSERT_EQ(r.summary.status, QpStatus::Solved) << r.summary.full_report();
  EXPECT_NEAR(r.solution.z[0], 1.0, 1e-8);
  EXPECT_NEAR(r.solution.z[1], 0.0, 1e-8);
  EXPECT_NEAR(r.solution.z[2], 1.0, 1e-8);
  EXPECT_LE(kkt_residuals(p, r.solution).max(), 1e-8);
}

TEST(QpStatus, RedundantEqualitiesAreSolved) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const QpProblem base = testing::random_strictly_convex_qp(6, 2, 1, rng);
    // Append copies and a combination of the equality rows (consistent).
    QpProblem p(QpDimensions{6, 5, 1, {}});
    p.H = base.H, p.g = base.g, p.C = base.C, p.d = base.d;
    p.lower = base.lower, p.upper = base.upper;
    p.A.topRows(2) = base.A;
    p.A.row(2) = base.A.row(0);
    p.A.row(3) = 2.0 * base.A.row(1) - base.A.row(0);
    p.A.row(4) = -base.A.row(1);
    p.b.head(2) = base.b;
    p.b << base.b[0], base.b[1], base.b[0], 2.0 * base.b[1] - base.b[0], -base.b[1];
    const testing::ReferenceSolution ref = testing::enumerate_active_sets(base);
    ASSERT_TRUE(ref.found);
    for (const bool blocks : {false, true}) {
      p.block_sizes = blocks ? std::vector<int>{6} : std::vector<int>{};
      const Result r = run(p);
      ASSERT_EQ(r.summary.status, QpStatus::Solved) << trial << r.summary.full_report();
      EXPECT_LE((r.solution.z - ref.solution.z).lpNorm<Eigen::Infinity>(), 1e-7) << trial;
      EXPECT_LE(kkt_residuals(p, r.solution).max(), 1e-7) << trial;
    }
  }
}

TEST(QpStatus, WeaklyActiveBoundsAreSolved) {
  // min ½‖z − c‖² with c_i exactly on a bound for some i: active with zero multiplier.
  QpProblem p(QpDimensions{4, 1, 0, {}});
  p.H.setIdentity();
  const Eigen::Vector4d c(1.0, -1.0, 0.3, 2.0);
  p.g = -c;
  p.lower.setConstant(-1.0);
  p.upper.setConstant(1.0);
  p.A << 0, 0, 1, 1;
  p.b << 1.3;
  // z0 = 1 and z1 = −1 sit on their bounds with zero multipliers; on the line
  // z2 + z3 = 1.3 the bound z3 ≤ 1 is strongly active: z = (1, −1, 0.3, 1),
  // y = 0, ν_u3 = 1.
  const testing::ReferenceSolution ref = testing::enumerate_active_sets(p);
  ASSERT_TRUE(ref.found);
  EXPECT_LE(ref.margin, 1e-12) << "the instance must be degenerate";
  const Result r = run(p);
  ASSERT_EQ(r.summary.status, QpStatus::Solved) << r.summary.full_report();
  // Degenerate: z converges like √μ; still well below the SQP's needs.
  EXPECT_LE((r.solution.z - ref.solution.z).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_LE((r.solution.z - Eigen::Vector4d(1.0, -1.0, 0.3, 1.0)).lpNorm<Eigen::Infinity>(), 1e-5);
  EXPECT_NEAR(r.solution.bound_upper[3], 1.0, 1e-6);
  EXPECT_LE(kkt_residuals(p, r.solution).max(), 1e-8);
}

TEST(QpStatus, IterationCapHoldsAndIsReported) {
  std::mt19937_64 rng(9);
  const QpProblem p = testing::mpc_qp(testing::cstr_case(), rng, 0.1);
  QpOptions options;
  options.max_iterations = 3;
  const Result r = run(p, options);
  EXPECT_EQ(r.summary.status, QpStatus::MaxIterations);
  EXPECT_EQ(r.summary.iterations, 3);
  EXPECT_TRUE(r.solution.z.allFinite());
}

TEST(QpStatus, NonconvexHessianIsANumericalError) {
  // H indefinite on the feasible set's free directions: the solver cannot
  // factor a quasi-definite KKT matrix and says so.
  QpProblem p(QpDimensions{2, 0, 0, {}});
  p.H << 1, 0, 0, -1;
  p.g << 1, 1;
  const Result r = run(p);
  EXPECT_EQ(r.summary.status, QpStatus::NumericalError) << r.summary.full_report();
}

TEST(QpStatus, NonFiniteDataIsInvalidInput) {
  QpProblem p(QpDimensions{2, 0, 0, {}});
  p.H.setIdentity();
  p.g << 1, std::nan("");
  const Result r = run(p);
  EXPECT_EQ(r.summary.status, QpStatus::InvalidInput);
  EXPECT_FALSE(std::string(to_string(r.summary.status)).empty());
  EXPECT_NE(r.summary.brief_report().find("InvalidInput"), std::string::npos);
}

TEST(QpStatus, ManyRandomInfeasibleProblemsAreDetected) {
  // Random equality systems pushed outside the box: always infeasible.
  std::mt19937_64 rng(10);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    QpProblem p = testing::random_strictly_convex_qp(6, 2, 1, rng);
    p.lower.setConstant(-1.0);
    p.upper.setConstant(1.0);
    // Row 0 sums all variables: must reach 7 > 6 = its maximum over the box.
    p.A.row(0).setOnes();
    p.b[0] = 7.0 + std::abs(normal(rng));
    const Result r = run(p);
    ASSERT_EQ(r.summary.status, QpStatus::Infeasible) << trial << r.summary.full_report();
    expect_farkas_certificate(p, r.solution);
  }
}

TEST(QpSummary, ReportsAreFormattedWithoutAFixedBuffer) {
  // formatted() is printf into a string of the length the text needs: the
  // same text as snprintf into a large buffer, at any length.
  char expected[64];
  std::snprintf(expected, sizeof expected, "%s %d %.3e", "QP", 42, 1.5e-7);
  EXPECT_EQ(formatted("%s %d %.3e", "QP", 42, 1.5e-7), expected);
  const std::string long_text(5000, 'x');
  EXPECT_EQ(formatted("[%s]", long_text.c_str()), "[" + long_text + "]");
  EXPECT_EQ(formatted("%s", ""), "");
  QpSummary summary;
  summary.status = QpStatus::Solved;
  summary.message = "converged";
  summary.iterations = 7;
  const std::string report = summary.full_report();
  EXPECT_NE(report.find("status            Solved\n"), std::string::npos) << report;
  EXPECT_NE(report.find("message           converged\n"), std::string::npos) << report;
  EXPECT_NE(report.find("iterations        7\n"), std::string::npos) << report;
  EXPECT_EQ(summary.brief_report().rfind("QP Solved after 7 iterations", 0), 0u) << summary.brief_report();
}

}  // namespace
}  // namespace hps::qp
