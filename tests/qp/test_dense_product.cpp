// The QP's dense product y = A x: bit for bit as a scalar loop summing each
// entry in ascending column order (whichever SIMD clone the CPU runs), and
// equal to Eigen's product to rounding.

#include "hps/qp/dense_product.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hps::qp::detail {
namespace {

TEST(DenseProduct, SumsEachEntryInColumnOrderOnEveryTile) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> normal;
  // Row counts around every tile boundary (tiles of 8, 4 and 2 rows and an
  // odd row), the CSTR's QP (20 and 21 × 38), and no columns at all.
  for (const int m : {1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 20, 21, 33}) {
    for (const int n : {0, 1, 2, 5, 38}) {
      SCOPED_TRACE(::testing::Message() << m << " x " << n);
      Eigen::MatrixXd a(m, n);
      for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index i = 0; i < m; ++i) a(i, j) = normal(rng);
      Eigen::VectorXd x(n);
      for (Eigen::Index k = 0; k < n; ++k) x(k) = normal(rng);
      Eigen::VectorXd y = Eigen::VectorXd::Constant(m + 2, 99.0);
      multiply(a, x, y.head(m));

      Eigen::VectorXd expected = Eigen::VectorXd::Zero(m);
      for (int i = 0; i < m; ++i) {
        if (n == 0) continue;
        double sum = a(i, 0) * x(0);
        for (int k = 1; k < n; ++k) sum += a(i, k) * x(k);
        expected(i) = sum;
      }
      EXPECT_EQ(y.head(m), expected);
      EXPECT_EQ(y.tail(2), Eigen::VectorXd::Constant(2, 99.0));  // nothing written past m
      const Eigen::VectorXd eigen = a * x;
      EXPECT_LE((y.head(m) - eigen).lpNorm<Eigen::Infinity>(), 1e-13 * (1.0 + eigen.lpNorm<Eigen::Infinity>()));
    }
  }
}

}  // namespace
}  // namespace hps::qp::detail
