// The Schur complement's hand-written S = W Wᵀ, Cholesky factor and
// W ← W L⁻ᵀ: against Eigen's products, LLT and triangular solves, against
// plain scalar loops bit for bit (the fixed order of operations their
// comments promise), and on singular input.

#include "hps/qp/schur_complement.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hps::qp::detail {
namespace {

Eigen::MatrixXd random_matrix(std::mt19937_64& rng, int rows, int columns) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, columns);
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = normal(rng);
  return m;
}

// Sizes around every tile boundary of the kernels (tiles of 8, 4 and 2 rows,
// groups of 4 and 2 columns of S: m mod 4 of 0 to 3; odd rows and columns),
// the paper's CSTR (21 × 38) and one beyond.
const std::vector<std::pair<int, int>> kSizes = {{1, 1},  {1, 5},  {2, 3},  {3, 2},   {5, 7},   {7, 4},
                                                 {8, 9},  {9, 8},  {10, 1}, {11, 13}, {16, 16}, {17, 3},
                                                 {21, 38}, {20, 38}, {33, 61}};

// The same sums as the kernels promise: ascending k, scalar, no reordering.
Eigen::MatrixXd scalar_lower_gram(const Eigen::MatrixXd& w) {
  const Eigen::Index m = w.rows();
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = j; i < m; ++i) {
      double sum = 0.0;
      for (Eigen::Index k = 0; k < w.cols(); ++k) sum += w(i, k) * w(j, k);
      s(i, j) = sum;
    }
  }
  return s;
}

// Dot-product Cholesky: L_ij = (S_ij − Σ_{k<j} L_ik L_jk) · (1 / L_jj).
Eigen::MatrixXd scalar_cholesky(Eigen::MatrixXd s) {
  const Eigen::Index m = s.rows();
  for (Eigen::Index j = 0; j < m; ++j) {
    double d = s(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= s(j, k) * s(j, k);
    s(j, j) = std::sqrt(d);
    const double inverse = 1.0 / s(j, j);
    for (Eigen::Index i = j + 1; i < m; ++i) {
      double v = s(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= s(i, k) * s(j, k);
      s(i, j) = v * inverse;
    }
  }
  return s.triangularView<Eigen::Lower>();
}

Eigen::MatrixXd lower_triangle(const Eigen::MatrixXd& m) { return m.triangularView<Eigen::Lower>(); }

TEST(SchurComplement, FormsAndFactorsBitForBitAsScalarLoops) {
  std::mt19937_64 rng(7);
  for (const auto& [m, n] : kSizes) {
    SCOPED_TRACE(::testing::Message() << m << " x " << n);
    SchurComplement schur(m, n);
    const Eigen::MatrixXd w = random_matrix(rng, m, n);
    schur.w() = w;
    schur.form();
    Eigen::MatrixXd s = scalar_lower_gram(w);
    EXPECT_EQ(lower_triangle(schur.lower()), s);
    const Eigen::VectorXd shift = Eigen::VectorXd::LinSpaced(m, 0.5, 1.5);
    schur.diagonal_shift() = shift;
    ASSERT_TRUE(schur.factor());
    s.diagonal() += shift;
    const Eigen::MatrixXd l = scalar_cholesky(s);
    EXPECT_EQ(lower_triangle(schur.lower()), l);
    // And both are what they claim to be, to rounding.
    const Eigen::MatrixXd exact = w * w.transpose() + Eigen::MatrixXd(shift.asDiagonal());
    EXPECT_LE((l * l.transpose() - exact).lpNorm<Eigen::Infinity>(), 1e-13 * exact.lpNorm<Eigen::Infinity>());
    double smallest = 1e300;
    for (int r = 0; r < m; ++r) smallest = std::min(smallest, l(r, r) * l(r, r) / s(r, r));
    EXPECT_DOUBLE_EQ(schur.smallest_pivot_ratio(), smallest);
  }
}

// W ← W L⁻ᵀ block by block, as the promised scalar loop: column c loses
// L(c, j) × column j for ascending j < c, then is multiplied by 1 / L(c, c).
Eigen::MatrixXd scalar_divide_by_blocks(Eigen::MatrixXd w, const BlockCholesky& blocks) {
  for (std::size_t k = 0; k < blocks.sizes().size(); ++k) {
    const int o = blocks.offsets()[k];
    for (int c = 0; c < blocks.sizes()[k]; ++c) {
      for (int j = 0; j < c; ++j) w.col(o + c) -= blocks.factors()(o + c, j) * w.col(o + j);
      w.col(o + c) *= blocks.inverse_diagonal()(o + c);
    }
  }
  return w;
}

TEST(SchurComplement, DividesByTheBlockFactorBitForBitAsScalarLoops) {
  std::mt19937_64 rng(5);
  // Blocks of every unrolled size (1 to 6) and one beyond, on row counts
  // around every tile boundary.
  const std::vector<int> sizes = {4, 1, 2, 3, 5, 6, 7, 4};
  const int n = 32;
  const Eigen::MatrixXd root = random_matrix(rng, n, n);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  for (int o = 0; const int size : sizes) {
    const Eigen::MatrixXd r = root.block(o, o, size, size);
    h.block(o, o, size, size) = r * r.transpose() + Eigen::MatrixXd::Identity(size, size);
    o += size;
  }
  BlockCholesky blocks(n, sizes);
  ASSERT_TRUE(blocks.factor(h, [](int, auto) {}));
  for (const int m : {1, 2, 3, 5, 7, 8, 9, 13, 16, 21}) {
    SCOPED_TRACE(::testing::Message() << m << " rows");
    const Eigen::MatrixXd w = random_matrix(rng, m, n);
    SchurComplement schur(m, n);
    schur.w() = w;
    schur.divide_by_block_factor(blocks);
    EXPECT_EQ(schur.w(), scalar_divide_by_blocks(w, blocks));
    // And it is W L⁻ᵀ, to rounding.
    for (int o = 0; const int size : sizes) {
      const Eigen::MatrixXd l = blocks.factors().block(o, 0, size, size).triangularView<Eigen::Lower>();
      const Eigen::MatrixXd expected =
          l.triangularView<Eigen::Lower>().solve(w.middleCols(o, size).transpose()).transpose();
      EXPECT_LE((schur.w().middleCols(o, size) - expected).lpNorm<Eigen::Infinity>(),
                1e-12 * (1.0 + expected.lpNorm<Eigen::Infinity>()));
      o += size;
    }
  }
}

TEST(SchurComplement, EliminateMatchesEigen) {
  std::mt19937_64 rng(11);
  for (const auto& [m, n] : kSizes) {
    if (m > n) continue;  // S = W Wᵀ is singular without a shift
    SCOPED_TRACE(::testing::Message() << m << " x " << n);
    SchurComplement schur(m, n);
    const Eigen::MatrixXd w = random_matrix(rng, m, n);
    schur.w() = w;
    schur.form();
    ASSERT_TRUE(schur.factor());
    const Eigen::VectorXd t0 = random_matrix(rng, n, 1), r = random_matrix(rng, m, 1);
    Eigen::VectorXd t = t0, v = r;
    schur.eliminate(t, v);

    const Eigen::MatrixXd s = w * w.transpose();
    const Eigen::VectorXd v_expected = Eigen::LLT<Eigen::MatrixXd>(s).solve(w * t0 - r);
    const Eigen::VectorXd t_expected = t0 - w.transpose() * v_expected;
    const double condition = s.norm() * s.inverse().norm();
    EXPECT_LE((v - v_expected).norm(), 1e-13 * condition * (1.0 + v_expected.norm()));
    EXPECT_LE((t - t_expected).norm(), 1e-13 * condition * (1.0 + t_expected.norm()));
  }
}

TEST(SchurComplement, ReportsDependentAndMissingRows) {
  std::mt19937_64 rng(3);
  const int m = 9, n = 20;
  Eigen::MatrixXd w = random_matrix(rng, m, n);
  w.row(6) = 2.0 * w.row(1) - w.row(4);  // dependent up to rounding
  SchurComplement schur(m, n);
  schur.w() = w;
  schur.form();
  // Either a non-positive pivot or a ratio at rounding level: never a
  // factor that looks healthy.
  if (schur.factor()) {
    EXPECT_LT(schur.smallest_pivot_ratio(), 1e-12);
  }

  w.row(6).setZero();  // a zero row and no shift: S_66 = 0
  schur.w() = w;
  schur.form();
  EXPECT_FALSE(schur.factor());

  schur.form();
  schur.diagonal_shift()(6) = 1.0;  // the inactive-row convention of WorkingSetKkt
  ASSERT_TRUE(schur.factor());
  EXPECT_GT(schur.smallest_pivot_ratio(), 1e-6);

  schur.form();
  schur.diagonal_shift()(2) = -1e6;  // not positive definite
  EXPECT_FALSE(schur.factor());
}

}  // namespace
}  // namespace hps::qp::detail
