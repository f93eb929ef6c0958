#include "hps/qp/schur_complement.hpp"

#include "hps/qp/block_kernels.hpp"
#include "hps/qp/dense_product.hpp"
#include "hps/qp/simd_lanes.hpp"
#include "hps/simd_clones.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hps::qp::detail {

namespace {

// S(i, j) = Σ_k W(i, k) W(j, k) for i ≥ j, summed in ascending k (W is
// m × n, column-major). A tile of Rows rows (up to eight) by Columns
// columns of S stays in registers over the whole sum: Columns independent
// sums per step, so the adds' latency does not serialize it.
template <int Rows, int Columns>
[[gnu::always_inline]] inline void gram_tile(const double* w, Eigen::Index ldw, int n, int i, int j, double* s,
                                             Eigen::Index lds) {
  Lanes<Rows> sum[Columns] = {};
  for (int k = 0; k < n; ++k) {
    const double* column = w + k * ldw;
    const Lanes<Rows> rows = lanes<Rows>(column + i);
    for (int c = 0; c < Columns; ++c) sum[c] += rows * column[j + c];
  }
  for (int c = 0; c < Columns; ++c) lanes<Rows>(s + i + (j + c) * lds) = sum[c];
}

// Columns j to j + Columns − 1 of S, from row j down (the tiles at row j
// also write entries above the diagonal: unused).
template <int Columns>
[[gnu::always_inline]] inline void gram_columns(const double* w, Eigen::Index ldw, int m, int n, int j, double* s,
                                                Eigen::Index lds) {
  const int i = by_tiles(j, m, [&](auto rows, int row) __attribute__((always_inline)) {
    gram_tile<rows(), Columns>(w, ldw, n, row, j, s, lds);
  });
  if (i < m) {  // an odd row left below the tiles
    double sum[Columns] = {};
    for (int k = 0; k < n; ++k) {
      const double* column = w + k * ldw;
      for (int c = 0; c < Columns; ++c) sum[c] += column[i] * column[j + c];
    }
    for (int c = 0; c < Columns; ++c) s[i + (j + c) * lds] = sum[c];
  }
}

HPS_SIMD_CLONES void lower_gram(const double* w, Eigen::Index ldw, int m, int n, double* s, Eigen::Index lds) {
  int j = 0;
  for (; j + 3 < m; j += 4) gram_columns<4>(w, ldw, m, n, j, s, lds);
  if (j + 1 < m) gram_columns<2>(w, ldw, m, n, j, s, lds), j += 2;
  if (j < m) {  // an odd m leaves the last diagonal entry
    double c = 0.0;
    for (int k = 0; k < n; ++k) c += w[j + k * ldw] * w[j + k * ldw];
    s[j + j * lds] = c;
  }
}

// Column j of the Cholesky factor before its division by the pivot, rows i
// to i + Rows − 1: a(i, j) − Σ_{k<j} a(i, k) a(j, k), in ascending k (the
// order of kernels::cholesky_in_place), the partial sums in registers.
template <int Rows>
[[gnu::always_inline]] inline void factor_tile(double* a, Eigen::Index lda, int i, int j) {
  double* column = a + j * lda;
  Lanes<Rows> sum = lanes<Rows>(column + i);
  for (int k = 0; k < j; ++k) {
    const double* previous = a + k * lda;
    sum -= lanes<Rows>(previous + i) * previous[j];
  }
  lanes<Rows>(column + i) = sum;
}

// a = L Lᵀ in place (lower triangle, m × m) and inverse_pivot[j] = 1 / L_jj:
// kernels::cholesky_in_place's operations in its order, by tiles of up to
// eight rows. False if a pivot is not positive.
HPS_SIMD_CLONES bool cholesky_by_tiles(double* a, Eigen::Index lda, int m, double* inverse_pivot) {
  for (int j = 0; j < m; ++j) {
    const int i =
        by_tiles(j, m, [&](auto rows, int row) __attribute__((always_inline)) { factor_tile<rows()>(a, lda, row, j); });
    double* column = a + j * lda;
    if (i < m) {
      for (int k = 0; k < j; ++k) column[i] -= a[i + k * lda] * a[j + k * lda];
    }
    if (!(column[j] > 0.0)) return false;
    const double pivot = std::sqrt(column[j]);
    column[j] = pivot;
    const double inverse = 1.0 / pivot;
    inverse_pivot[j] = inverse;
    for (int r = j + 1; r < m; ++r) column[r] *= inverse;
  }
  return true;
}

// W ← W L⁻ᵀ on one block's Size columns (at w, leading dimension ldw), rows
// i to i + Rows − 1 in registers: kernels::right_solve_transposed's
// operations on each entry in its order (column c loses L(c, j) × column j
// for ascending j < c, then is multiplied by 1 / L(c, c)), with each column
// loaded and stored once instead of once per term.
template <int Size, int Rows>
[[gnu::always_inline]] inline void right_solve_tile(const double* l, Eigen::Index ldl, const double* inverse,
                                                    double* w, Eigen::Index ldw, int i) {
  Lanes<Rows> column[Size];
  for (int c = 0; c < Size; ++c) column[c] = lanes<Rows>(w + i + c * ldw);
  for (int c = 0; c < Size; ++c) {
    for (int j = 0; j < c; ++j) column[c] -= l[c + j * ldl] * column[j];
    column[c] *= inverse[c];
  }
  for (int c = 0; c < Size; ++c) lanes<Rows>(w + i + c * ldw) = column[c];
}

template <int Size>
[[gnu::always_inline]] inline void right_solve_block(const double* l, Eigen::Index ldl, const double* inverse,
                                                     double* w, Eigen::Index ldw, int m) {
  const int i = by_tiles(0, m, [&](auto rows, int row) __attribute__((always_inline)) {
    right_solve_tile<Size, rows()>(l, ldl, inverse, w, ldw, row);
  });
  if (i < m) kernels::right_solve_transposed(l, ldl, inverse, Size, w + i, ldw, 1);
}

// W ← W L⁻ᵀ on one block of `size` columns (m rows).
HPS_SIMD_CLONES void right_solve_by_tiles(const double* l, Eigen::Index ldl, const double* inverse, int size,
                                          double* w, Eigen::Index ldw, int m) {
  switch (size) {
    case 1: right_solve_block<1>(l, ldl, inverse, w, ldw, m); break;
    case 2: right_solve_block<2>(l, ldl, inverse, w, ldw, m); break;
    case 3: right_solve_block<3>(l, ldl, inverse, w, ldw, m); break;
    case 4: right_solve_block<4>(l, ldl, inverse, w, ldw, m); break;
    case 5: right_solve_block<5>(l, ldl, inverse, w, ldw, m); break;
    case 6: right_solve_block<6>(l, ldl, inverse, w, ldw, m); break;
    default: kernels::right_solve_transposed(l, ldl, inverse, size, w, ldw, m); break;
  }
}

}  // namespace

SchurComplement::SchurComplement(int rows, int columns) : m_(rows), n_(columns) {
  w_.setZero(m_, n_);
  s_.setZero(m_, m_);
  shift_.setZero(m_);
  diagonal_.setZero(m_);
  product_.setZero(m_);
  inverse_pivot_.setZero(m_);
}

void SchurComplement::divide_by_block_factor(const BlockCholesky& factor) {
  const Eigen::MatrixXd& factors = factor.factors();
  for (std::size_t k = 0; k < factor.sizes().size(); ++k) {
    const int o = factor.offsets()[k];
    right_solve_by_tiles(&factors(o, 0), factors.outerStride(), &factor.inverse_diagonal()[o], factor.sizes()[k],
                         w_.col(o).data(), w_.outerStride(), m_);
  }
}

void SchurComplement::form() {
  lower_gram(w_.data(), w_.outerStride(), m_, n_, s_.data(), s_.outerStride());
  shift_.setZero();
}

Eigen::MatrixXd& SchurComplement::formed_elsewhere() {
  shift_.setZero();
  return s_;
}

bool SchurComplement::factor() {
  double* s = s_.data();
  const Eigen::Index ld = s_.outerStride();
  for (int r = 0; r < m_; ++r) {
    s[r + r * ld] += shift_(r);
    diagonal_(r) = s[r + r * ld];
  }
  if (!cholesky_by_tiles(s, ld, m_, inverse_pivot_.data())) return false;
  double smallest = std::numeric_limits<double>::infinity();
  for (int r = 0; r < m_; ++r) {
    // diagonal_(r) ≥ L_rr² > 0 here: the factorization succeeded.
    smallest = std::min(smallest, s[r + r * ld] * s[r + r * ld] / diagonal_(r));
  }
  smallest_pivot_ratio_ = smallest;
  return true;
}

void SchurComplement::solve_in_place(double* x) const {
  // Both substitutions column by column, multiplying by the pivots'
  // reciprocals: each step's update of the other entries is independent of
  // the others, so the only chain is one multiply and one subtract per row
  // (a dot-product form, or a division per row, makes it several times
  // longer at this size).
  const double* l = s_.data();
  const Eigen::Index ld = s_.outerStride();
  for (int k = 0; k < m_; ++k) {  // x ← L⁻¹ x
    const double xk = x[k] *= inverse_pivot_(k);
    const double* column = l + k * ld;
    for (int i = k + 1; i < m_; ++i) x[i] -= column[i] * xk;
  }
  for (int k = m_ - 1; k >= 0; --k) {  // x ← L⁻ᵀ x: row k of L is column k of Lᵀ
    const double xk = x[k] *= inverse_pivot_(k);
    for (int i = 0; i < k; ++i) x[i] -= l[k + i * ld] * xk;
  }
}

bool SchurComplement::rank_one_update(Eigen::VectorXd& u, double sign, double min_ratio) {
  // Givens-like sweep over the columns (LINPACK's dchud / dchdd), each
  // column's update a contiguous loop.
  double* l = s_.data();
  const Eigen::Index ld = s_.outerStride();
  double* x = u.data();
  for (int k = 0; k < m_; ++k) diagonal_(k) += sign * x[k] * x[k];
  for (int k = 0; k < m_; ++k) {
    if (x[k] == 0.0) continue;  // column k stays, and so does what is left of u
    double* column = l + k * ld;
    const double pivot = column[k];
    const double square = pivot * pivot + sign * x[k] * x[k];
    if (!(square > min_ratio * diagonal_(k)) || !(square > 0.0)) return false;
    const double updated = std::sqrt(square);
    const double c = updated / pivot, s = x[k] / pivot, inverse_c = pivot / updated;
    column[k] = updated;
    inverse_pivot_(k) = 1.0 / updated;
    for (int i = k + 1; i < m_; ++i) {
      const double entry = (column[i] + sign * s * x[i]) * inverse_c;
      x[i] = c * x[i] - s * entry;
      column[i] = entry;
    }
  }
  return true;
}

void SchurComplement::eliminate(Eigen::VectorXd& t, Eigen::VectorXd& v) {
  multiply(w_, t, product_);
  v = product_ - v;
  solve_in_place(v.data());
  t.noalias() -= w_.transpose() * v;
}

}  // namespace hps::qp::detail
