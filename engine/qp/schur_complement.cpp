#include "hps/qp/schur_complement.hpp"

#include "hps/qp/block_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace hps::qp::detail {

namespace {

// Two doubles in one register (GCC's and Clang's vector extension: SSE2 on
// x86-64, NEON on arm64). Each lane computes what the scalar code would, so
// the result does not depend on whether a register holds one or two.
using Pair = double __attribute__((vector_size(2 * sizeof(double))));
// The same at a double's alignment, to read and write pairs anywhere in a
// column (GCC and Clang let a vector of doubles alias doubles).
using UnalignedPair = double __attribute__((vector_size(2 * sizeof(double)), aligned(alignof(double))));

Pair load(const double* p) { return *reinterpret_cast<const UnalignedPair*>(p); }

void store(double* p, Pair v) { *reinterpret_cast<UnalignedPair*>(p) = v; }

// Rows i, i+1, … of an m-row column in tiles of eight, then one tile of six,
// four or two: calls tile(std::integral_constant<int, pairs>{}, row) for
// each and returns the first row left over (m − 1 when m − i is odd, else m).
template <class Tile>
int by_tiles(int i, int m, Tile&& tile) {
  for (; i + 7 < m; i += 8) tile(std::integral_constant<int, 4>{}, i);
  switch ((m - i) / 2) {
    case 3: tile(std::integral_constant<int, 3>{}, i); break;
    case 2: tile(std::integral_constant<int, 2>{}, i); break;
    case 1: tile(std::integral_constant<int, 1>{}, i); break;
    default: break;
  }
  return i + (m - i) / 2 * 2;
}

// S(i, j) = Σ_k W(i, k) W(j, k) for i ≥ j, summed in ascending k (W is
// m × n, column-major). A tile of 2 × Pairs rows (up to eight) by two
// columns of S stays in registers over the whole sum.
template <int Pairs>
void gram_tile(const double* w, Eigen::Index ldw, int n, int i, int j, double* s, Eigen::Index lds) {
  Pair first[Pairs] = {}, second[Pairs] = {};
  for (int k = 0; k < n; ++k) {
    const double* column = w + k * ldw;
    const double c0 = column[j], c1 = column[j + 1];
    for (int r = 0; r < Pairs; ++r) {
      const Pair rows = load(column + i + 2 * r);
      first[r] += rows * c0;
      second[r] += rows * c1;
    }
  }
  for (int r = 0; r < Pairs; ++r) {
    store(s + i + 2 * r + j * lds, first[r]);
    store(s + i + 2 * r + (j + 1) * lds, second[r]);
  }
}

void lower_gram(const double* w, Eigen::Index ldw, int m, int n, double* s, Eigen::Index lds) {
  int j = 0;
  for (; j + 1 < m; j += 2) {
    // (The tile at i = j also writes S(j, j + 1), above the diagonal: unused.)
    const int i = by_tiles(j, m, [&](auto pairs, int row) { gram_tile<pairs()>(w, ldw, n, row, j, s, lds); });
    if (i < m) {  // an odd row left below the tiles
      double c0 = 0.0, c1 = 0.0;
      for (int k = 0; k < n; ++k) {
        const double* column = w + k * ldw;
        c0 += column[i] * column[j];
        c1 += column[i] * column[j + 1];
      }
      s[i + j * lds] = c0;
      s[i + (j + 1) * lds] = c1;
    }
  }
  if (j < m) {  // an odd m leaves the last diagonal entry
    double c = 0.0;
    for (int k = 0; k < n; ++k) c += w[j + k * ldw] * w[j + k * ldw];
    s[j + j * lds] = c;
  }
}

// Column j of the Cholesky factor before its division by the pivot, rows i
// to i + 2 Pairs − 1: a(i, j) − Σ_{k<j} a(i, k) a(j, k), in ascending k (the
// order of kernels::cholesky_in_place), the partial sums in registers.
template <int Pairs>
void factor_tile(double* a, Eigen::Index lda, int i, int j) {
  double* column = a + j * lda;
  Pair sum[Pairs];
  for (int r = 0; r < Pairs; ++r) sum[r] = load(column + i + 2 * r);
  for (int k = 0; k < j; ++k) {
    const double* previous = a + k * lda;
    const double l = previous[j];
    for (int r = 0; r < Pairs; ++r) sum[r] -= load(previous + i + 2 * r) * l;
  }
  for (int r = 0; r < Pairs; ++r) store(column + i + 2 * r, sum[r]);
}

// a = L Lᵀ in place (lower triangle, m × m): kernels::cholesky_in_place's
// operations in its order, by tiles of up to eight rows. False if a pivot
// is not positive.
bool cholesky_by_tiles(double* a, Eigen::Index lda, int m) {
  for (int j = 0; j < m; ++j) {
    const int i = by_tiles(j, m, [&](auto pairs, int row) { factor_tile<pairs()>(a, lda, row, j); });
    double* column = a + j * lda;
    if (i < m) {
      for (int k = 0; k < j; ++k) column[i] -= a[i + k * lda] * a[j + k * lda];
    }
    if (!(column[j] > 0.0)) return false;
    const double pivot = std::sqrt(column[j]);
    column[j] = pivot;
    for (int r = j + 1; r < m; ++r) column[r] /= pivot;
  }
  return true;
}

}  // namespace

SchurComplement::SchurComplement(int rows, int columns) : m_(rows), n_(columns) {
  w_.setZero(m_, n_);
  s_.setZero(m_, m_);
  shift_.setZero(m_);
  diagonal_.setZero(m_);
  product_.setZero(m_);
}

void SchurComplement::form() {
  lower_gram(w_.data(), w_.outerStride(), m_, n_, s_.data(), s_.outerStride());
  shift_.setZero();
}

bool SchurComplement::factor() {
  double* s = s_.data();
  const Eigen::Index ld = s_.outerStride();
  for (int r = 0; r < m_; ++r) {
    s[r + r * ld] += shift_(r);
    diagonal_(r) = s[r + r * ld];
  }
  if (!cholesky_by_tiles(s, ld, m_)) return false;
  double smallest = std::numeric_limits<double>::infinity();
  for (int r = 0; r < m_; ++r) {
    // diagonal_(r) ≥ L_rr² > 0 here: the factorization succeeded.
    smallest = std::min(smallest, s[r + r * ld] * s[r + r * ld] / diagonal_(r));
  }
  smallest_pivot_ratio_ = smallest;
  return true;
}

void SchurComplement::eliminate(Eigen::VectorXd& t, Eigen::VectorXd& v) {
  product_.noalias() = w_ * t;
  v = product_ - v;
  kernels::forward_substitute(s_.data(), s_.outerStride(), m_, v.data());
  kernels::back_substitute(s_.data(), s_.outerStride(), m_, v.data());
  t.noalias() -= w_.transpose() * v;
}

}  // namespace hps::qp::detail
