// The Schur complement from the coupling structure A = D ⊗ [I_r 0] + block
// diagonal: against the dense W Wᵀ of Eigen's Cholesky factors and
// triangular solves, for random working sets (and A z, Aᵀ y from the
// structure); the rank-one update of S's
// factor against Eigen's LLT; the active-set solver with and without the
// structure hint (updates of the factor included) on MPC-shaped QPs;
// validate() on a matrix without the structure.

#include "hps/qp/active_set_solver.hpp"
#include "hps/qp/coupled_schur.hpp"
#include "hps/qp/schur_complement.hpp"
#include "tests/qp/mpc_like_qp.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <random>

namespace hps::qp::detail {
namespace {

struct Structured {
  QpProblem problem;
  Eigen::VectorXi fixed, row_active;
};

// Row blocks of r rows beside H's blocks, a random coupling D off the
// diagonal blocks (D_kj [I_r 0] when block j has at least r variables),
// random diagonal blocks, SPD H blocks, random fixed variables and C rows.
Structured random_structured(std::mt19937_64& rng, int r, const std::vector<int>& sizes, int rows_c) {
  std::normal_distribution<double> normal;
  std::bernoulli_distribution coin(0.25);
  int n = 0;
  std::vector<int> offsets;
  for (const int size : sizes) offsets.push_back(n), n += size;
  const int nodes = static_cast<int>(sizes.size());
  QpDimensions dims{n, nodes * r, rows_c, sizes, r};
  Structured s{QpProblem(dims), Eigen::VectorXi::Zero(n), Eigen::VectorXi::Zero(rows_c)};
  QpProblem& p = s.problem;
  for (int k = 0; k < nodes; ++k) {
    for (int j = 0; j < nodes; ++j) {
      if (j == k) {
        for (int c = 0; c < sizes[j]; ++c)
          for (int i = 0; i < r; ++i) p.A(k * r + i, offsets[j] + c) = normal(rng);
      } else if (sizes[j] >= r) {
        const double d = normal(rng);
        for (int i = 0; i < r; ++i) p.A(k * r + i, offsets[j] + i) = d;
      }
    }
    const Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(sizes[k], sizes[k], [&] { return normal(rng); });
    p.H.block(offsets[k], offsets[k], sizes[k], sizes[k]) =
        m * m.transpose() + Eigen::MatrixXd::Identity(sizes[k], sizes[k]);
  }
  for (int i = 0; i < rows_c; ++i) {
    for (int j = 0; j < n; ++j) p.C(i, j) = normal(rng);
    s.row_active(i) = i % 2 == 0 ? 1 : 0;
  }
  for (int i = 0; i < n; ++i) s.fixed(i) = coin(rng) ? 1 : 0;
  return s;
}

// W = M̃ L⁻ᵀ densely with Eigen: K̃ (H with the fixed variables' rows and
// columns replaced by the identity), M̃ = [A; active C] with the fixed
// columns zeroed.
Eigen::MatrixXd dense_w(const Structured& s) {
  const QpProblem& p = s.problem;
  const int n = p.num_variables(), me = p.num_equalities(), mi = p.num_inequalities();
  Eigen::MatrixXd k = p.H, m(me + mi, n);
  m << p.A, p.C;
  for (int i = 0; i < mi; ++i)
    if (!s.row_active(i)) m.row(me + i).setZero();
  for (int i = 0; i < n; ++i) {
    if (!s.fixed(i)) continue;
    k.row(i).setZero();
    k.col(i).setZero();
    k(i, i) = 1.0;
    m.col(i).setZero();
  }
  const Eigen::MatrixXd l = k.llt().matrixL();
  return l.triangularView<Eigen::Lower>().solve(m.transpose()).transpose();
}

BlockCholesky block_factor(const Structured& s) {
  BlockCholesky factor(s.problem.num_variables(), s.problem.block_sizes);
  const bool ok = factor.factor(s.problem.H, [&](int o, auto block) {
    for (Eigen::Index i = 0; i < block.rows(); ++i) {
      if (s.fixed(o + i) == 0) continue;
      block.row(i).setZero();
      block.col(i).setZero();
      block(i, i) = 1.0;
    }
  });
  EXPECT_TRUE(ok);
  return factor;
}

TEST(CoupledSchur, FormsAndMultipliesAsTheDenseComplement) {
  std::mt19937_64 rng(11);
  // The MPC's shape (a first block smaller than r, then r + nu), a block of
  // exactly r, larger blocks, r = 1, and no C row.
  const std::vector<std::tuple<int, std::vector<int>, int>> cases = {
      {2, {1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3}, 1},
      {2, {2, 3, 2, 4, 3, 5}, 2},
      {3, {1, 4, 4, 4, 3, 6, 4}, 3},
      {1, {1, 2, 1, 2, 3}, 1},
      {4, {2, 6, 6, 6, 6, 6, 6, 6, 6, 6}, 0}};
  for (const auto& [r, sizes, rows_c] : cases) {
    for (int repetition = 0; repetition < 3; ++repetition) {
      SCOPED_TRACE(::testing::Message() << "r = " << r << ", " << sizes.size() << " blocks, repetition "
                                        << repetition);
      const Structured s = random_structured(rng, r, sizes, rows_c);
      ASSERT_EQ(validate(s.problem), nullptr);
      const BlockCholesky factor = block_factor(s);
      const Eigen::MatrixXd w = dense_w(s);
      const int m = static_cast<int>(w.rows()), n = static_cast<int>(w.cols());
      CoupledSchur schur(s.problem.dimensions());
      Eigen::MatrixXd formed = Eigen::MatrixXd::Constant(m, m, 1e300);
      schur.form(s.problem, factor, s.fixed, s.row_active, formed);
      const Eigen::MatrixXd expected = w * w.transpose();
      const double scale = expected.cwiseAbs().maxCoeff();
      for (int j = 0; j < m; ++j)
        for (int i = j; i < m; ++i) EXPECT_NEAR(formed(i, j), expected(i, j), 1e-12 * scale) << i << ", " << j;

      std::normal_distribution<double> normal;
      const Eigen::VectorXd t = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
      const Eigen::VectorXd v = Eigen::VectorXd::NullaryExpr(m, [&] { return normal(rng); });
      Eigen::VectorXd product(m);
      schur.multiply(t, product.data());
      const Eigen::VectorXd wt = w * t;
      EXPECT_LE((product - wt).lpNorm<Eigen::Infinity>(), 1e-12 * std::max(1.0, wt.lpNorm<Eigen::Infinity>()));
      Eigen::VectorXd reduced = t;
      schur.subtract_transposed(v.data(), reduced);
      const Eigen::VectorXd expected_reduced = t - w.transpose() * v;
      EXPECT_LE((reduced - expected_reduced).lpNorm<Eigen::Infinity>(),
                1e-12 * std::max(1.0, expected_reduced.lpNorm<Eigen::Infinity>()));

      const int me = s.problem.num_equalities();
      Eigen::VectorXd az(me);
      schur.multiply_equalities(s.problem, t, az.data());
      const Eigen::VectorXd expected_az = s.problem.A * t;
      EXPECT_LE((az - expected_az).lpNorm<Eigen::Infinity>(), 1e-12 * std::max(1.0, expected_az.lpNorm<Eigen::Infinity>()));
      Eigen::VectorXd aty = t;
      schur.add_transposed_equalities(s.problem, v.data(), aty);
      const Eigen::VectorXd expected_aty = t + s.problem.A.transpose() * v.head(me);
      EXPECT_LE((aty - expected_aty).lpNorm<Eigen::Infinity>(),
                1e-12 * std::max(1.0, expected_aty.lpNorm<Eigen::Infinity>()));
    }
  }
}

TEST(CoupledSchur, ValidateRejectsAnEntryOutsideTheStructure) {
  std::mt19937_64 rng(3);
  Structured s = random_structured(rng, 2, {1, 3, 3, 3}, 1);
  ASSERT_EQ(validate(s.problem), nullptr);
  s.problem.A(0, 1 + 3 + 1) = 0.5;  // row 0 (block 0) in block 2's second variable: D_02 [I 0] has 0 there
  EXPECT_NE(validate(s.problem), nullptr);
  s = random_structured(rng, 2, {1, 3, 3, 3}, 1);
  s.problem.A(3, 1 + 3 + 3 + 1) += 1e-3;  // the identity's entries of one block must be equal
  EXPECT_NE(validate(s.problem), nullptr);
  s = random_structured(rng, 2, {1, 3, 3, 3}, 1);
  s.problem.A(2, 0) = 0.5;  // block 0 has fewer than r variables: no coupling
  EXPECT_NE(validate(s.problem), nullptr);
}

// The rank-one update and downdate of S's factor against Eigen's LLT of
// S ± u uᵀ, and a downdate that leaves S indefinite.
TEST(CoupledSchur, RankOneUpdateOfTheFactorMatchesEigen) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> normal;
  for (const int m : {1, 7, 20, 65}) {
    SCOPED_TRACE(::testing::Message() << "m = " << m);
    SchurComplement schur(m, m + 5);
    schur.w() = Eigen::MatrixXd::NullaryExpr(m, m + 5, [&] { return normal(rng); });
    schur.form();
    Eigen::MatrixXd s = schur.lower().selfadjointView<Eigen::Lower>();
    ASSERT_TRUE(schur.factor());
    for (const double sign : {1.0, -1.0}) {
      // u = L y with ‖y‖ = 1/2: S − u uᵀ = L (I − y yᵀ) Lᵀ stays positive definite.
      Eigen::VectorXd y = Eigen::VectorXd::NullaryExpr(m, [&] { return normal(rng); });
      y *= 0.5 / y.norm();
      const Eigen::MatrixXd l = schur.lower().triangularView<Eigen::Lower>();
      Eigen::VectorXd u = l * y;
      s += sign * u * u.transpose();
      ASSERT_TRUE(schur.rank_one_update(u, sign, 1e-12));
      const Eigen::MatrixXd expected = s.llt().matrixL();
      const Eigen::MatrixXd updated = schur.lower().triangularView<Eigen::Lower>();
      EXPECT_LE((updated - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
      Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(m, [&] { return normal(rng); });
      const Eigen::VectorXd solution = s.llt().solve(x);
      schur.solve_in_place(x.data());
      EXPECT_LE((x - solution).lpNorm<Eigen::Infinity>(), 1e-10 * solution.lpNorm<Eigen::Infinity>());
    }
    // ‖y‖ = 3/2: S − u uᵀ is indefinite.
    Eigen::VectorXd y = Eigen::VectorXd::NullaryExpr(m, [&] { return normal(rng); });
    y *= 1.5 / y.norm();
    Eigen::VectorXd u = Eigen::MatrixXd(schur.lower().triangularView<Eigen::Lower>()) * y;
    EXPECT_FALSE(schur.rank_one_update(u, -1.0, 1e-12));
  }
}

// MPC-shaped QPs large enough for the structured route: the same solution
// with and without the hint (the dense route's W Wᵀ), input bounds active or not.
TEST(CoupledSchur, ActiveSetSolvesAsTheDenseRoute) {
  std::mt19937_64 rng(5);
  int with_active_bounds = 0;
  for (const int points : {16, 24, 33}) {
    for (const double box : {100.0, 40.0}) {
      for (int repetition = 0; repetition < 3; ++repetition) {
        SCOPED_TRACE(::testing::Message() << points << " nodes, box " << box << ", repetition " << repetition);
        testing::MpcCase c = testing::vdp_case();
        c.points = points;
        c.u_max = Eigen::VectorXd::Constant(1, box);
        QpProblem dense = testing::mpc_qp(c, rng, 0.3);
        QpProblem structured = dense;
        structured.row_block_size = c.nx;
        ASSERT_EQ(validate(structured), nullptr);
        QpOptions options;
        options.validate_input = true;
        QpSolution a(dense.dimensions()), b(structured.dimensions());
        ActiveSetSolver dense_solver(dense.dimensions()), structured_solver(structured.dimensions());
        const QpSummary sa = dense_solver.solve(options, dense, &a);
        const QpSummary sb = structured_solver.solve(options, structured, &b);
        ASSERT_TRUE(sa.usable()) << sa.message;
        ASSERT_TRUE(sb.usable()) << sb.message;
        EXPECT_EQ(sa.iterations, sb.iterations);
        const double scale = std::max(1.0, a.z.lpNorm<Eigen::Infinity>());
        EXPECT_LE((a.z - b.z).lpNorm<Eigen::Infinity>(), 1e-8 * scale);
        EXPECT_LE((a.y - b.y).lpNorm<Eigen::Infinity>(), 1e-7 * std::max(1.0, a.y.lpNorm<Eigen::Infinity>()));
        if (a.bound_lower.maxCoeff() > 0.0 || a.bound_upper.maxCoeff() > 0.0) ++with_active_bounds;
      }
    }
  }
  EXPECT_GE(with_active_bounds, 3);
}

}  // namespace
}  // namespace hps::qp::detail
