// The cross-fitted control variate: unbiased moments with honest standard
// errors and covariance, checked over repetitions against closed forms;
// with a surrogate that carries no information, standard errors those of
// plain Monte Carlo (the coefficient β falls to 0).

#include <gtest/gtest.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "hps/chaos/control_variate.hpp"
#include "hps/chaos/control_variate_coefficient.hpp"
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
  double reduction = 0.0, smallest_coefficient = 1.0;
  for (int r = 0; r < repetitions; ++r) {
    const ControlVariateEstimate e = repetition(100 + static_cast<unsigned>(r), 200).estimate;
    smallest_coefficient = std::min({smallest_coefficient, e.mean_coefficient(0), e.second_moment_coefficient(0)});
    mean_inside += std::abs(e.mean(0) - mean) <= 1.96 * e.mean_standard_error(0);
    variance_inside += std::abs(e.variance(0) - variance) <= 1.96 * e.variance_standard_error(0);
    reduction += std::pow(e.plain_mean_standard_error(0) / e.mean_standard_error(0), 2) / repetitions;
  }
  // 95 % intervals: 190 of 200 expected; a binomial 99.9 % band is [176, 199].
  EXPECT_GE(mean_inside, 176);
  EXPECT_LE(mean_inside, 199);
  // The variance's interval is asymptotic (delta method) and its β is fitted
  // to the same runs: looser.
  EXPECT_GE(variance_inside, 165);
  EXPECT_LE(variance_inside, 199);
  // The degree-2 surrogate leaves only exp's cubic and higher terms: the
  // residual variance is far below y's.
  EXPECT_GT(reduction, 100.0);
  // A good surrogate keeps its full weight.
  EXPECT_GT(smallest_coefficient, 0.95);
}

// A surrogate of runs that do not depend on the inputs: y = η, an
// independent N(0, 1) beside ξ ~ N(0, I₃), and each fold's surrogate the
// least-squares fit of the other folds' y on all 20 polynomials of degree
// ≤ 3 in ξ. It follows the noise of the runs it was fitted to; at the
// held-out runs its predictions are noise with about 20 / 80 of y's
// variance, which with β = 1 adds to the estimate's.
ControlVariateEstimate uninformed_repetition(unsigned seed, int n) {
  const PolynomialBasis basis(std::vector<Germ>(3, Germ::hermite()), MultiIndexSet::total_degree(3, 3));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd xi(3, n), y(1, n), psi(n, basis.size());
  Eigen::VectorXd phi(basis.size());
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < 3; ++i) xi(i, j) = normal(rng);
    y(0, j) = normal(rng);
    basis.evaluate(xi.col(j), phi);
    psi.row(j) = phi.transpose();
  }
  std::vector<int> fold(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) fold[static_cast<std::size_t>(j)] = j % 5;
  std::vector<Expansion> surrogates;
  for (int k = 0; k < 5; ++k) {
    std::vector<int> others;
    for (int j = 0; j < n; ++j) {
      if (j % 5 != k) others.push_back(j);
    }
    Eigen::MatrixXd a(static_cast<Eigen::Index>(others.size()), basis.size());
    Eigen::VectorXd b(static_cast<Eigen::Index>(others.size()));
    for (std::size_t m = 0; m < others.size(); ++m) {
      a.row(static_cast<Eigen::Index>(m)) = psi.row(others[m]);
      b(static_cast<Eigen::Index>(m)) = y(0, others[m]);
    }
    const Eigen::VectorXd coefficients = a.colPivHouseholderQr().solve(b);
    surrogates.emplace_back(basis, Eigen::MatrixXd(coefficients));
  }
  return control_variate_moments(surrogates, fold, xi, y);
}

TEST(ControlVariate, UninformedSurrogateGivesPlainMonteCarloErrorsAndCovers) {
  const int repetitions = 300, n = 100;
  int mean_inside = 0, variance_inside = 0;
  double mean_ratio = 0.0, variance_ratio = 0.0, mean_coefficient = 0.0;
  for (int r = 0; r < repetitions; ++r) {
    const ControlVariateEstimate e = uninformed_repetition(7000 + static_cast<unsigned>(r), n);
    mean_inside += std::abs(e.mean(0)) <= 1.96 * e.mean_standard_error(0);
    variance_inside += std::abs(e.variance(0) - 1.0) <= 1.96 * e.variance_standard_error(0);
    mean_ratio += e.mean_standard_error(0) / e.plain_mean_standard_error(0) / repetitions;
    variance_ratio += e.variance_standard_error(0) / e.plain_variance_standard_error(0) / repetitions;
    mean_coefficient += e.mean_coefficient(0) / repetitions;
  }
  // The standard errors within a few % of plain Monte Carlo's on the same
  // runs (β = 1 makes them ~12 % larger here); β near 0 on average (a
  // clipped slope of noise: half the time 0, otherwise small).
  EXPECT_LT(mean_ratio, 1.03);
  EXPECT_GT(mean_ratio, 0.97);
  EXPECT_LT(variance_ratio, 1.03);
  EXPECT_GT(variance_ratio, 0.97);
  EXPECT_LT(mean_coefficient, 0.15);
  // 95 % intervals of the closed-form mean 0 and variance 1: 285 of 300
  // expected; a binomial 99.9 % band is [270, 296]. The variance's interval
  // is asymptotic (delta method) from 100 runs: a little looser.
  EXPECT_GE(mean_inside, 270);
  EXPECT_LE(mean_inside, 297);
  EXPECT_GE(variance_inside, 262);
  EXPECT_LE(variance_inside, 297);
}

TEST(ControlVariate, CoefficientIsTheClippedLeastSquaresSlope) {
  Eigen::MatrixXd g(4, 5), y(4, 5);
  g.row(0) << -2, -1, 0, 1, 2;
  y.row(0) = 0.5 * g.row(0).array() + 3.0;  // slope 0.5
  g.row(1) = g.row(0);
  y.row(1) = 2.0 * g.row(0);                // slope 2: clipped to 1
  g.row(2) = g.row(0);
  y.row(2) = -g.row(0);                     // slope −1: clipped to 0
  g.row(3).setConstant(1.0);                // no spread: 0
  y.row(3) = g.row(0);
  const Eigen::VectorXd beta = control_variate_coefficient(y, g);
  EXPECT_NEAR(beta(0), 0.5, 1e-15);
  EXPECT_EQ(beta(1), 1.0);
  EXPECT_EQ(beta(2), 0.0);
  EXPECT_EQ(beta(3), 0.0);
  EXPECT_THROW(control_variate_coefficient(y, g.leftCols(4)), std::invalid_argument);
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
  EXPECT_THROW(control_variate_moments({constant}, {0, 0}, Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
