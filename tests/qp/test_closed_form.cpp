// Problems whose solution and multipliers are known in closed form.

#include "hps/qp/qp.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

namespace hps::qp {
namespace {

QpSummary solve(const QpProblem& problem, QpSolution& solution, QpOptions options = {}) {
  options.validate_input = true;
  InteriorPointSolver solver(problem.dimensions());
  solution.resize(problem.dimensions());
  return solver.solve(options, problem, &solution);
}

TEST(QpClosedForm, ProjectionOntoABox) {
  // min ½‖z − c‖²  s.t. l ≤ z ≤ u:  z = clamp(c), ν_l = max(l − c, 0), ν_u = max(c − u, 0).
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal(0.0, 2.0);
  for (const bool blocks : {false, true}) {
    const int n = 12;
    QpProblem p(QpDimensions{n, 0, 0, {}});
    p.H.setIdentity();
    const Eigen::VectorXd c = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
    p.g = -c;
    p.lower.setConstant(-1.0);
    p.upper.setConstant(1.0);
    p.lower[3] = -infinity();  // one-sided
    p.upper[7] = infinity();
    if (blocks) p.block_sizes = std::vector<int>(n, 1);
    QpSolution s;
    const QpSummary summary = solve(p, s);
    ASSERT_TRUE(summary.solved()) << summary.full_report();
    EXPECT_EQ(summary.block_structure, blocks);
    const Eigen::VectorXd z = c.cwiseMax(p.lower).cwiseMin(p.upper);
    EXPECT_LE((s.z - z).lpNorm<Eigen::Infinity>(), 1e-9);
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(s.bound_lower[i], std::isfinite(p.lower[i]) ? std::max(p.lower[i] - c[i], 0.0) : 0.0, 1e-8);
      EXPECT_NEAR(s.bound_upper[i], std::isfinite(p.upper[i]) ? std::max(c[i] - p.upper[i], 0.0) : 0.0, 1e-8);
    }
  }
}

TEST(QpClosedForm, EqualityConstrainedLeastNorm) {
  // min ½‖z‖² s.t. Az = b:  z = Aᵀ(AAᵀ)⁻¹b,  y = −(AAᵀ)⁻¹b.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 9, me = 4;
  QpProblem p(QpDimensions{n, me, 0, {}});
  p.H.setIdentity();
  p.A = Eigen::MatrixXd::NullaryExpr(me, n, [&] { return normal(rng); });
  p.b = Eigen::VectorXd::NullaryExpr(me, [&] { return normal(rng); });
  const Eigen::VectorXd y = -(p.A * p.A.transpose()).ldlt().solve(p.b);
  QpSolution s;
  for (const bool blocks : {false, true}) {
    p.block_sizes = blocks ? std::vector<int>{2, 3, 4} : std::vector<int>{};
    const QpSummary summary = solve(p, s);
    ASSERT_TRUE(summary.solved()) << summary.full_report();
    EXPECT_LE((s.z + p.A.transpose() * y).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LE((s.y - y).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_NEAR(summary.objective, 0.5 * s.z.squaredNorm(), 1e-12);
  }
}

TEST(QpClosedForm, ProjectionOntoAHalfspace) {
  // min ½‖z − c‖² s.t. aᵀz ≤ d:  λ = max(0, (aᵀc − d)/‖a‖²), z = c − λa.
  const Eigen::Vector3d a(1.0, -2.0, 0.5), c(2.0, -1.0, 3.0);
  for (const double d : {-1.0, 10.0}) {  // active, inactive
    QpProblem p(QpDimensions{3, 0, 1, {}});
    p.H.setIdentity();
    p.g = -c;
    p.C.row(0) = a.transpose();
    p.d[0] = d;
    QpSolution s;
    const QpSummary summary = solve(p, s);
    ASSERT_TRUE(summary.solved()) << summary.full_report();
    const double lambda = std::max(0.0, (a.dot(c) - d) / a.squaredNorm());
    EXPECT_NEAR(s.lambda[0], lambda, 1e-9);
    EXPECT_LE((s.z - (c - lambda * a)).lpNorm<Eigen::Infinity>(), 1e-9);
  }
}

TEST(QpClosedForm, UnconstrainedNewtonStep) {
  // No constraints at all: z = −H⁻¹g in one Newton step of the embedding.
  QpProblem p(QpDimensions{3, 0, 0, {}});
  p.H << 4, 1, 0, 1, 3, 0, 0, 0, 2;
  p.g << 1, -2, 3;
  QpSolution s;
  const QpSummary summary = solve(p, s);
  ASSERT_TRUE(summary.solved()) << summary.full_report();
  EXPECT_LE((s.z + p.H.ldlt().solve(p.g)).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LE(summary.iterations, 5);
}

TEST(QpClosedForm, FixedVariablesAndLinearProgram) {
  // H = 0 (a linear program): min −z0 − z1 s.t. z0 + 2 z1 ≤ 4, 0 ≤ z ≤ 3, z2 fixed at 1.5.
  // Optimum z = (3, 0.5, 1.5); the general row's multiplier is 1, ν_u0 = 0 (1 − 1·1 = 0?)
  // Stationarity: −1 + λ − ν_l0 + ν_u0 = 0, −1 + 2λ − ν_l1 + ν_u1 = 0 ⇒ λ = ½, ν_u0 = ½.
  QpProblem p(QpDimensions{3, 0, 1, {}});
  p.g << -1, -1, 0;
  p.C << 1, 2, 0;
  p.d << 4;
  p.lower << 0, 0, 1.5;
  p.upper << 3, 3, 1.5;
  QpSolution s;
  const QpSummary summary = solve(p, s);
  ASSERT_TRUE(summary.solved()) << summary.full_report();
  EXPECT_NEAR(s.z[0], 3.0, 1e-8);
  EXPECT_NEAR(s.z[1], 0.5, 1e-8);
  EXPECT_NEAR(s.z[2], 1.5, 1e-8);
  EXPECT_NEAR(s.lambda[0], 0.5, 1e-7);
  EXPECT_NEAR(s.bound_upper[0] - s.bound_lower[0], 0.5, 1e-7);
  EXPECT_NEAR(summary.objective, -3.5, 1e-8);
}

}  // namespace
}  // namespace hps::qp
