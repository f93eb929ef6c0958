// Gauss rules against published nodes and weights, closed-form rules, an
// independent Golub–Welsch (eigenvector weights), and the germs' moments.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "hps/chaos/orthonormal_polynomials.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {
namespace {

using std::numbers::pi;

// E[ξ^k] for each germ, in closed form.
double hermite_moment(int k) {  // (k - 1)!! for even k
  if (k % 2 == 1) return 0;
  double m = 1;
  for (int j = k - 1; j > 1; j -= 2) m *= j;
  return m;
}
double legendre_moment(int k) { return k % 2 == 1 ? 0.0 : 1.0 / (k + 1); }
double laguerre_moment(int k, double alpha) {  // Gamma(α + 1, 1): (α + 1) ⋯ (α + k)
  double m = 1;
  for (int j = 1; j <= k; ++j) m *= alpha + j;
  return m;
}
// E[((ξ + 1)/2)^k] for (ξ + 1)/2 ~ Beta(p, q): Π_{j<k} (p + j)/(p + q + j).
double beta_moment(int k, double p, double q) {
  double m = 1;
  for (int j = 0; j < k; ++j) m *= (p + j) / (p + q + j);
  return m;
}

double integrate(const QuadratureRule& rule, auto&& f) {
  double s = 0;
  for (Eigen::Index i = 0; i < rule.nodes.size(); ++i) s += rule.weights[i] * f(rule.nodes[i]);
  return s;
}

TEST(GaussRule, HermiteThreePointsPublished) {
  const QuadratureRule rule = gauss_rule(Germ::hermite(), 3);
  EXPECT_NEAR(rule.nodes[0], -std::sqrt(3.0), 1e-15);
  EXPECT_EQ(rule.nodes[1], 0.0);
  EXPECT_NEAR(rule.nodes[2], std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(rule.weights[0], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(rule.weights[1], 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(rule.weights[2], 1.0 / 6.0, 1e-15);
}

TEST(GaussRule, LegendreFivePointsAbramowitzStegun) {
  // A&S Table 25.4 (weights for ∫_{-1}^{1} dx, halved for the U[-1,1] law).
  const QuadratureRule rule = gauss_rule(Germ::legendre(), 5);
  const double x[] = {-0.906179845938664, -0.538469310105683, 0, 0.538469310105683,
                      0.906179845938664};
  const double w[] = {0.236926885056189, 0.478628670499366, 0.568888888888889, 0.478628670499366,
                      0.236926885056189};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(rule.nodes[i], x[i], 1e-15);
    EXPECT_NEAR(rule.weights[i], w[i] / 2, 1e-15);
  }
}

template <int N>
void expect_matches_boost_gauss_legendre() {
  // Boost tabulates the non-negative half, from the middle outwards; ours is
  // ascending, so Boost's k-th abscissa is our node N/2 + k.
  using Boost = boost::math::quadrature::gauss<double, N>;
  const auto& x = Boost::abscissa();
  const auto& w = Boost::weights();
  const QuadratureRule rule = gauss_rule(Germ::legendre(), N);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const int index = N / 2 + static_cast<int>(k);
    EXPECT_NEAR(rule.nodes[index], x[k], 1e-15) << "N=" << N << " k=" << k;
    EXPECT_NEAR(rule.weights[index], w[k] / 2, 5e-16) << "N=" << N << " k=" << k;
  }
}

TEST(GaussRule, LegendreMatchesBoostTabulatedRules) {
  expect_matches_boost_gauss_legendre<7>();
  expect_matches_boost_gauss_legendre<10>();
  expect_matches_boost_gauss_legendre<15>();
  expect_matches_boost_gauss_legendre<20>();
  expect_matches_boost_gauss_legendre<25>();
  expect_matches_boost_gauss_legendre<30>();
}

TEST(GaussRule, LaguerrePublished) {
  // n = 2: roots of x² - 4x + 2, weights (2 ± √2)/4.
  const QuadratureRule two = gauss_rule(Germ::laguerre(0), 2);
  EXPECT_NEAR(two.nodes[0], 2 - std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(two.nodes[1], 2 + std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(two.weights[0], (2 + std::sqrt(2.0)) / 4, 1e-15);
  EXPECT_NEAR(two.weights[1], (2 - std::sqrt(2.0)) / 4, 1e-15);
  // n = 3: A&S Table 25.9.
  const QuadratureRule three = gauss_rule(Germ::laguerre(0), 3);
  const double x[] = {0.415774556783479, 2.294280360279042, 6.289945082937479};
  const double w[] = {0.711093009929173, 0.278517733569241, 0.010389256501586};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(three.nodes[i], x[i], 2e-15);
    EXPECT_NEAR(three.weights[i], w[i], 1e-15);
  }
}

TEST(GaussRule, ChebyshevRulesInClosedForm) {
  // Jacobi(-1/2, -1/2): nodes cos((2i - 1)π / 2n), equal weights 1/n.
  // Jacobi(1/2, 1/2): nodes cos(iπ / (n + 1)), weights 2 sin²(iπ/(n+1)) / (n + 1).
  for (int n : {1, 2, 5, 8, 13}) {
    const QuadratureRule first = gauss_rule(Germ::jacobi(-0.5, -0.5), n);
    const QuadratureRule second = gauss_rule(Germ::jacobi(0.5, 0.5), n);
    for (int i = 1; i <= n; ++i) {
      const int j = n - i;  // ascending order
      EXPECT_NEAR(first.nodes[j], std::cos((2 * i - 1) * pi / (2 * n)), 1e-15) << n;
      EXPECT_NEAR(first.weights[j], 1.0 / n, 1e-15) << n;
      const double t = i * pi / (n + 1);
      EXPECT_NEAR(second.nodes[j], std::cos(t), 1e-15) << n;
      EXPECT_NEAR(second.weights[j], 2 * std::sin(t) * std::sin(t) / (n + 1), 1e-15) << n;
    }
  }
}

TEST(GaussRule, AgreesWithEigenvectorWeightsOfGolubWelsch) {
  // The textbook Golub–Welsch weights (squared first eigenvector components),
  // computed here independently of gauss_rule().
  for (const Germ& g :
       {Germ::hermite(), Germ::legendre(), Germ::laguerre(1.5), Germ::jacobi(2, -0.5)}) {
    for (int n : {2, 6, 12, 20}) {
      const RecurrenceCoefficients rc = recurrence_coefficients(g, n);
      Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n, n);
      for (int k = 0; k < n; ++k) {
        j(k, k) = rc.a[k];
        if (k + 1 < n) j(k, k + 1) = j(k + 1, k) = std::sqrt(rc.b[k + 1]);
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(j);
      const Eigen::VectorXd w = solver.eigenvectors().row(0).array().square();
      const QuadratureRule rule = gauss_rule(g, n);
      const double scale = std::max(1.0, rule.nodes.cwiseAbs().maxCoeff());
      EXPECT_LT((rule.nodes - solver.eigenvalues()).cwiseAbs().maxCoeff(), 1e-14 * scale)
          << g.name() << " n=" << n;
      // Eigenvector weights carry absolute errors of ~n·eps; that bounds the
      // agreement, not gauss_rule().
      EXPECT_LT((rule.weights - w).cwiseAbs().maxCoeff(), 5e-14) << g.name() << " n=" << n;
    }
  }
}

TEST(GaussRule, ExactForMonomialsUpToDegree2nMinus1AndNotBeyond) {
  struct Case {
    Germ germ;
    std::function<double(int)> moment;       // E[ξ^k]
    std::function<double(double)> variable;  // the monomial's base
  };
  const double a = 2.5, jb = 0.5, ja = 1.5;  // Laguerre α; Jacobi α, β
  const std::vector<Case> cases{
      {Germ::hermite(), hermite_moment, [](double x) { return x; }},
      {Germ::legendre(), legendre_moment, [](double x) { return x; }},
      {Germ::laguerre(a), [&](int k) { return laguerre_moment(k, a); }, [](double x) { return x; }},
      // Jacobi(α, β): (ξ + 1)/2 ~ Beta(β + 1, α + 1).
      {Germ::jacobi(ja, jb), [&](int k) { return beta_moment(k, jb + 1, ja + 1); },
       [](double x) { return (x + 1) / 2; }},
  };
  for (const Case& c : cases) {
    for (int n = 1; n <= 12; ++n) {
      const QuadratureRule rule = gauss_rule(c.germ, n);
      for (int k = 0; k <= 2 * n - 1; ++k) {
        const double got = integrate(rule, [&](double x) { return std::pow(c.variable(x), k); });
        // Rounding scales with E|ξ|^k (odd Hermite moments vanish by
        // cancellation of terms of that size).
        const double size =
            integrate(rule, [&](double x) { return std::abs(std::pow(c.variable(x), k)); });
        EXPECT_NEAR(got, c.moment(k), 1e-13 * std::max(1.0, size))
            << c.germ.name() << " n=" << n << " k=" << k;
      }
    }
    // Degree 2n is where exactness ends, by exactly the monic norm: with
    // x^{2n} = π_n(x)² + (degree < 2n), the rule's error is -E[π_n²] =
    // -b_1 ⋯ b_n (times 4^{-n} for the Jacobi case's variable (ξ + 1)/2).
    const double scale = c.germ.family == GermFamily::Jacobi ? 0.25 : 1.0;
    for (int n = 1; n <= 6; ++n) {
      const QuadratureRule rule = gauss_rule(c.germ, n);
      double norm = 1;
      for (int k = 1; k <= n; ++k) norm *= recurrence_b(c.germ, k) * scale;
      const double error =
          integrate(rule, [&](double x) { return std::pow(c.variable(x), 2 * n); }) -
          c.moment(2 * n);
      EXPECT_NEAR(error, -norm, 1e-6 * norm) << c.germ.name() << " n=" << n;
    }
  }
  // Named spot checks from the brief.
  EXPECT_NEAR(integrate(gauss_rule(Germ::hermite(), 3), [](double x) { return x * x * x * x; }),
              3.0, 1e-14);
  EXPECT_NEAR(integrate(gauss_rule(Germ::legendre(), 2), [](double x) { return x * x; }), 1.0 / 3.0,
              1e-15);
}

TEST(GaussRule, WeightsPositiveSumToOneNodesAscendingSymmetric) {
  for (const Germ& g : {Germ::hermite(), Germ::legendre(), Germ::laguerre(0.3),
                        Germ::jacobi(0.7, 0.7), Germ::jacobi(-0.4, 1.1)}) {
    for (int n = 1; n <= 40; ++n) {
      const QuadratureRule rule = gauss_rule(g, n);
      ASSERT_EQ(rule.nodes.size(), n);
      EXPECT_NEAR(rule.weights.sum(), 1.0, 1e-15);
      EXPECT_GT(rule.weights.minCoeff(), 0.0);
      for (int i = 1; i < n; ++i) EXPECT_LT(rule.nodes[i - 1], rule.nodes[i]);
      const bool symmetric = g.family != GermFamily::Laguerre && g.alpha == g.beta;
      if (!symmetric) continue;
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(rule.nodes[i], -rule.nodes[n - 1 - i]) << g.name() << " n=" << n;
        EXPECT_EQ(rule.weights[i], rule.weights[n - 1 - i]) << g.name() << " n=" << n;
      }
      if (n % 2 == 1) {
        EXPECT_EQ(rule.nodes[n / 2], 0.0);
      }
    }
  }
}

TEST(GaussRule, BadArgumentsThrow) {
  EXPECT_THROW(gauss_rule(Germ::hermite(), 0), std::invalid_argument);
  EXPECT_THROW(gauss_rule(Germ::laguerre(-1.5), 3), std::invalid_argument);
  try {
    gauss_rule(Germ::legendre(), -2);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("points"), std::string::npos) << e.what();
  }
}

// Up to kMaxGaussRulePoints every germ's rule has finite positive weights
// and integrates ξ² to the variance (1 for the Hermite and Laguerre(0)
// germs, 1/3 for Legendre on [-1, 1]); far beyond, the outer Christoffel
// numbers of the unbounded germs under- or overflow and the rule is refused.
TEST(GaussRule, IsAccurateUpToItsLimitAndRefusedWhereTheWeightsFail) {
  const std::vector<std::pair<Germ, double>> germs = {
      {Germ::hermite(), 1.0}, {Germ::legendre(), 1.0 / 3.0}, {Germ::laguerre(0), 2.0}};
  for (const auto& [germ, second_moment] : germs) {
    const QuadratureRule rule = gauss_rule(germ, kMaxGaussRulePoints);
    EXPECT_TRUE(rule.weights.allFinite());
    EXPECT_GT(rule.weights.minCoeff(), 0.0);
    EXPECT_NEAR(rule.weights.dot(rule.nodes.cwiseAbs2()), second_moment, 1e-10 * second_moment);
  }
  EXPECT_THROW(gauss_rule(Germ::hermite(), 1000), std::domain_error);
  EXPECT_THROW(gauss_rule(Germ::laguerre(0), 1000), std::domain_error);
}

}  // namespace
}  // namespace hps::chaos
