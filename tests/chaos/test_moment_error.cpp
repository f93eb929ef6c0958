// The gPC error estimate (engine/chaos/moment_error.hpp) against closed-form
// moments: it must cover the true error of the quadrature-projected mean and
// variance of smooth and non-smooth functions, and stay small where the
// function is smooth.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "hps/chaos/projection.hpp"
#include "hps/chaos/grid.hpp"
#include "hps/chaos/moment_error.hpp"
#include "hps/chaos/multi_index_set.hpp"

namespace hps::chaos {
namespace {

using Function = std::function<double(const Eigen::VectorXd&)>;

struct Case {
  std::string name;
  std::vector<Germ> germs;
  Function f;
  double mean, variance;  // exact
};

// Standard normal density and cdf, for the Hermite closed forms.
double normal_pdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); }
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// |ξ - c| for ξ ~ U[-1, 1]: E = (1 + c²)/2, E[(ξ - c)²] = 1/3 + c².
Case legendre_kink(double c) {
  const double m = (1 + c * c) / 2;
  return {"|xi - " + std::to_string(c) + "| (Legendre)", {Germ::legendre()},
          [c](const Eigen::VectorXd& x) { return std::abs(x(0) - c); }, m, 1.0 / 3 + c * c - m * m};
}

// |ξ - c| for ξ ~ N(0, 1): E = c (2Φ(c) - 1) + 2φ(c), E[(ξ - c)²] = 1 + c².
Case hermite_kink(double c) {
  const double m = c * (2 * normal_cdf(c) - 1) + 2 * normal_pdf(c);
  return {"|xi - " + std::to_string(c) + "| (Hermite)", {Germ::hermite()},
          [c](const Eigen::VectorXd& x) { return std::abs(x(0) - c); }, m, 1 + c * c - m * m};
}

// Weibull(1, 1) = exponential through a uniform germ: -ln((1 - ξ)/2) has
// mean 1 and variance 1, and a log singularity at ξ = 1 (the paper's
// Van der Pol parameter B).
Case log_singularity() {
  return {"-ln((1 - xi)/2) (Legendre)", {Germ::legendre()},
          [](const Eigen::VectorXd& x) { return -std::log((1 - x(0)) / 2); }, 1.0, 1.0};
}

// A kink in one of two dimensions plus a smooth term in the other, on a
// tensor grid with a total-degree basis (the gPC default): E|ξ1 - c| + 0,
// variance var|ξ1 - c| + 0.25.
Case two_dimensional_kink() {
  const Case k = legendre_kink(0.3);
  return {"|xi1 - 0.3| + 0.5 xi2 (Legendre x Hermite)", {Germ::legendre(), Germ::hermite()},
          [](const Eigen::VectorXd& x) { return std::abs(x(0) - 0.3) + 0.5 * x(1); }, k.mean, k.variance + 0.25};
}

struct Outcome {
  double mean_error, variance_error;        // true
  double mean_estimate, variance_estimate;  // estimated
};

// Projects f on the n-points-per-dimension tensor Gauss grid with the
// total-degree basis of order n - 1, as a gPC study does, and estimates.
Outcome run(const Case& c, int n) {
  const int dim = static_cast<int>(c.germs.size());
  const std::vector<int> points(dim, n);
  const Grid grid = tensor_grid(c.germs, points);
  Eigen::MatrixXd values(1, grid.size());
  for (int j = 0; j < grid.size(); ++j) values(0, j) = c.f(grid.nodes.col(j));
  const Expansion expansion = project(PolynomialBasis(c.germs, MultiIndexSet::total_degree(dim, n - 1)), grid, values);
  const MomentErrors e =
      estimate_moment_errors(PolynomialBasis(c.germs, resolved_by_tensor_grid(points)), grid, values, expansion);
  return {std::abs(expansion.mean()(0) - c.mean), std::abs(expansion.variance()(0) - c.variance), e.mean(0),
          e.variance(0)};
}

TEST(MomentError, CoversTheTrueErrorAtKinksAndSingularities) {
  for (const Case& c : {legendre_kink(0.3), legendre_kink(0.0), hermite_kink(0.3), hermite_kink(0.0),
                        hermite_kink(1.1), log_singularity(), two_dimensional_kink()}) {
    for (const int n : {4, 6, 8, 10, 14, 20}) {
      const Outcome o = run(c, n);
      EXPECT_GE(o.mean_estimate, o.mean_error) << c.name << ", n = " << n;
      EXPECT_GE(o.variance_estimate, o.variance_error) << c.name << ", n = " << n;
      // And not uselessly loose: within two orders of magnitude of the truth.
      EXPECT_LE(o.mean_estimate, 100 * o.mean_error) << c.name << ", n = " << n;
      EXPECT_LE(o.variance_estimate, 100 * o.variance_error) << c.name << ", n = " << n;
    }
  }
}

TEST(MomentError, IsSmallForASmoothFunctionAndStillCovers) {
  // e^{0.7 ξ}, ξ ~ U[-1, 1]: mean sinh(0.7)/0.7, E[y²] = sinh(1.4)/1.4.
  const double m = std::sinh(0.7) / 0.7;
  const Case smooth{"exp(0.7 xi)", {Germ::legendre()}, [](const Eigen::VectorXd& x) { return std::exp(0.7 * x(0)); },
                    m, std::sinh(1.4) / 1.4 - m * m};
  double previous = 1.0;
  for (const int n : {4, 6, 8, 10}) {
    const Outcome o = run(smooth, n);
    EXPECT_GE(o.mean_estimate, o.mean_error) << n;
    EXPECT_GE(o.variance_estimate, o.variance_error) << n;
    EXPECT_LT(o.mean_estimate, previous) << "falls geometrically, n = " << n;
    previous = o.mean_estimate;
  }
  // Pessimistic for a smooth function (the true error is at rounding by
  // n = 10) but small: 1e-7 of the mean, 1e-4 of the variance.
  const Outcome fine = run(smooth, 10);
  EXPECT_LT(fine.mean_estimate, 1e-7 * m);
  EXPECT_LT(fine.variance_estimate, 1e-4 * smooth.variance);
}

TEST(MomentError, IsZeroForAPolynomialTheGridResolves) {
  // 1 + ξ on any grid of two or more points: no spectrum above degree 1.
  const Case linear{"1 + xi", {Germ::hermite()}, [](const Eigen::VectorXd& x) { return 1 + x(0); }, 1.0, 1.0};
  const Outcome o = run(linear, 6);
  EXPECT_LT(o.mean_estimate, 1e-14);
  EXPECT_LT(o.variance_estimate, 1e-14);
}

TEST(MomentError, EachOutputItsOwnBits) {
  // The gPC finish estimates blocks of outputs on separate threads: an
  // output's estimate must not depend on which outputs come with it.
  const std::vector<Germ> germs{Germ::legendre(), Germ::hermite()};
  const std::vector<int> points{7, 5};
  const Grid grid = tensor_grid(germs, points);
  Eigen::MatrixXd values(3, grid.size());
  for (int j = 0; j < grid.size(); ++j) {
    const Eigen::VectorXd x = grid.nodes.col(j);
    values.col(j) << std::abs(x(0) - 0.3) + 0.5 * x(1), std::exp(0.2 * x(1)), x(0) * x(1);
  }
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(2, 4));
  const DiscreteSpectrum resolved(PolynomialBasis(germs, resolved_by_tensor_grid(points)), grid);
  const Expansion all = project(basis, grid, values);
  const MomentErrors whole = estimate_moment_errors(resolved, values, all);
  const MomentErrors by_basis =
      estimate_moment_errors(PolynomialBasis(germs, resolved_by_tensor_grid(points)), grid, values, all);
  EXPECT_EQ(whole.mean, by_basis.mean);
  EXPECT_EQ(whole.variance, by_basis.variance);
  for (int q = 0; q < 3; ++q) {
    const Expansion one = project(basis, grid, values.middleRows(q, 1));
    const MomentErrors alone = estimate_moment_errors(resolved, values.middleRows(q, 1), one);
    EXPECT_EQ(alone.mean(0), whole.mean(q)) << q;
    EXPECT_EQ(alone.variance(0), whole.variance(q)) << q;
  }
  EXPECT_GT(whole.mean(0), 0);  // the kink is seen
}

TEST(MomentError, ResolvedSetsAndBadInput) {
  EXPECT_EQ(resolved_by_tensor_grid({3, 4}).size(), 12);
  EXPECT_EQ(resolved_by_smolyak_grid(2, 3).size(), 10);
  EXPECT_THROW(resolved_by_tensor_grid({0}), std::invalid_argument);
  const Grid grid = tensor_grid({Germ::legendre()}, {3});
  const PolynomialBasis basis({Germ::legendre()}, MultiIndexSet::total_degree(1, 2));
  const Expansion expansion = project(basis, grid, Eigen::MatrixXd::Ones(1, 3));
  EXPECT_THROW(estimate_moment_errors(basis, grid, Eigen::MatrixXd::Ones(1, 2), expansion), std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
