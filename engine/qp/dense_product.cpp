#include "hps/qp/dense_product.hpp"

#include "hps/qp/simd_lanes.hpp"
#include "hps/simd_clones.hpp"

namespace hps::qp::detail {

namespace {

// Rows i to i + Rows − 1 of y = A x, their sums in one register.
template <int Rows>
[[gnu::always_inline]] inline void product_tile(const double* a, Eigen::Index lda, int n, const double* x, double* y,
                                                int i) {
  Lanes<Rows> sum = lanes<Rows>(a + i) * x[0];
  for (int k = 1; k < n; ++k) sum += lanes<Rows>(a + i + k * lda) * x[k];
  lanes<Rows>(y + i) = sum;
}

HPS_SIMD_CLONES void product_by_tiles(const double* a, Eigen::Index lda, int m, int n, const double* x, double* y) {
  if (n == 0) {
    for (int i = 0; i < m; ++i) y[i] = 0.0;
    return;
  }
  const int i = by_tiles(0, m, [&](auto rows, int row) __attribute__((always_inline)) {
    product_tile<rows()>(a, lda, n, x, y, row);
  });
  if (i < m) {  // an odd row left below the tiles
    double sum = a[i] * x[0];
    for (int k = 1; k < n; ++k) sum += a[i + k * lda] * x[k];
    y[i] = sum;
  }
}

}  // namespace

void multiply(const Eigen::MatrixXd& a, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> y) {
  product_by_tiles(a.data(), a.outerStride(), static_cast<int>(a.rows()), static_cast<int>(a.cols()), x.data(),
                   y.data());
}

}  // namespace hps::qp::detail
