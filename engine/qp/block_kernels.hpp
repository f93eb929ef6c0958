#pragma once
// Kernels for the small diagonal blocks of H (sizes ~2-8), shared by the
// interior-point KKT system, the active-set working-set system and the
// SQP's convexity test of its Hessian blocks (internal).

#include <Eigen/Core>

#include <cmath>

namespace hps::qp::detail::kernels {

// Kernels for the small diagonal blocks (sizes ~2-8): plain loops on
// column-major storage beat Eigen's dynamic-size dispatch by a wide margin
// at these sizes, and the block path calls them hundreds of times a solve.

// Each kernel takes the block size as a template parameter when it is small
// (so the compiler unrolls it) and falls back to the run-time size.
template <int Fixed>
struct Size {
  static constexpr int fixed = Fixed;
  int value;
  constexpr int operator()() const { return Fixed > 0 ? Fixed : value; }
};

template <class Kernel>
inline void dispatch(int size, Kernel&& kernel) {
  switch (size) {
    case 1: kernel(Size<1>{1}); break;
    case 2: kernel(Size<2>{2}); break;
    case 3: kernel(Size<3>{3}); break;
    case 4: kernel(Size<4>{4}); break;
    case 5: kernel(Size<5>{5}); break;
    case 6: kernel(Size<6>{6}); break;
    default: kernel(Size<0>{size}); break;
  }
}

// The larger blocks (a plant of many states) are mostly structural zeros:
// a model's terms couple a few states each, so its Hessian block and the
// block's factor are sparse. Above the unrolled sizes the kernels below
// skip the terms whose factor entry is zero; every other entry sees its
// operations in the same order, so the numbers are the same (up to the
// sign of a zero).

// cholesky_in_place for a block above the unrolled sizes: column j loses
// a(:, k) a(j, k) for each k < j whose a(j, k) is not zero, in ascending k.
// On failure the block holds a partial factor (callers factor a copy).
inline bool sparse_cholesky_in_place(double* a, Eigen::Index lda, int n, double* inverse_diagonal) {
  for (int j = 0; j < n; ++j) {
    double* column = a + j * lda;
    for (int k = 0; k < j; ++k) {
      const double ajk = a[j + k * lda];
      if (ajk == 0.0) continue;
      const double* previous = a + k * lda;
      for (int i = j; i < n; ++i) column[i] -= previous[i] * ajk;
    }
    if (!(column[j] > 0.0)) return false;
    const double diagonal = std::sqrt(column[j]);
    column[j] = diagonal;
    const double inverse = 1.0 / diagonal;
    inverse_diagonal[j] = inverse;
    for (int i = j + 1; i < n; ++i) column[i] *= inverse;
  }
  return true;
}

// a = L Lᵀ in place (lower triangle), and inverse_diagonal[j] = 1 / L_jj;
// false if not numerically positive definite. Below the diagonal a column
// is multiplied by its pivot's reciprocal (as LAPACK's potrf does), and the
// substitutions below multiply by the reciprocals too: a division costs
// several multiplies, and these kernels run thousands of times a closed loop.
inline bool cholesky_in_place(double* a, Eigen::Index lda, int size, double* inverse_diagonal) {
  bool ok = true;
  dispatch(size, [&](auto n_) {
    const int n = n_();
    if constexpr (decltype(n_)::fixed == 0) {
      ok = sparse_cholesky_in_place(a, lda, n, inverse_diagonal);
    } else {
      for (int j = 0; j < n && ok; ++j) {
        double diagonal = a[j + j * lda];
        for (int k = 0; k < j; ++k) diagonal -= a[j + k * lda] * a[j + k * lda];
        if (!(diagonal > 0.0)) {
          ok = false;
          break;
        }
        diagonal = std::sqrt(diagonal);
        a[j + j * lda] = diagonal;
        const double inverse = 1.0 / diagonal;
        inverse_diagonal[j] = inverse;
        for (int i = j + 1; i < n; ++i) {
          double v = a[i + j * lda];
          for (int k = 0; k < j; ++k) v -= a[i + k * lda] * a[j + k * lda];
          a[i + j * lda] = v * inverse;
        }
      }
    }
  });
  return ok;
}

// x ← L⁻¹ x, column by column (each x_i loses L(i, k) x_k in ascending k,
// then is multiplied by 1 / L(i, i)).
inline void forward_substitute(const double* L, Eigen::Index lda, const double* inverse_diagonal, int size,
                               double* x) {
  dispatch(size, [&](auto n_) {
    const int n = n_();
    for (int k = 0; k < n; ++k) {
      x[k] *= inverse_diagonal[k];
      const double xk = x[k];
      for (int i = k + 1; i < n; ++i) x[i] -= L[i + k * lda] * xk;
    }
  });
}

// x ← L⁻ᵀ x.
inline void back_substitute(const double* L, Eigen::Index lda, const double* inverse_diagonal, int size, double* x) {
  dispatch(size, [&](auto n_) {
    const int n = n_();
    for (int i = n - 1; i >= 0; --i) {
      double v = x[i];
      for (int k = i + 1; k < n; ++k) v -= L[k + i * lda] * x[k];
      x[i] = v * inverse_diagonal[i];
    }
  });
}

// B ← B L⁻ᵀ for a panel B of `rows` rows and `size` columns (column-major,
// leading dimension ldb): column i loses L(i, j) × column j for j < i, then
// is multiplied by 1 / L(i, i). Each entry sees the same operations in the
// same order as the column expressions it replaces, without their per-call
// cost.
inline void right_solve_transposed(const double* L, Eigen::Index lda, const double* inverse_diagonal, int size,
                                   double* B, Eigen::Index ldb, Eigen::Index rows) {
  dispatch(size, [&](auto n_) {
    const int n = n_();
    for (int i = 0; i < n; ++i) {
      double* target = B + i * ldb;
      for (int j = 0; j < i; ++j) {
        const double l = L[i + j * lda];
        if constexpr (decltype(n_)::fixed == 0) {
          if (l == 0.0) continue;
        }
        const double* source = B + j * ldb;
        for (Eigen::Index r = 0; r < rows; ++r) target[r] -= l * source[r];
      }
      const double inverse = inverse_diagonal[i];
      for (Eigen::Index r = 0; r < rows; ++r) target[r] *= inverse;
    }
  });
}

// y = B x for a square block B.
inline void block_multiply(const double* B, Eigen::Index ldb, int size, const double* x, double* y) {
  dispatch(size, [&](auto n_) {
    const int n = n_();
    for (int i = 0; i < n; ++i) y[i] = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) y[i] += B[i + j * ldb] * x[j];
  });
}

}  // namespace hps::qp::detail::kernels
