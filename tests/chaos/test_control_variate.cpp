// The cross-fitted control variate: unbiased moments with honest standard
// errors and covariance, checked over repetitions against closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "hps/chaos/control_variate.hpp"
#include "hps/chaos/sparse_expansion.hpp"

namespace hps::chaos {
namespace {

// y = exp(0.3 ξ1) + ξ2² + 0.2 ξ1 ξ3, ξ ~ N(0, I₃): mean e^{0.045} + 1,
// variance e^{0.18} − e^{0.09} + 2 + 0.04 (the three terms are uncorrelated).
double f(const Eigen::VectorXd& x) { return std::exp(0.3 * x(0)) + x(1) * x(1) + 0.2 * x(0) * x(2); }

struct Repetition {
  ControlVariateEstimate estimate;
};

Repetition repetition(unsigned seed, int n) {
  const std::vector<Germ> germs(3, Germ::hermite());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd xi(3, n), y(1, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 3; ++i) xi(i, j) = normal(rng);
    y(0, j) = f(xi.col(j));
  }
  SparseExpansionOptions options;
  options.max_degree = 2;  // deliberately too low for exp: the surrogate is biased
  options.q = 1.0;         // the full degree-2 set, ξ1 ξ3 included
  std::vector<int> fold(static_cast<std::size_t>(n));
  std::vector<Expansion> surrogates;
  for (int k = 0; k < 5; ++k) {
    std::vector<int> others;
    for (int j = 0; j < n; ++j) {
      fold[static_cast<std::size_t>(j)] = j % 5;
      if (j % 5 != k) others.push_back(j);
    }
    Eigen::MatrixXd x(3, static_cast<Eigen::Index>(others.size())), v(1, static_cast<Eigen::Index>(others.size()));
    for (std::size_t m = 0; m < others.size(); ++m) {
      x.col(static_cast<Eigen::Index>(m)) = xi.col(others[m]);
      v.col(static_cast<Eigen::Index>(m)) = y.col(others[m]);
    }
    // Each fold's surrogate chosen and fitted without the fold, as a study's.
    surrogates.push_back(fit_sparse_expansion(germs, x, v, {0}, options).expansion);
  }
  return {control_variate_moments(surrogates, fold, xi, y)};
}

TEST(ControlVariate, IntervalsCoverTheClosedFormOverRepetitions) {
  const double mean = std::exp(0.045) + 1.0;
  const double variance = std::exp(0.18) - std::exp(0.09) + 2.0 + 0.04;
  const int repetitions = 200;
  int mean_inside = 0, variance_inside = 0;
  double reduction = 0.0;
  for (int r = 0; r < repetitions; ++r) {
    const ControlVariateEstimate e = repetition(100 + static_cast<unsigned>(r), 200).estimate;
    mean_inside += std::abs(e.mean(0) - mean) <= 1.96 * e.mean_standard_error(0);
    variance_inside += std::abs(e.variance(0) - variance) <= 1.96 * e.variance_standard_error(0);
    reduction += std::pow(e.plain_mean_standard_error(0) / e.mean_standard_error(0), 2) / repetitions;
  }
  // 95 % intervals: 190 of 200 expected; a binomial 99.9 % band is [176, 199].
  EXPECT_GE(mean_inside, 176);
  EXPECT_LE(mean_inside, 199);
  EXPECT_GE(variance_inside, 172);  // the variance's interval is asymptotic (delta method): a little looser
  EXPECT_LE(variance_inside, 199);
  // The degree-2 surrogate leaves only exp's cubic and higher terms: the
  // residual variance is far below y's.
  EXPECT_GT(reduction, 100.0);
}

TEST(ControlVariate, PlainPartIsTheSampleMeanAndPopulationVariance) {
  const ControlVariateEstimate e = repetition(5, 100).estimate;
  // Recompute the plain statistics independently.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  std::vector<double> y;
  for (int j = 0; j < 100; ++j) {
    Eigen::VectorXd x(3);
    for (int i = 0; i < 3; ++i) x(i) = normal(rng);
    y.push_back(f(x));
  }
  double m = 0.0, v = 0.0;
  for (const double yi : y) m += yi / 100.0;
  for (const double yi : y) v += (yi - m) * (yi - m) / 100.0;
  EXPECT_NEAR(e.plain_mean(0), m, 1e-12);
  EXPECT_NEAR(e.plain_variance(0), v, 1e-12);
  EXPECT_NEAR(e.plain_mean_standard_error(0), std::sqrt(v * 100.0 / 99.0 / 100.0), 1e-12);
}

// With a zero surrogate the estimate is plain Monte Carlo: for y = ξ², a
// χ²₁ of third central moment 8, its mean's and variance's estimates have
// the covariance 8 / N, which a combination over strata needs.
TEST(ControlVariate, ReportsTheCovarianceOfItsMeanAndVarianceEstimates) {
  const Expansion zero(PolynomialBasis({Germ::hermite()}, MultiIndexSet::total_degree(1, 0)), Eigen::MatrixXd::Zero(1, 1));
  const std::vector<Expansion> surrogates(5, zero);
  constexpr int kRepetitions = 400, kRuns = 200;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::vector<int> fold(kRuns);
  for (int j = 0; j < kRuns; ++j) fold[static_cast<std::size_t>(j)] = j % 5;
  std::vector<double> means, variances;
  double reported = 0.0;
  for (int r = 0; r < kRepetitions; ++r) {
    Eigen::MatrixXd xi(1, kRuns), y(1, kRuns);
    for (int j = 0; j < kRuns; ++j) {
      xi(0, j) = normal(rng);
      y(0, j) = xi(0, j) * xi(0, j);
    }
    const ControlVariateEstimate e = control_variate_moments(surrogates, fold, xi, y);
    means.push_back(e.mean(0));
    variances.push_back(e.variance(0));
    reported += e.mean_variance_covariance(0) / kRepetitions;
  }
  double mean_of_means = 0.0, mean_of_variances = 0.0, spread = 0.0;
  for (int r = 0; r < kRepetitions; ++r) {
    mean_of_means += means[static_cast<std::size_t>(r)] / kRepetitions;
    mean_of_variances += variances[static_cast<std::size_t>(r)] / kRepetitions;
  }
  for (int r = 0; r < kRepetitions; ++r) {
    spread += (means[static_cast<std::size_t>(r)] - mean_of_means) *
              (variances[static_cast<std::size_t>(r)] - mean_of_variances) / (kRepetitions - 1);
  }
  const double expected = 8.0 / kRuns;
  EXPECT_NEAR(reported, expected, 0.15 * expected);
  EXPECT_NEAR(spread, expected, 0.25 * expected);
}

TEST(ControlVariate, RefusesMismatchedInput) {
  const Expansion constant(PolynomialBasis({Germ::hermite()}, MultiIndexSet::total_degree(1, 0)), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_THROW(control_variate_moments({constant}, {0, 1}, Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 2)),
               std::invalid_argument);
  EXPECT_THROW(control_variate_moments({constant}, {0}, Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
