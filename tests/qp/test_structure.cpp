// The block-diagonal Schur path against the dense KKT path.

#include "hps/qp/qp.hpp"
#include "tests/qp/mpc_like_qp.hpp"
#include "tests/qp/reference_qp.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hps::qp {
namespace {

struct Both {
  QpSummary block_summary, dense_summary;
  QpSolution block, dense;
};

Both solve_both(const QpProblem& problem) {
  Both out{{}, {}, QpSolution(problem.dimensions()), QpSolution(problem.dimensions())};
  InteriorPointSolver solver(problem.dimensions());
  QpOptions options;
  options.validate_input = true;
  out.block_summary = solver.solve(options, problem, &out.block);
  options.use_block_structure = false;
  out.dense_summary = solver.solve(options, problem, &out.dense);
  return out;
}

double max_difference(const QpSolution& a, const QpSolution& b) {
  double d = (a.z - b.z).lpNorm<Eigen::Infinity>();
  d = std::max(d, (a.lambda - b.lambda).lpNorm<Eigen::Infinity>());
  d = std::max(d, (a.bound_lower - b.bound_lower).lpNorm<Eigen::Infinity>());
  d = std::max(d, (a.bound_upper - b.bound_upper).lpNorm<Eigen::Infinity>());
  if (a.y.size() > 0) d = std::max(d, (a.y - b.y).lpNorm<Eigen::Infinity>());
  return d;
}

// Random problem with random block sizes: H block diagonal, A dense.
QpProblem random_block_problem(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> block(1, 5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<int> blocks;
  int n = 0;
  const int count = std::uniform_int_distribution<int>(1, 8)(rng);
  for (int k = 0; k < count; ++k) n += blocks.emplace_back(block(rng));
  const int me = std::uniform_int_distribution<int>(0, n / 2)(rng);
  const int mi = std::uniform_int_distribution<int>(0, 2)(rng);
  QpProblem p = testing::random_strictly_convex_qp(n, me, mi, rng);
  p.H.setZero();
  int offset = 0;
  for (const int size : blocks) {
    const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(size, size, [&] { return normal(rng); });
    // Some blocks only semidefinite: bounds or equalities must make up for it.
    const double shift = normal(rng) > 0.0 ? 0.1 : 0.0;
    p.H.block(offset, offset, size, size) =
        M * M.transpose() + shift * Eigen::MatrixXd::Identity(size, size);
    offset += size;
  }
  p.H.diagonal().array() += 1e-3;
  p.block_sizes = blocks;
  return p;
}

TEST(QpStructure, BlockPathEqualsDensePathOnRandomProblems) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const QpProblem problem = random_block_problem(rng);
    const Both both = solve_both(problem);
    ASSERT_EQ(both.block_summary.status, QpStatus::Solved) << trial << both.block_summary.full_report();
    ASSERT_EQ(both.dense_summary.status, QpStatus::Solved) << trial << both.dense_summary.full_report();
    EXPECT_TRUE(both.block_summary.block_structure);
    EXPECT_FALSE(both.dense_summary.block_structure);
    EXPECT_LE(max_difference(both.block, both.dense), 1e-7) << "trial " << trial;
    EXPECT_LE((both.block.z - both.dense.z).lpNorm<Eigen::Infinity>(), 1e-8) << "trial " << trial;
    EXPECT_LE(kkt_residuals(problem, both.block).max(), 1e-8) << trial;
  }
}

TEST(QpStructure, BlockPathEqualsDensePathOnMpcProblems) {
  std::mt19937_64 rng(11);
  for (const auto& mpc : {testing::cstr_case(), testing::vdp_case()}) {
    for (const double perturbation : {0.0, 0.05, 0.2}) {
      const QpProblem problem = testing::mpc_qp(mpc, rng, perturbation);
      ASSERT_EQ(validate(problem), nullptr);
      const Both both = solve_both(problem);
      ASSERT_EQ(both.block_summary.status, QpStatus::Solved) << both.block_summary.full_report();
      ASSERT_EQ(both.dense_summary.status, QpStatus::Solved) << both.dense_summary.full_report();
      const double scale = std::max(1.0, both.block.bound_upper.lpNorm<Eigen::Infinity>() +
                                             both.block.bound_lower.lpNorm<Eigen::Infinity>());
      EXPECT_LE((both.block.z - both.dense.z).lpNorm<Eigen::Infinity>(), 1e-8);
      EXPECT_LE(max_difference(both.block, both.dense), 1e-7 * scale);
      const QpKktResiduals kkt = kkt_residuals(problem, both.block);
      EXPECT_LE(kkt.equality, 1e-9);
      EXPECT_LE(kkt.stationarity, 1e-8 * scale);
    }
  }
}

TEST(QpStructure, CstrProblemSaturatesTheFirstInput) {
  // docs/scenarios.md (Scenario 1, "Expected behaviour"): u1 saturates at −1
  // in the first steps.
  std::mt19937_64 rng(1);
  const QpProblem problem = testing::mpc_qp(testing::cstr_case(), rng);
  InteriorPointSolver solver(problem.dimensions());
  QpSolution solution(problem.dimensions());
  const QpSummary summary = solver.solve({}, problem, &solution);
  ASSERT_TRUE(summary.solved()) << summary.full_report();
  EXPECT_NEAR(solution.z[0], -1.0, 1e-9);
  EXPECT_GT(solution.bound_lower[0], 1e-3);
}

TEST(QpStructure, ValidationRejectsAFalseBlockHint) {
  std::mt19937_64 rng(3);
  QpProblem problem = testing::mpc_qp(testing::cstr_case(), rng, 0.1);
  EXPECT_TRUE(is_block_diagonal(problem.H, problem.block_sizes));
  problem.H(0, 5) = problem.H(5, 0) = 1e-3;  // couples block 0 and block 1
  EXPECT_FALSE(is_block_diagonal(problem.H, problem.block_sizes));
  EXPECT_NE(validate(problem), nullptr);
  InteriorPointSolver solver(problem.dimensions());
  QpSolution solution(problem.dimensions());
  QpOptions options;
  options.validate_input = true;
  const QpSummary summary = solver.solve(options, problem, &solution);
  EXPECT_EQ(summary.status, QpStatus::InvalidInput);
  EXPECT_NE(std::string(summary.message).find("blocks"), std::string::npos) << summary.message;
}

TEST(QpStructure, DimensionMismatchIsInvalidInput) {
  std::mt19937_64 rng(3);
  QpProblem problem = testing::mpc_qp(testing::vdp_case(), rng);
  InteriorPointSolver solver(problem.dimensions());
  QpSolution solution(problem.dimensions());
  QpProblem other = problem;
  other.block_sizes = {10};
  EXPECT_EQ(solver.solve({}, other, &solution).status, QpStatus::InvalidInput);
  other = problem;
  other.b.resize(3);
  EXPECT_EQ(solver.solve({}, other, &solution).status, QpStatus::InvalidInput);
  QpSolution wrong(QpDimensions{3, 1, 0, {}});
  EXPECT_EQ(solver.solve({}, problem, &wrong).status, QpStatus::InvalidInput);
  EXPECT_EQ(solver.solve({}, problem, nullptr).status, QpStatus::InvalidInput);
  // And the same solver still works afterwards.
  EXPECT_TRUE(solver.solve({}, problem, &solution).solved());
  // A problem without the hint is solved densely by a solver built with blocks.
  other = problem;
  other.block_sizes.clear();
  const QpSummary dense = solver.solve({}, other, &solution);
  EXPECT_TRUE(dense.solved());
  EXPECT_FALSE(dense.block_structure);
}

TEST(QpStructure, LglRuleIsExactForPolynomials) {
  // The generator's collocation matrix must be right for the MPC shape to mean anything.
  const testing::Lgl rule = testing::lgl(10);
  EXPECT_NEAR(rule.weights.sum(), 2.0, 1e-14);
  const Eigen::VectorXd p = rule.nodes.array().pow(5);
  const Eigen::VectorXd dp = 5.0 * rule.nodes.array().pow(4);
  EXPECT_LE((rule.D * p - dp).lpNorm<Eigen::Infinity>(), 1e-11);
  EXPECT_NEAR(rule.weights.dot(rule.nodes.array().pow(16).matrix()), 2.0 / 17.0, 1e-14);
}

}  // namespace
}  // namespace hps::qp

namespace hps::qp {
namespace {

TEST(QpStructure, MpcProblemsOverTheStateBoxSolveOrProveInfeasibility) {
  // The SQP meets these QPs over a closed loop: initial states anywhere in
  // the box, nearly linear to strongly perturbed linearizations.
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int solved = 0, inaccurate = 0, infeasible = 0;
  for (int trial = 0; trial < 120; ++trial) {
    testing::MpcCase mpc = trial % 2 == 0 ? testing::cstr_case() : testing::vdp_case();
    mpc.x0 = mpc.x_max.cwiseProduct(Eigen::Vector2d(unit(rng), unit(rng))) * 0.5;
    const QpProblem problem = testing::mpc_qp(mpc, rng, 0.1 * (trial % 4));
    InteriorPointSolver solver(problem.dimensions());
    QpSolution solution(problem.dimensions());
    const QpSummary summary = solver.solve({}, problem, &solution);
    // Far from the target the data get large (Vf(x0) ~ 1e5, multipliers ~ 1e6)
    // and the last digits out of reach: SolvedInaccurate is then the answer.
    ASSERT_TRUE(summary.usable() || summary.status == QpStatus::Infeasible)
        << trial << summary.full_report();
    EXPECT_LE(summary.iterations, 30) << trial;
    if (summary.usable()) {
      solved += summary.solved() ? 1 : 0;
      inaccurate += summary.solved() ? 0 : 1;
      const double tol = summary.solved() ? 1e-10 : 1e-6;
      EXPECT_LE(summary.primal_residual, tol) << trial;
      const QpKktResiduals kkt = kkt_residuals(problem, solution);
      const double scale = std::max(1.0, problem.b.lpNorm<Eigen::Infinity>());
      EXPECT_LE(kkt.equality, 10 * tol * scale) << trial;
      EXPECT_LE(std::max(kkt.bounds, kkt.inequality), 10 * tol * scale) << trial;
    } else {
      ++infeasible;
    }
  }
  EXPECT_GE(solved, 90) << "inaccurate " << inaccurate << ", infeasible " << infeasible;
}

}  // namespace
}  // namespace hps::qp
