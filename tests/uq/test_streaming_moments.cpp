#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hps/uq/reduce/streaming_moments.hpp"

namespace hps::uq {
namespace {

TEST(StreamingMoments, MatchTwoPassFormulas) {
  std::mt19937_64 rng(5);
  std::gamma_distribution<double> gamma(2.0, 1.5);  // skewed, so skewness and kurtosis are tested
  const int n = 5000;
  std::vector<double> xs(n);
  StreamingMoments m(1, 2);
  for (int i = 0; i < n; ++i) {
    xs[i] = 1e3 + gamma(rng);  // an offset that would ruin a naive sum of squares
    Eigen::MatrixXd cell(1, 2);
    cell << xs[i], -2.0 * xs[i];
    m.add(cell);
  }
  double mean = 0;
  for (double x : xs) mean += x;
  mean /= n;
  double c2 = 0, c3 = 0, c4 = 0;
  for (double x : xs) {
    const double d = x - mean;
    c2 += d * d;
    c3 += d * d * d;
    c4 += d * d * d * d;
  }
  c2 /= n;
  c3 /= n;
  c4 /= n;
  EXPECT_NEAR(m.mean()(0, 0), mean, 1e-10);
  EXPECT_NEAR(m.variance()(0, 0), c2, 1e-10 * c2);
  EXPECT_NEAR(m.skewness()(0, 0), c3 / std::pow(c2, 1.5), 1e-9);
  EXPECT_NEAR(m.kurtosis()(0, 0), c4 / (c2 * c2), 1e-9);
  // The second column is −2 × the first: skewness flips, kurtosis stays.
  EXPECT_NEAR(m.skewness()(0, 1), -m.skewness()(0, 0), 1e-9);
  EXPECT_NEAR(m.kurtosis()(0, 1), m.kurtosis()(0, 0), 1e-9);
  EXPECT_NEAR(m.mean_standard_error()(0, 0), std::sqrt(c2 * n / (n - 1.0) / n), 1e-12);
  EXPECT_NEAR(m.variance_standard_error()(0, 0), std::sqrt((c4 - c2 * c2 * (n - 3.0) / (n - 1.0)) / n), 1e-9);
  EXPECT_EQ(m.count(), n);
}

TEST(StreamingMoments, ConstantCellsHaveNanShape) {
  StreamingMoments m(1, 1);
  for (int i = 0; i < 10; ++i) m.add(Eigen::MatrixXd::Constant(1, 1, 0.27));
  EXPECT_EQ(m.variance()(0, 0), 0.0);
  EXPECT_TRUE(std::isnan(m.skewness()(0, 0)));
  EXPECT_TRUE(std::isnan(m.kurtosis()(0, 0)));
  EXPECT_EQ(m.minimum()(0, 0), 0.27);
  EXPECT_EQ(m.maximum()(0, 0), 0.27);
}

}  // namespace
}  // namespace hps::uq
