// Sparse regression of polynomial chaos expansions: exact recovery of sparse
// polynomials, the leave-one-out error against brute-force refits, and the
// Ishigami function's known moments and Sobol indices.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/LU>
#include <Eigen/QR>

#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/polynomial_basis.hpp"
#include "hps/chaos/sparse_expansion.hpp"
#include "hps/chaos/sparse_regression.hpp"

namespace hps::chaos {
namespace {

using std::numbers::pi;

Eigen::MatrixXd random_germ_points(const std::vector<Germ>& germs, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd xi(static_cast<Eigen::Index>(germs.size()), n);
  for (int j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < germs.size(); ++i) {
      xi(static_cast<Eigen::Index>(i), j) = germs[i].family == GermFamily::Hermite ? normal(rng) : uniform(rng);
    }
  }
  return xi;
}

Eigen::MatrixXd basis_matrix(const PolynomialBasis& basis, const Eigen::MatrixXd& xi) {
  Eigen::MatrixXd psi(xi.cols(), basis.size());
  Eigen::VectorXd phi(basis.size());
  for (Eigen::Index n = 0; n < xi.cols(); ++n) {
    basis.evaluate(xi.col(n), phi);
    psi.row(n) = phi.transpose();
  }
  return psi;
}

TEST(SparseRegression, RecoversTheTermsOfASparsePolynomialInEightDimensions) {
  const std::vector<Germ> germs(8, Germ::hermite());
  const MultiIndexSet set = MultiIndexSet::total_degree(8, 3);  // 165 candidates
  const PolynomialBasis basis(germs, set);
  const Eigen::MatrixXd xi = random_germ_points(germs, 80, 7);
  const Eigen::MatrixXd psi = basis_matrix(basis, xi);
  // y = 1 + 2 Φ_k1 − 0.5 Φ_k2 + 0.25 Φ_k3 for three terms of degree 1, 2, 3.
  const std::vector<int> truth{0, 3, 20, 120};
  const std::vector<double> value{1.0, 2.0, -0.5, 0.25};
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(80, 2);
  for (std::size_t t = 0; t < truth.size(); ++t) {
    y.col(0) += value[t] * psi.col(truth[t]);
    y.col(1) += 3.0 * value[t] * psi.col(truth[t]);  // a second output of the same shape
  }
  const SparseSelection s = select_terms(psi, y);
  ASSERT_GE(s.terms.size(), truth.size());
  std::vector<int> first(s.terms.begin(), s.terms.begin() + 4);
  std::sort(first.begin(), first.end());
  EXPECT_EQ(first, truth);
  EXPECT_LT(s.loo_error, 1e-20);
  const Eigen::MatrixXd c = least_squares(psi, s.terms, y);
  for (std::size_t t = 0; t < s.terms.size(); ++t) {
    const auto at = std::find(truth.begin(), truth.end(), s.terms[t]);
    const double expected = at == truth.end() ? 0.0 : value[static_cast<std::size_t>(at - truth.begin())];
    EXPECT_NEAR(c(static_cast<Eigen::Index>(t), 0), expected, 1e-10) << "term " << s.terms[t];
    EXPECT_NEAR(c(static_cast<Eigen::Index>(t), 1), 3.0 * expected, 1e-10) << "term " << s.terms[t];
  }
}

TEST(SparseRegression, LeaveOneOutErrorMatchesRefitsWithoutEachRun) {
  const std::vector<Germ> germs(3, Germ::legendre());
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(3, 4));
  const int n = 40;
  const Eigen::MatrixXd xi = random_germ_points(germs, n, 3);
  const Eigen::MatrixXd psi = basis_matrix(basis, xi);
  Eigen::MatrixXd y(n, 1);
  for (int j = 0; j < n; ++j) y(j, 0) = std::exp(0.7 * xi(0, j)) * std::cos(xi(1, j)) + 0.3 * xi(2, j) * xi(2, j);
  SparseRegressionOptions options;
  options.max_terms = 12;
  options.patience = 100;
  const SparseSelection s = select_terms(psi, y, options);
  ASSERT_EQ(s.loo_path.size(), 12u);
  // Brute force for the first m chosen terms: refit without run i, predict it.
  for (const int m : {3, 7, 12}) {
    Eigen::MatrixXd a(n, m);
    for (int k = 0; k < m; ++k) a.col(k) = psi.col(s.path[static_cast<std::size_t>(k)]);
    double press = 0.0;
    for (int i = 0; i < n; ++i) {
      Eigen::MatrixXd a_i(n - 1, m);
      Eigen::VectorXd y_i(n - 1);
      for (int j = 0, r = 0; j < n; ++j) {
        if (j == i) continue;
        a_i.row(r) = a.row(j);
        y_i(r++) = y(j, 0);
      }
      const Eigen::VectorXd c = Eigen::HouseholderQR<Eigen::MatrixXd>(a_i).solve(y_i);
      const double e = y(i, 0) - a.row(i).dot(c);
      press += e * e;
    }
    const double trace = (a.transpose() * a).inverse().trace();
    const double correction = static_cast<double>(n) / (n - m) * (1.0 + trace);
    const double variance = (y.array() - y.mean()).square().sum();
    EXPECT_NEAR(s.loo_path[static_cast<std::size_t>(m - 1)], correction * press / variance,
                1e-9 * correction * press / variance)
        << "m=" << m;
  }
}

TEST(SparseRegression, EachStepAddsTheCandidateThatLowersTheResidualMost) {
  // Orthogonal least squares by brute force: at every step, the least-squares
  // residual of the chosen terms plus each candidate in turn (Householder QR
  // on the original columns, two outputs summed); the candidate with the
  // smallest residual must be the one select_terms adds. Hermite germs of
  // degree up to 4 in 4 dimensions: correlated columns at 60 random runs.
  const std::vector<Germ> germs(4, Germ::hermite());
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(4, 4));
  const int n = 60;
  const Eigen::MatrixXd xi = random_germ_points(germs, n, 11);
  const Eigen::MatrixXd psi = basis_matrix(basis, xi);
  Eigen::MatrixXd y(n, 2);
  for (int j = 0; j < n; ++j) {
    y(j, 0) = std::exp(0.4 * xi(0, j)) + xi(1, j) * xi(2, j) + 0.1 * xi(3, j);
    y(j, 1) = std::sin(xi(1, j)) * (1.0 + 0.2 * xi(0, j) * xi(0, j));
  }
  SparseRegressionOptions options;
  options.max_terms = 20;
  options.patience = 100;
  const SparseSelection s = select_terms(psi, y, options);
  ASSERT_EQ(s.path.size(), 20u);
  ASSERT_EQ(s.path[0], 0);
  const auto residual_of = [&](const std::vector<int>& columns) {
    Eigen::MatrixXd a(n, static_cast<Eigen::Index>(columns.size()));
    for (std::size_t k = 0; k < columns.size(); ++k) a.col(static_cast<Eigen::Index>(k)) = psi.col(columns[k]);
    return (y - a * Eigen::HouseholderQR<Eigen::MatrixXd>(a).solve(y)).squaredNorm();
  };
  std::vector<int> chosen{0};
  for (std::size_t step = 1; step < s.path.size(); ++step) {
    double best = std::numeric_limits<double>::infinity(), second = best;
    int pick = -1;
    for (int j = 1; j < psi.cols(); ++j) {
      if (std::find(chosen.begin(), chosen.end(), j) != chosen.end()) continue;
      std::vector<int> with = chosen;
      with.push_back(j);
      const double r = residual_of(with);
      if (r < best) {
        second = best;
        best = r;
        pick = j;
      } else if (r < second) {
        second = r;
      }
    }
    // A near tie could go either way in rounding; this design has none.
    ASSERT_GT(second - best, 1e-9 * best) << "step " << step;
    EXPECT_EQ(s.path[step], pick) << "step " << step;
    chosen.push_back(s.path[step]);
  }
}

// Ishigami: y = sin ξ1 + a sin² ξ2 + b ξ3⁴ sin ξ1, ξ_i ~ U(−π, π), with
// a = 7, b = 0.1. Mean a / 2; variance a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2; Sobol
// indices in closed form (Sobol' & Levitan 1999).
TEST(SparseExpansion, IshigamiMomentsAndSobolIndicesFromThreeHundredRandomRuns) {
  const double a = 7.0, b = 0.1;
  const std::vector<Germ> germs(3, Germ::legendre());
  const int n = 300;
  const Eigen::MatrixXd xi = random_germ_points(germs, n, 2019);
  Eigen::MatrixXd values(1, n);
  for (int j = 0; j < n; ++j) {
    const double x1 = pi * xi(0, j), x2 = pi * xi(1, j), x3 = pi * xi(2, j);
    values(0, j) = std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1);
  }
  SparseExpansionOptions options;
  options.max_degree = 14;
  options.q = 1.0;
  const SparseExpansionFit fit = fit_sparse_expansion(germs, xi, values, {0}, options);
  const double variance = a * a / 8 + b * std::pow(pi, 4) / 5 + b * b * std::pow(pi, 8) / 18 + 0.5;
  const double v1 = 0.5 * std::pow(1 + b * std::pow(pi, 4) / 5, 2), v2 = a * a / 8;
  const double v13 = b * b * std::pow(pi, 8) * (1.0 / 18 - 1.0 / 50);
  EXPECT_NEAR(fit.expansion.mean()(0), a / 2, 0.02);
  EXPECT_NEAR(fit.expansion.variance()(0), variance, 0.01 * variance);
  const Eigen::MatrixXd first = fit.expansion.first_order_sobol(), total = fit.expansion.total_sobol();
  EXPECT_NEAR(first(0, 0), v1 / variance, 0.01);
  EXPECT_NEAR(first(1, 0), v2 / variance, 0.01);
  EXPECT_NEAR(first(2, 0), 0.0, 0.01);
  EXPECT_NEAR(total(0, 0), (v1 + v13) / variance, 0.01);
  EXPECT_NEAR(total(2, 0), v13 / variance, 0.01);
  EXPECT_LT(fit.groups[0].loo_error, 1e-3);
  EXPECT_LT(fit.expansion.basis().size(), 120);  // sparse: the full degree-14 set has 680 terms
}

TEST(SparseExpansion, GroupsChooseTheirOwnTermsAndRefitKeepsThem) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::legendre(), Germ::hermite()};
  const int n = 60;
  const Eigen::MatrixXd xi = random_germ_points(germs, n, 11);
  // Outputs 0-2 (group 0) depend on ξ1 only, outputs 3-4 (group 1) on ξ2 ξ3.
  Eigen::MatrixXd values(5, n);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) values(k, j) = (1 + k) * xi(0, j) + 0.1 * k * (xi(0, j) * xi(0, j) - 1);
    for (int k = 3; k < 5; ++k) values(k, j) = 2.0 + k * xi(1, j) * xi(2, j);
  }
  const SparseExpansionFit fit = fit_sparse_expansion(germs, xi, values, {0, 0, 0, 1, 1});
  ASSERT_EQ(fit.groups.size(), 2u);
  const MultiIndexSet& set = fit.expansion.basis().indices();
  for (int k = 3; k < 5; ++k) {
    EXPECT_NEAR(fit.expansion.mean()(k), 2.0, 1e-10);
    EXPECT_NEAR(fit.expansion.variance()(k), k * k / 3.0, 1e-9);  // E[ξ2²] = 1/3 on U[−1, 1]
  }
  for (const int row : fit.groups[0].terms) EXPECT_EQ(set(row, 1) + set(row, 2), 0) << "row " << row;
}

TEST(SparseRegression, RefusesMismatchedOrNonFiniteInput) {
  const Eigen::MatrixXd psi = Eigen::MatrixXd::Ones(10, 3);
  EXPECT_THROW(select_terms(psi, Eigen::MatrixXd::Ones(9, 1)), std::invalid_argument);
  Eigen::MatrixXd y = Eigen::MatrixXd::Ones(10, 1);
  y(4, 0) = std::nan("");
  EXPECT_THROW(select_terms(psi, y), std::invalid_argument);
  SparseExpansionOptions bad;
  bad.q = 0.0;
  EXPECT_THROW(fit_sparse_expansion({Germ::hermite()}, Eigen::MatrixXd::Zero(1, 10), Eigen::MatrixXd::Zero(1, 10), {0},
                                    bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
