// The mean and variance over strata from each stratum's unbiased estimate
// (engine/uq/methods/stratified_moments.hpp): exact for a mixture given its
// components, and, over repetitions of stratified sampling of a closed-form
// function, errors of the size of the combined standard errors.

#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "hps/uq/methods/stratified_moments.hpp"

namespace hps::uq {
namespace {

chaos::ControlVariateEstimate estimate(double mean, double variance, double mean_se, double variance_se,
                                       double covariance = 0.0) {
  chaos::ControlVariateEstimate e;
  e.mean = Eigen::VectorXd::Constant(1, mean);
  e.variance = Eigen::VectorXd::Constant(1, variance);
  e.mean_standard_error = Eigen::VectorXd::Constant(1, mean_se);
  e.variance_standard_error = Eigen::VectorXd::Constant(1, variance_se);
  e.mean_variance_covariance = Eigen::VectorXd::Constant(1, covariance);
  return e;
}

TEST(StratifiedMoments, IsTheMixturesMeanAndVarianceWithErrorsAddedInSquares) {
  // 0.25 · N(−1, 0.5) + 0.75 · N(2, 1): mean 1.25, variance
  // 0.25·0.5 + 0.75·1 + 0.25·(−2.25)² + 0.75·0.75² = 2.5625.
  const StratifiedMoments m =
      stratified_moments({0.25, 0.75}, {estimate(-1.0, 0.5, 0.1, 0.2, 0.01), estimate(2.0, 1.0, 0.3, 0.4, -0.02)});
  EXPECT_NEAR(m.mean(0), 1.25, 1e-15);
  EXPECT_NEAR(m.variance(0), 2.5625, 1e-14);
  EXPECT_NEAR(m.mean_standard_error(0), std::sqrt(0.0625 * 0.01 + 0.5625 * 0.09), 1e-15);
  const double variance_se2 = 0.0625 * (0.04 + 4.0 * 2.25 * 2.25 * 0.01 + 4.0 * -2.25 * 0.01) +
                              0.5625 * (0.16 + 4.0 * 0.75 * 0.75 * 0.09 + 4.0 * 0.75 * -0.02);
  EXPECT_NEAR(m.variance_standard_error(0), std::sqrt(variance_se2), 1e-14);
}

TEST(MixtureMoments, IsTheLawOfTotalVarianceWithANegativeComponentVarianceTakenAsZero) {
  // 0.2 · (mean 3, variance −0.1 → 0) + 0.8 · (mean −1, variance 2), two
  // outputs: mean −0.2 and variance 0.2 · 3.2² + 0.8 · (2 + 0.8²) = 4.16;
  // the second output is the first plus 1 (the variance does not move).
  const Eigen::Vector2d means_a(3.0, 4.0), means_b(-1.0, 0.0), variances_a(-0.1, -0.1), variances_b(2.0, 2.0);
  const MixtureMoments m = mixture_moments({0.2, 0.8}, {means_a, means_b}, {variances_a, variances_b});
  EXPECT_NEAR(m.mean(0), -0.2, 1e-15);
  EXPECT_NEAR(m.mean(1), 0.8, 1e-15);
  EXPECT_NEAR(m.variance(0), 4.16, 1e-14);
  EXPECT_NEAR(m.variance(1), 4.16, 1e-14);
  EXPECT_THROW(mixture_moments({1.0}, {}, {}), std::invalid_argument);
  EXPECT_THROW(mixture_moments({0.5, 0.5}, {means_a, means_b}, {variances_a}), std::invalid_argument);
  EXPECT_THROW(mixture_moments({0.5, 0.5}, {means_a, Eigen::VectorXd::Zero(3)}, {variances_a, variances_b}),
               std::invalid_argument);
}

TEST(StratifiedMoments, RefusesMismatchedStrata) {
  EXPECT_THROW(stratified_moments({1.0}, {}), std::invalid_argument);
  EXPECT_THROW(stratified_moments({0.5, 0.5}, {estimate(0.0, 1.0, 0.1, 0.1)}), std::invalid_argument);
  chaos::ControlVariateEstimate two = estimate(0.0, 1.0, 0.1, 0.1);
  two.mean = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(stratified_moments({0.5, 0.5}, {estimate(0.0, 1.0, 0.1, 0.1), two}), std::invalid_argument);
}

// y = x + 0.3 x², x ~ N(0, 1): mean 0.3, variance 1.18. Three strata of x
// cut at −1 and 0.5, 100 draws each by the truncated normal's quantile; each
// stratum's sample mean and variance with their standard errors and
// covariance. Without the covariance the variance's z had an RMS of 1.44,
// and 85 % were within 2.
TEST(StratifiedMoments, ErrorsOverRepetitionsAreTheSizeOfTheStandardErrors) {
  const boost::math::normal normal;
  const std::vector<double> cuts{-1.0, 0.5};
  std::vector<double> lower{0.0}, upper;
  for (const double c : cuts) {
    upper.push_back(boost::math::cdf(normal, c));
    lower.push_back(upper.back());
  }
  upper.push_back(1.0);
  std::vector<double> masses;
  for (std::size_t k = 0; k < lower.size(); ++k) masses.push_back(upper[k] - lower[k]);

  constexpr int kRepetitions = 400, kDraws = 100;
  std::mt19937_64 rng(2019);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double mean_z2 = 0.0, variance_z2 = 0.0;
  int mean_inside = 0, variance_inside = 0;
  for (int r = 0; r < kRepetitions; ++r) {
    std::vector<chaos::ControlVariateEstimate> strata;
    for (std::size_t k = 0; k < masses.size(); ++k) {
      std::vector<double> y;
      for (int i = 0; i < kDraws; ++i) {
        const double x = boost::math::quantile(normal, lower[k] + masses[k] * uniform(rng));
        y.push_back(x + 0.3 * x * x);
      }
      double mean = 0.0;
      for (const double v : y) mean += v / kDraws;
      double m2 = 0.0, m3 = 0.0, m4 = 0.0;
      for (const double v : y) {
        m2 += std::pow(v - mean, 2) / kDraws;
        m3 += std::pow(v - mean, 3) / kDraws;
        m4 += std::pow(v - mean, 4) / kDraws;
      }
      const double variance = m2 * kDraws / (kDraws - 1);
      strata.push_back(estimate(mean, variance, std::sqrt(variance / kDraws), std::sqrt((m4 - m2 * m2) / kDraws),
                                m3 / kDraws));
    }
    const StratifiedMoments m = stratified_moments(masses, strata);
    const double zm = (m.mean(0) - 0.3) / m.mean_standard_error(0);
    const double zv = (m.variance(0) - 1.18) / m.variance_standard_error(0);
    mean_z2 += zm * zm / kRepetitions;
    variance_z2 += zv * zv / kRepetitions;
    mean_inside += std::abs(zm) <= 2.0;
    variance_inside += std::abs(zv) <= 2.0;
  }
  EXPECT_GT(std::sqrt(mean_z2), 0.85);
  EXPECT_LT(std::sqrt(mean_z2), 1.2);
  EXPECT_GT(std::sqrt(variance_z2), 0.8);
  EXPECT_LT(std::sqrt(variance_z2), 1.3);
  EXPECT_GE(mean_inside, 0.90 * kRepetitions);
  EXPECT_LE(mean_inside, 0.99 * kRepetitions);
  EXPECT_GE(variance_inside, 0.88 * kRepetitions);
  EXPECT_LE(variance_inside, 0.99 * kRepetitions);
}

}  // namespace
}  // namespace hps::uq
