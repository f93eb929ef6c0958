// Orthonormal families against independent closed forms (Boost.Math's
// classical polynomials, normalized by hand) and against their own Gauss
// rules.

#include <gtest/gtest.h>

#include <boost/math/special_functions/chebyshev.hpp>
#include <boost/math/special_functions/factorials.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/hermite.hpp>
#include <boost/math/special_functions/jacobi.hpp>
#include <boost/math/special_functions/laguerre.hpp>
#include <boost/math/special_functions/legendre.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "hps/chaos/orthonormal_polynomials.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {
namespace {

constexpr int kMaxDegree = 15;
const std::vector<double> kPoints{-0.93, -0.4, 0.0, 0.17, 0.61, 0.99};

Eigen::VectorXd values(const Germ& g, double xi, int p) {
  Eigen::VectorXd out(p + 1);
  orthonormal_values(g, xi, p, out);
  return out;
}

// Relative comparison that is meaningful for values from 1e-3 to 1e5.
void expect_close(double got, double want, double rel, const char* what, int n, double x) {
  EXPECT_NEAR(got, want, rel * std::max(1.0, std::abs(want))) << what << " n=" << n << " x=" << x;
}

TEST(OrthonormalPolynomials, HermiteMatchesPhysicistsHermiteRescaled) {
  // He_n(x) = 2^{-n/2} H_n(x/√2); Φ_n = He_n / √(n!).
  for (double x : {-3.1, -1.0, 0.0, 0.4, 2.2, 5.0}) {
    const Eigen::VectorXd phi = values(Germ::hermite(), x, kMaxDegree);
    for (unsigned n = 0; n <= kMaxDegree; ++n) {
      const double he = std::pow(2.0, -0.5 * n) * boost::math::hermite(n, x / std::sqrt(2.0));
      expect_close(phi[n], he / std::sqrt(boost::math::factorial<double>(n)), 1e-12, "hermite",
                   static_cast<int>(n), x);
    }
  }
}

TEST(OrthonormalPolynomials, LegendreIsSqrt2nPlus1TimesLegendreP) {
  for (double x : kPoints) {
    const Eigen::VectorXd phi = values(Germ::legendre(), x, kMaxDegree);
    for (int n = 0; n <= kMaxDegree; ++n)
      expect_close(phi[n], std::sqrt(2.0 * n + 1) * boost::math::legendre_p(n, x), 1e-12,
                   "legendre", n, x);
  }
}

TEST(OrthonormalPolynomials, LaguerreMatchesAssociatedLaguerreNormalized) {
  // ‖L_n^(m)‖² = Γ(n + m + 1) / (n! Γ(m + 1)) under Gamma(m + 1, 1); the monic
  // recurrence gives a positive leading coefficient, L_n^(m)'s is (-1)^n / n!.
  for (unsigned m : {0u, 2u}) {
    for (double x : {0.0, 0.3, 1.7, 4.0, 9.5}) {
      const Eigen::VectorXd phi = values(Germ::laguerre(m), x, kMaxDegree);
      for (unsigned n = 0; n <= kMaxDegree; ++n) {
        const double norm =
            std::sqrt(boost::math::tgamma(n + m + 1.0) /
                      (boost::math::factorial<double>(n) * boost::math::tgamma(m + 1.0)));
        const double sign = n % 2 == 0 ? 1.0 : -1.0;
        expect_close(phi[n], sign * boost::math::laguerre(n, m, x) / norm, 1e-11, "laguerre",
                     static_cast<int>(n), x);
      }
    }
  }
}

TEST(OrthonormalPolynomials, JacobiMatchesBoostJacobiNormalized) {
  // h_n = ∫ P_n² (1-x)^α (1+x)^β dx, divided by h_0 (the measure's mass).
  auto log_h = [](unsigned n, double a, double b) {
    return (a + b + 1) * std::log(2.0) - std::log(2.0 * n + a + b + 1) + std::lgamma(n + a + 1) +
           std::lgamma(n + b + 1) - std::lgamma(n + a + b + 1) - std::lgamma(n + 1.0);
  };
  // α + β = -1 and α + β = 0 are the cases where the recurrence needs its
  // cancelled forms.
  for (auto [a, b] : std::vector<std::pair<double, double>>{
           {0.5, -0.3}, {-0.25, -0.75}, {2.0, 2.0}, {1.5, 0.0}}) {
    for (double x : kPoints) {
      const Eigen::VectorXd phi = values(Germ::jacobi(a, b), x, kMaxDegree);
      // Boost defines n = 0 via the general formula; h_0 needs the mass form.
      const double log_h0 = (a + b + 1) * std::log(2.0) + std::lgamma(a + 1) + std::lgamma(b + 1) -
                            std::lgamma(a + b + 2);
      for (unsigned n = 0; n <= kMaxDegree; ++n) {
        const double lh = n == 0 ? log_h0 : log_h(n, a, b);
        expect_close(phi[n], boost::math::jacobi(n, a, b, x) / std::exp(0.5 * (lh - log_h0)), 1e-11,
                     "jacobi", static_cast<int>(n), x);
      }
    }
  }
}

TEST(OrthonormalPolynomials, ChebyshevSpecialCasesOfJacobi) {
  // Jacobi(-1/2, -1/2) is the arcsine law: Φ_n = √2 T_n (n ≥ 1).
  // Jacobi(1/2, 1/2) is the semicircle law: Φ_n = U_n.
  for (double x : kPoints) {
    const Eigen::VectorXd t = values(Germ::jacobi(-0.5, -0.5), x, kMaxDegree);
    const Eigen::VectorXd u = values(Germ::jacobi(0.5, 0.5), x, kMaxDegree);
    for (unsigned n = 1; n <= kMaxDegree; ++n) {
      expect_close(t[n], std::sqrt(2.0) * boost::math::chebyshev_t(n, x), 1e-12, "T",
                   static_cast<int>(n), x);
      expect_close(u[n], boost::math::chebyshev_u(n, x), 1e-12, "U", static_cast<int>(n), x);
    }
  }
}

TEST(OrthonormalPolynomials, OrthonormalUnderTheirOwnGaussRule) {
  // n points integrate Φ_j Φ_k (degree ≤ 2n - 2) exactly: the Gram matrix is
  // the identity to rounding.
  const std::vector<Germ> germs{
      Germ::hermite(),          Germ::legendre(),     Germ::laguerre(0),
      Germ::laguerre(2.5),      Germ::laguerre(-0.5), Germ::jacobi(0.5, -0.3),
      Germ::jacobi(-0.5, -0.5), Germ::jacobi(3, 1),   Germ::jacobi(-0.25, -0.75)};
  for (const Germ& g : germs) {
    for (int n = 1; n <= 30; ++n) {
      const QuadratureRule rule = gauss_rule(g, n);
      Eigen::MatrixXd v(n, n);
      for (int i = 0; i < n; ++i) v.row(i) = values(g, rule.nodes[i], n - 1).transpose();
      const Eigen::MatrixXd gram = v.transpose() * rule.weights.asDiagonal() * v;
      EXPECT_LT((gram - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-13)
          << g.name() << "(" << g.alpha << ", " << g.beta << ") n=" << n;
    }
  }
}

TEST(OrthonormalPolynomials, RecurrenceCoefficientsKnownValues) {
  const RecurrenceCoefficients hermite = recurrence_coefficients(Germ::hermite(), 4);
  EXPECT_EQ(hermite.a, Eigen::VectorXd::Zero(4));
  EXPECT_EQ(hermite.b, Eigen::Vector4d(1, 1, 2, 3));  // b_0 = 1: probability measure
  const RecurrenceCoefficients legendre = recurrence_coefficients(Germ::legendre(), 3);
  EXPECT_DOUBLE_EQ(legendre.b[1], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(legendre.b[2], 4.0 / 15.0);
  const RecurrenceCoefficients laguerre = recurrence_coefficients(Germ::laguerre(1.5), 3);
  EXPECT_EQ(laguerre.a, Eigen::Vector3d(2.5, 4.5, 6.5));
  EXPECT_DOUBLE_EQ(laguerre.b[2], 2 * 3.5);
  // Chebyshev T: b_1 = 1/2, b_n = 1/4 afterwards.
  const RecurrenceCoefficients cheb = recurrence_coefficients(Germ::jacobi(-0.5, -0.5), 4);
  EXPECT_DOUBLE_EQ(cheb.b[1], 0.5);
  EXPECT_DOUBLE_EQ(cheb.b[2], 0.25);
  EXPECT_DOUBLE_EQ(cheb.b[3], 0.25);
  EXPECT_EQ(cheb.a, Eigen::VectorXd::Zero(4));
}

TEST(OrthonormalPolynomials, BadArgumentsThrowWithTheParameterName) {
  Eigen::VectorXd out(3);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([&] { orthonormal_values(Germ::hermite(), 0.0, 3, out); }).find("out.size()"),
            std::string::npos);
  EXPECT_NE(message([&] { orthonormal_values(Germ::hermite(), 0.0, -1, out); }).find("max_degree"),
            std::string::npos);
  EXPECT_NE(message([&] { orthonormal_values(Germ::laguerre(-1), 0.0, 2, out); }).find("alpha"),
            std::string::npos);
  EXPECT_NE(message([&] { orthonormal_values(Germ::jacobi(0, -2), 0.0, 2, out); }).find("beta"),
            std::string::npos);
  EXPECT_NE(message([&] { recurrence_coefficients(Germ::legendre(), -1); }).find("n"),
            std::string::npos);
}

}  // namespace
}  // namespace hps::chaos
