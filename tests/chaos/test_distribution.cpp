// Distributions: pdf/cdf/quantile consistency, moments against closed forms,
// and the germ maps θ = T(ξ) integrated by the germ's Gauss rule.

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "hps/chaos/distribution.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {
namespace {

using std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

struct Named {
  std::string label;
  Distribution d;
  double mean, variance;  // closed forms
};

double normal_pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * pi); }
double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

std::vector<Named> catalogue() {
  const double k = 1.7, s = 0.3;   // Weibull shape and scale
  const double m = 0.2, sg = 0.4;  // lognormal μ, σ
  const double g1 = boost::math::tgamma(1 + 1 / k), g2 = boost::math::tgamma(1 + 2 / k);
  // Truncated normal N(1, 2²) on [0, 4]: α = -1/2, β = 3/2.
  const double a = -0.5, b = 1.5, z = normal_cdf(b) - normal_cdf(a);
  const double shift = (normal_pdf(a) - normal_pdf(b)) / z;
  const double tn_var = 4 * (1 + (a * normal_pdf(a) - b * normal_pdf(b)) / z - shift * shift);
  const double p = 2.0, q = 5.0, lo = -1.0, hi = 3.0;  // Beta(2, 5) on [-1, 3]
  return {
      {"normal", Distribution::normal(7.2e10, 3.6e9), 7.2e10, 3.6e9 * 3.6e9},
      {"uniform", Distribution::uniform(-0.01, 0.01), 0, 0.02 * 0.02 / 12},
      {"gamma", Distribution::gamma(2.5, 1.5), 2.5 * 1.5, 2.5 * 1.5 * 1.5},
      {"exponential", Distribution::exponential(0.1), 0.1, 0.01},
      {"beta", Distribution::beta(p, q, lo, hi), lo + (hi - lo) * p / (p + q),
       (hi - lo) * (hi - lo) * p * q / ((p + q) * (p + q) * (p + q + 1))},
      {"weibull", Distribution::weibull(k, s), s * g1, s * s * (g2 - g1 * g1)},
      {"weibull_paper", Distribution::weibull(1, 0.1), 0.1, 0.01},
      {"lognormal", Distribution::lognormal(m, sg), std::exp(m + sg * sg / 2),
       (std::exp(sg * sg) - 1) * std::exp(2 * m + sg * sg)},
      {"truncated_normal", Distribution::truncated_normal(1, 2, 0, 4), 1 + 2 * shift, tn_var},
      // One-sided truncation: the half-normal on [μ, ∞).
      {"half_normal", Distribution::truncated_normal(3, 0.5, 3, inf), 3 + 0.5 * std::sqrt(2 / pi),
       0.25 * (1 - 2 / pi)},
  };
}

TEST(Distribution, MeanAndVarianceMatchClosedForms) {
  for (const Named& n : catalogue()) {
    EXPECT_NEAR(n.d.mean(), n.mean, 1e-14 * std::max(1.0, std::abs(n.mean))) << n.label;
    EXPECT_NEAR(n.d.variance(), n.variance, 1e-13 * n.variance) << n.label;
    EXPECT_NEAR(n.d.std(), std::sqrt(n.variance), 1e-13 * std::sqrt(n.variance)) << n.label;
  }
}

TEST(Distribution, QuantileInvertsCdfAndPdfIsItsDerivative) {
  for (const Named& n : catalogue()) {
    for (double u : {1e-6, 0.01, 0.2, 0.5, 0.77, 0.99, 1 - 1e-6}) {
      const double x = n.d.quantile(u);
      EXPECT_NEAR(n.d.cdf(x), u, 1e-13) << n.label << " u=" << u;
      EXPECT_NEAR(n.d.quantile(n.d.cdf(x)), x, 1e-10 * std::max(std::abs(x), n.d.std()))
          << n.label << " u=" << u;
      EXPECT_EQ(n.d.from_unit(u), x) << n.label;
      // Central difference of the cdf, step ~ 1e-5 of the spread.
      if (u < 0.01 || u > 0.99) continue;
      const double h = 1e-5 * n.d.std();
      const double slope = (n.d.cdf(x + h) - n.d.cdf(x - h)) / (2 * h);
      EXPECT_NEAR(n.d.pdf(x), slope, 1e-6 * n.d.pdf(x)) << n.label << " u=" << u;
    }
  }
}

TEST(Distribution, PdfIntegratesToOneAndOutsideSupportIsZero) {
  for (const Named& n : catalogue()) {
    const auto [lower, upper] = n.d.support();
    // Integrate over the central 1 - 2e-12 of the mass, where the pdf is finite.
    const double a = n.d.quantile(1e-12), b = n.d.quantile(1 - 1e-12);
    const double mass = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
        [&](double x) { return n.d.pdf(x); }, a, b, 15, 1e-13);
    EXPECT_NEAR(mass, 1.0, 1e-10) << n.label;
    if (std::isfinite(lower)) {
      EXPECT_EQ(n.d.pdf(lower - 1), 0.0) << n.label;
      EXPECT_EQ(n.d.cdf(lower - 1), 0.0) << n.label;
      EXPECT_EQ(n.d.quantile(0), lower) << n.label;
    } else {
      EXPECT_EQ(n.d.quantile(0), -inf) << n.label;
    }
    if (std::isfinite(upper)) {
      EXPECT_EQ(n.d.pdf(upper + 1), 0.0) << n.label;
      EXPECT_EQ(n.d.cdf(upper + 1), 1.0) << n.label;
    } else {
      EXPECT_EQ(n.d.quantile(1), inf) << n.label;
    }
  }
}

TEST(Distribution, TruncatedNormalMomentsByIndependentQuadrature) {
  // Including an interval far in the upper tail, where Φ(α) rounds to 1 and
  // only the complementary forms keep digits.
  for (auto [m, s, a, b] : std::vector<std::array<double, 4>>{
           {0, 1, -1, 1}, {1, 2, 0, 4}, {0, 1, 6, 7}, {0, 1, -7, -6}, {5, 0.1, 4, 5.05}}) {
    const Distribution d = Distribution::truncated_normal(m, s, a, b);
    auto moment = [&](int k) {
      return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
          [&](double x) { return std::pow(x - d.mean(), k) * d.pdf(x); }, a, b, 15, 1e-14);
    };
    EXPECT_NEAR(moment(0), 1.0, 1e-12) << a << " " << b;
    EXPECT_NEAR(moment(1), 0.0, 1e-12 * std::abs(d.mean()) + 1e-14) << a << " " << b;
    EXPECT_NEAR(moment(2), d.variance(), 1e-9 * d.variance()) << a << " " << b;
    EXPECT_NEAR(d.cdf(d.quantile(0.3)), 0.3, 1e-12) << a << " " << b;
  }
}

double integrate_with_germ(const Distribution& d, int points, int power) {
  const QuadratureRule rule = gauss_rule(d.germ(), points);
  double s = 0;
  for (Eigen::Index i = 0; i < rule.nodes.size(); ++i)
    s += rule.weights[i] * std::pow(d.from_germ(rule.nodes[i]), power);
  return s;
}

TEST(Distribution, AskeyMapsReproduceMomentsExactly) {
  // Affine in ξ, so a 2-point Gauss rule of the germ is already exact for
  // the mean and variance.
  for (const Named& n : catalogue()) {
    if (!n.d.is_askey()) continue;
    const double m1 = integrate_with_germ(n.d, 2, 1), m2 = integrate_with_germ(n.d, 2, 2);
    EXPECT_NEAR(m1, n.mean, 1e-14 * std::max(1.0, std::abs(n.mean))) << n.label;
    EXPECT_NEAR(m2 - m1 * m1, n.variance, 1e-10 * n.variance + 1e-13 * m1 * m1) << n.label;
  }
}

TEST(Distribution, PaperWeibullThroughUniformGerm) {
  // docs/scenarios.md, "Scenario 2: Van der Pol-type system (paper Example 2)":
  // b = (ξ + 1)/2, B = -0.1 ln(1 - b).
  const Distribution w = Distribution::weibull(1, 0.1, Germ::legendre());
  EXPECT_EQ(w.germ(), Germ::legendre());
  // The reference is written in whichever form keeps its digits: log1p(-b)
  // for small b, log((1 - ξ)/2) near ξ = 1 (computing b first would round
  // away the digits the logarithm needs there).
  for (double xi : {-0.999, -0.5, 0.0, 0.3, 0.9, 0.999999, 1 - 1e-12}) {
    const double reference =
        xi <= 0 ? -0.1 * std::log1p(-(xi + 1) / 2) : -0.1 * std::log((1 - xi) / 2);
    EXPECT_NEAR(w.from_germ(xi), reference, 1e-14 * reference) << xi;
  }
  // Gauss–Legendre on -0.1 ln((1 - ξ)/2) converges only algebraically: the
  // log singularity at ξ = 1 makes the mean's error ≈ 0.06/n² and the
  // variance's ≈ 0.04/n^1.76 (observed: n = 20 → 1.5e-4 and 2.1e-4, i.e.
  // 0.15 % and 2 % relative — the paper's 20-point grid; n = 200 → 1.6e-6
  // and 3.6e-6). So: tolerances at n = 200 from that law with a 1.5× margin,
  // and the order itself checked by doubling n.
  auto errors = [&](int n) {
    const double m1 = integrate_with_germ(w, n, 1), m2 = integrate_with_germ(w, n, 2);
    return std::pair<double, double>{std::abs(m1 - 0.1), std::abs(m2 - m1 * m1 - 0.01)};
  };
  const auto [mean_200, var_200] = errors(200);
  EXPECT_LT(mean_200, 1.5 * 0.06 / (200.0 * 200.0));
  EXPECT_LT(var_200, 5.5e-6);
  const auto [mean_100, var_100] = errors(100);
  EXPECT_GT(mean_100 / mean_200, 3.8);  // ≈ 4: second order
  EXPECT_LT(mean_100 / mean_200, 4.2);
  EXPECT_GT(var_100 / var_200, 3.0);  // ≈ 3.4: second order up to a log
}

TEST(Distribution, InverseCdfMapsThroughOtherGerms) {
  // Tolerances are the observed relative errors (in brackets) with a margin.
  // Smooth maps converge fast: the Weibull through a Hermite germ,
  // -s ln Q(ξ) ~ s ξ²/2 in the upper tail, is integrated to rounding by 60
  // points; so are the lognormal's closed form exp(μ + σξ) and the truncated
  // normal through either germ. Maps from a uniform germ onto an unbounded
  // support are singular at ξ = ±1 and converge only algebraically.
  struct Case {
    std::string label;
    Distribution d;
    int points;
    double tolerance;  // relative, on mean and variance
  };
  const std::vector<Case> cases{
      {"weibull_hermite", Distribution::weibull(1, 0.1, Germ::hermite()), 60, 1e-12},  // [3e-16]
      {"weibull_2_legendre", Distribution::weibull(2, 1.3, Germ::legendre()), 200, 1e-4},              // [5.5e-5]
      {"lognormal_hermite", Distribution::lognormal(0.2, 0.4), 30, 1e-13},             // [1.6e-15]
      {"lognormal_legendre", Distribution::lognormal(0.2, 0.4, Germ::legendre()), 400,
       3e-4},  // [1.2e-4]
      {"truncated_normal_legendre", Distribution::truncated_normal(1, 2, 0, 4), 30,
       1e-13},  // [4e-16]
      {"truncated_normal_hermite", Distribution::truncated_normal(1, 2, 0, 4, Germ::hermite()), 80,
       1e-10},  // [3.3e-12]
  };
  for (const Case& c : cases) {
    const double m1 = integrate_with_germ(c.d, c.points, 1);
    const double m2 = integrate_with_germ(c.d, c.points, 2);
    EXPECT_NEAR(m1, c.d.mean(), c.tolerance * std::abs(c.d.mean())) << c.label;
    EXPECT_NEAR(m2 - m1 * m1, c.d.variance(), c.tolerance * c.d.variance()) << c.label;
  }
}

TEST(Distribution, WeibullDefaultGermConverges) {
  // Shape 1 is the exponential distribution: the default Laguerre germ maps
  // it exactly (θ = s ξ), so 2 Gauss–Laguerre points give mean s and
  // variance s² to rounding, where the paper's uniform germ is still 0.15 %
  // and 2 % off at 20 points (PaperWeibullThroughUniformGerm).
  const Distribution exponential = Distribution::weibull(1, 0.1);
  EXPECT_EQ(exponential.germ(), Germ::laguerre(0));
  for (const double xi : {0.0, 0.5, 3.0, 40.0}) EXPECT_DOUBLE_EQ(exponential.from_germ(xi), 0.1 * xi);
  const double m1 = integrate_with_germ(exponential, 2, 1), m2 = integrate_with_germ(exponential, 2, 2);
  EXPECT_NEAR(m1, 0.1, 1e-16);
  EXPECT_NEAR(m2 - m1 * m1, 0.01, 1e-16);
  const Distribution uniform_germ = Distribution::weibull(1, 0.1, Germ::legendre());
  const double u1 = integrate_with_germ(uniform_germ, 20, 1), u2 = integrate_with_germ(uniform_germ, 20, 2);
  EXPECT_GT(std::abs(u1 - 0.1), 1e-3 * 0.1);
  EXPECT_GT(std::abs(u2 - u1 * u1 - 0.01), 1e-2 * 0.01);

  // Other shapes: ξ^{1/k} is singular at 0, the Hermite germ's inverse-CDF
  // map is smooth, and it is the default. Weibull(2, 1.3): mean s Γ(1.5),
  // variance s² (1 − Γ(1.5)²).
  const Distribution rayleigh = Distribution::weibull(2, 1.3);
  EXPECT_EQ(rayleigh.germ(), Germ::hermite());
  const double g = std::tgamma(1.5);
  const double r1 = integrate_with_germ(rayleigh, 30, 1), r2 = integrate_with_germ(rayleigh, 30, 2);
  EXPECT_NEAR(r1, 1.3 * g, 1e-6 * 1.3 * g);
  EXPECT_NEAR(r2 - r1 * r1, 1.69 * (1 - g * g), 1e-5 * 1.69 * (1 - g * g));
  // The Laguerre germ stays exact as a map for any shape: s ξ^{1/k}.
  EXPECT_NEAR(Distribution::weibull(2, 1.3, Germ::laguerre(0)).from_germ(4.0), 2.6, 1e-15);
}

TEST(Distribution, InverseCdfMapKeepsItsDigitsInTheGermsUpperTail) {
  // Φ(9) rounds to 1 in double precision; through the complement the
  // exponential's quantile still sees Q(9) ≈ 1.1e-19.
  const Distribution w = Distribution::weibull(1, 0.1, Germ::hermite());
  const double q9 = 0.5 * std::erfc(9 / std::sqrt(2.0));
  EXPECT_NEAR(w.from_germ(9.0), -0.1 * std::log(q9), 1e-13);
  EXPECT_TRUE(std::isfinite(w.from_germ(30.0)));
  // The lower tail works directly.
  EXPECT_NEAR(w.from_germ(-9.0), -0.1 * std::log1p(-q9), 1e-30);
}

TEST(Distribution, GermFunctionsAreConsistent) {
  for (const Germ& g :
       {Germ::hermite(), Germ::legendre(), Germ::laguerre(1.5), Germ::jacobi(0.5, 2)}) {
    const QuadratureRule rule = gauss_rule(g, 10);
    EXPECT_NEAR(rule.weights.dot(rule.nodes), germ_mean(g), 1e-14) << g.name();
    EXPECT_NEAR(rule.weights.dot(rule.nodes.cwiseAbs2()) - germ_mean(g) * germ_mean(g),
                germ_variance(g), 1e-13)
        << g.name();
    for (double u : {0.001, 0.3, 0.5, 0.9}) {
      const double xi = germ_from_unit(g, u);
      EXPECT_NEAR(germ_to_unit(g, xi), u, 1e-14) << g.name();
      EXPECT_NEAR(germ_to_unit_complement(g, xi), 1 - u, 1e-14) << g.name();
      const double h = 1e-6;
      EXPECT_NEAR(germ_pdf(g, xi), (germ_to_unit(g, xi + h) - germ_to_unit(g, xi - h)) / (2 * h),
                  1e-6 * germ_pdf(g, xi))
          << g.name();
    }
  }
  EXPECT_EQ(germ_from_unit(Germ::legendre(), 0.75), 0.5);
  EXPECT_EQ(germ_from_unit(Germ::hermite(), 0.0), -inf);
  EXPECT_EQ(Germ::hermite().name(), "hermite");
  EXPECT_EQ(Germ::jacobi(1, 2).name(), "jacobi");
}

TEST(Distribution, GermsNamesAndParameters) {
  EXPECT_EQ(Distribution::normal(0, 1).germ(), Germ::hermite());
  EXPECT_EQ(Distribution::uniform(0, 1).germ(), Germ::legendre());
  EXPECT_EQ(Distribution::gamma(3, 2).germ(), Germ::laguerre(2));
  EXPECT_EQ(Distribution::exponential(2).germ(), Germ::laguerre(0));
  // Beta(p, q): Jacobi α = q - 1 (exponent of 1 - ξ), β = p - 1.
  EXPECT_EQ(Distribution::beta(2, 5).germ(), Germ::jacobi(4, 1));
  EXPECT_EQ(Distribution::lognormal(0, 1).germ(), Germ::hermite());
  EXPECT_EQ(Distribution::truncated_normal(0, 1, -1, 1).germ(), Germ::legendre());

  std::vector<std::string> names;
  for (const Named& n : catalogue()) names.push_back(n.d.kind_name());
  EXPECT_EQ(names, (std::vector<std::string>{"normal", "uniform", "gamma", "exponential", "beta",
                                             "weibull", "weibull", "lognormal", "truncated_normal",
                                             "truncated_normal"}));
  using P = std::vector<std::pair<std::string, double>>;
  EXPECT_EQ(Distribution::weibull(1, 0.1).parameters(), (P{{"shape", 1}, {"scale", 0.1}}));
  EXPECT_EQ(Distribution::beta(2, 5, -1, 3).parameters(),
            (P{{"alpha", 2}, {"beta", 5}, {"lower", -1}, {"upper", 3}}));
  EXPECT_EQ(Distribution::truncated_normal(1, 2, 0, inf).parameters(),
            (P{{"mean", 1}, {"sd", 2}, {"lower", 0}, {"upper", inf}}));

  // A value type: copies are independent and equal in behaviour.
  Distribution a = Distribution::normal(1, 2);
  const Distribution b = a;
  a = Distribution::uniform(0, 1);
  EXPECT_EQ(b.kind_name(), "normal");
  EXPECT_EQ(b.mean(), 1.0);
  EXPECT_EQ(a.kind_name(), "uniform");
}

void expect_invalid(const std::function<void()>& f, const std::string& parameter) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << parameter;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(parameter), std::string::npos)
        << "message \"" << e.what() << "\" does not name " << parameter;
  }
}

TEST(Distribution, BadParametersThrowNamingTheParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([] { Distribution::normal(0, 0); }, "sd");
  expect_invalid([] { Distribution::normal(0, -1); }, "sd");
  expect_invalid([&] { Distribution::normal(nan, 1); }, "mean");
  expect_invalid([] { Distribution::uniform(1, 1); }, "lower");
  expect_invalid([] { Distribution::uniform(0, inf); }, "upper");
  expect_invalid([] { Distribution::gamma(0, 1); }, "shape");
  expect_invalid([] { Distribution::gamma(1, -2); }, "scale");
  expect_invalid([] { Distribution::exponential(0); }, "scale");
  expect_invalid([] { Distribution::beta(-1, 2); }, "alpha");
  expect_invalid([] { Distribution::beta(1, 0); }, "beta");
  expect_invalid([] { Distribution::beta(1, 2, 3, 2); }, "lower");
  expect_invalid([] { Distribution::weibull(0, 0.1); }, "shape");
  expect_invalid([] { Distribution::weibull(1, 0); }, "scale");
  expect_invalid([] { Distribution::weibull(1, 1, Germ::laguerre(-3)); }, "alpha");
  expect_invalid([] { Distribution::lognormal(0, -0.1); }, "sigma");
  expect_invalid([] { Distribution::truncated_normal(0, 0, -1, 1); }, "sd");
  expect_invalid([] { Distribution::truncated_normal(0, 1, 1, -1); }, "lower");
  // No probability mass left in double precision.
  expect_invalid([] { Distribution::truncated_normal(0, 1, 50, 51); }, "[lower, upper]");
  expect_invalid([] { Distribution::normal(0, 1).quantile(1.5); }, "u");
  expect_invalid([] { germ_from_unit(Germ::hermite(), -0.1); }, "u");
  // Messages say where the error is, for the io layer to add file and key.
  try {
    Distribution::weibull(-2, 0.1);
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Distribution::weibull: shape must be finite and > 0 (got -2)");
  }
}

}  // namespace
}  // namespace hps::chaos
