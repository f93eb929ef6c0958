// The SQP's own numerics, each on its own: the convexification of the node
// blocks and the active-set polish of a QP solution.

#include <gtest/gtest.h>

#include <random>

#include "hps/qp/qp.hpp"
#include "hps/mpc/sqp/sqp_convexification.hpp"
#include "hps/mpc/sqp/sqp_qp_polish.hpp"
#include "tests/qp/mpc_like_qp.hpp"
#include "tests/mpc/degenerate_qp.hpp"
#include "tests/qp/reference_qp.hpp"

namespace hps::mpc {
namespace {

Eigen::MatrixXd random_spd(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
  return m * m.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

TEST(BlockConvexification, LeavesConvexBlocksAloneAndClipsTheOthersEigenvalues) {
  std::mt19937_64 rng(3);
  // Blocks [2 | 3 | 1]: convex, indefinite (eigenvalues −1, 0.5, 2), negative.
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(6, 6);
  h.block(0, 0, 2, 2) = random_spd(2, rng);
  Eigen::Matrix3d v = Eigen::Matrix3d(random_spd(3, rng)).householderQr().householderQ();
  const Eigen::Vector3d eigenvalues(-1.0, 0.5, 2.0);
  h.block(2, 2, 3, 3) = v * eigenvalues.asDiagonal() * v.transpose();
  h(5, 5) = -4.0;
  h = (0.5 * (h + h.transpose())).eval();
  const Eigen::MatrixXd before = h;

  BlockConvexification convexification({2, 3, 1});
  const double relative_floor = 1e-8;
  EXPECT_EQ(convexification.project(h, relative_floor), 2);

  EXPECT_TRUE((h.block(0, 0, 2, 2).array() == before.block(0, 0, 2, 2).array()).all());  // bit for bit
  // The nearest matrix with eigenvalues ≥ floor: the same eigenvectors.
  const Eigen::Vector3d clipped(relative_floor * 2.0, 0.5, 2.0);
  const Eigen::Matrix3d expected = v * clipped.asDiagonal() * v.transpose();
  EXPECT_LT((h.block(2, 2, 3, 3) - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(h(5, 5), relative_floor * 4.0, 1e-20);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(h.block(2, 2, 3, 3));
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  EXPECT_TRUE((h.array() == h.transpose().array()).all());
  // Nothing outside the blocks is touched.
  Eigen::MatrixXd outside = h - before;
  outside.block(0, 0, 2, 2).setZero();
  outside.block(2, 2, 3, 3).setZero();
  outside(5, 5) = 0.0;
  EXPECT_EQ(outside.cwiseAbs().maxCoeff(), 0.0);
  // A projected matrix stays as it is.
  const Eigen::MatrixXd once = h;
  EXPECT_EQ(convexification.project(h, relative_floor * 0.5), 0);
  EXPECT_TRUE((h.array() == once.array()).all());
}

using testing::degenerate_qp;

TEST(QpPolish, RecoversTheExactSolutionOfADegenerateQp) {
  const qp::QpProblem p = degenerate_qp();
  qp::InteriorPointSolver solver(p.dimensions());
  qp::QpSolution s(p.dimensions());
  const qp::QpSummary summary = solver.solve(qp::QpOptions{}, p, &s);
  ASSERT_TRUE(summary.usable()) << summary.brief_report();
  QpPolish polish(p.dimensions());
  ASSERT_TRUE(polish.polish(p, &s, 1e-9));
  EXPECT_LT((s.z - Eigen::Vector4d(-1.0, 0.75, 1.0, 0.25)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(s.y(0), -0.25, 1e-15);
  EXPECT_NEAR(s.bound_upper(2), 1.0, 1e-15);
  EXPECT_NEAR(s.lambda(0), 0.0, 1e-9);
  EXPECT_NEAR(s.bound_lower(0), 0.0, 1e-9);
  EXPECT_LT(qp::kkt_residuals(p, s).max(), 1e-14);
}

TEST(QpPolish, RejectsAWrongActiveSetAndLeavesTheSolutionAlone) {
  const qp::QpProblem p = degenerate_qp();
  // A guess that frees z2 (whose unconstrained optimum 2 is outside its bound).
  qp::QpSolution s(p.dimensions());
  s.z << -1.0, 0.75, 0.0, 0.25;
  s.y << -0.25;
  const qp::QpSolution before = s;
  QpPolish polish(p.dimensions());
  EXPECT_FALSE(polish.polish(p, &s, 1e-9));
  EXPECT_TRUE((s.z.array() == before.z.array()).all());
  EXPECT_TRUE((s.y.array() == before.y.array()).all());
}

TEST(QpPolish, AgreesWithActiveSetEnumerationOnRandomQps) {
  std::mt19937_64 rng(17);
  int polished = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const qp::QpProblem p = qp::testing::random_strictly_convex_qp(6, 2, 2, rng);
    const qp::testing::ReferenceSolution reference = qp::testing::enumerate_active_sets(p);
    ASSERT_TRUE(reference.found);
    qp::InteriorPointSolver solver(p.dimensions());
    qp::QpSolution s(p.dimensions());
    ASSERT_TRUE(solver.solve(qp::QpOptions{}, p, &s).usable());
    QpPolish polish(p.dimensions());
    if (!polish.polish(p, &s, 1e-9)) continue;  // a guess that fails its checks changes nothing
    ++polished;
    EXPECT_LT((s.z - reference.solution.z).cwiseAbs().maxCoeff(), 1e-10) << trial;
    EXPECT_LT((s.y - reference.solution.y).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT(qp::kkt_residuals(p, s).max(), 1e-11) << trial;
  }
  EXPECT_GE(polished, 36);  // from an IPM solution the guess is nearly always right
}

TEST(QpPolish, PolishesMpcShapedQps) {
  std::mt19937_64 rng(29);
  for (const auto& c : {qp::testing::cstr_case(), qp::testing::vdp_case()}) {
    for (int trial = 0; trial < 5; ++trial) {
      const qp::QpProblem p = qp::testing::mpc_qp(c, rng, 0.1);
      qp::InteriorPointSolver solver(p.dimensions());
      qp::QpSolution s(p.dimensions());
      ASSERT_TRUE(solver.solve(qp::QpOptions{}, p, &s).usable());
      const qp::QpSolution ipm = s;
      QpPolish polish(p.dimensions());
      ASSERT_TRUE(polish.polish(p, &s, 1e-9)) << trial;
      EXPECT_LT((s.z - ipm.z).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_LT(qp::kkt_residuals(p, s).max(), 1e-10 * std::max(1.0, p.g.lpNorm<Eigen::Infinity>()));
    }
  }
}

}  // namespace
}  // namespace hps::mpc
