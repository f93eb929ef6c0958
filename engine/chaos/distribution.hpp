#pragma once

// The distribution of one uncertain parameter θ, and its map θ = T(ξ) from a
// standard germ ξ (germ.hpp).
//
// Wiener–Askey distributions map affinely from their own germ:
//   normal(μ, σ)           Hermite    θ = μ + σ ξ
//   uniform(a, b)          Legendre   θ = (a + b)/2 + (b - a)/2 · ξ
//   gamma(k, s)            Laguerre(α = k - 1)   θ = s ξ
//   exponential(s)         Laguerre(α = 0)       θ = s ξ
//   beta(p, q, a, b)       Jacobi(α = q - 1, β = p - 1)   θ = a + (b - a)(ξ + 1)/2
// (Jacobi's α is the exponent of 1 - ξ, so it pairs with the Beta's second
// shape q.) The others go through an inverse-CDF transform of a chosen germ,
// θ = F_θ⁻¹(F_ξ(ξ)), evaluated in the upper tail as F_θ⁻¹ of the complement so
// that nodes near the germ's upper end keep their digits:
//   weibull(k, s)               default germ Laguerre(0) for k = 1, Hermite otherwise
//   lognormal(μ, σ)             default germ Hermite, then θ = exp(μ + σ ξ) exactly
//   truncated_normal(μ, σ, a, b) default germ Legendre
// With the Laguerre(0) germ (ξ ~ Exp(1)) the Weibull's map is exact in closed
// form, θ = s ξ^{1/k}: affine for k = 1 (the exponential distribution). Example 2
// of the paper (docs/scenarios.md, "Scenario 2: Van der Pol-type system (paper
// Example 2)") is weibull(1, 0.1) with the Legendre germ: b = (ξ + 1)/2,
// θ = -0.1 ln(1 - b); its scenario file names that germ.
//
// Accuracy: a map from a bounded germ onto an unbounded support is singular
// at the germ's end, so Gauss rules converge only algebraically on it. For
// weibull(1, 0.1) with the Legendre germ, n-point Gauss–Legendre gets the
// mean to ≈ 0.06/n² and the variance to ≈ 0.04/n^1.76 (relative); with the
// Hermite germ 60 points reach rounding, and with the
// Laguerre germ 2 points are exact. Hence the defaults: the exact Laguerre map
// for k = 1; for other shapes ξ^{1/k} is singular at ξ = 0 and the Hermite
// germ's map, smooth on the whole line, is the one that converges fast.

#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "hps/chaos/germ.hpp"

namespace hps::chaos {

namespace detail {
// Parameters of each kind (the Boost.Math objects are built in the .cpp).
struct NormalKind {
  double mean, sd;
};
struct UniformKind {
  double lower, upper;
};
struct GammaKind {
  double shape, scale;
};
struct ExponentialKind {
  double scale;
};
struct BetaKind {
  double alpha, beta, lower, upper;
};
struct WeibullKind {
  double shape, scale;
};
struct LognormalKind {
  double mu, sigma;
};
struct TruncatedNormalKind {
  double mean, sd, lower, upper;
};
using DistributionKind = std::variant<NormalKind, UniformKind, GammaKind, ExponentialKind, BetaKind,
                                      WeibullKind, LognormalKind, TruncatedNormalKind>;
}  // namespace detail

class Distribution {
 public:
  // Factories validate their parameters and throw std::invalid_argument
  // naming the one that is wrong.
  static Distribution normal(double mean, double sd);
  static Distribution uniform(double lower, double upper);
  static Distribution gamma(double shape, double scale);
  static Distribution exponential(double scale);
  // Beta(alpha, beta) stretched to [lower, upper].
  static Distribution beta(double alpha, double beta, double lower = 0, double upper = 1);
  // Without a germ: default_weibull_germ(shape).
  static Distribution weibull(double shape, double scale);
  static Distribution weibull(double shape, double scale, Germ germ);
  static Germ default_weibull_germ(double shape);
  // log θ ~ N(mu, sigma²).
  static Distribution lognormal(double mu, double sigma, Germ germ = Germ::hermite());
  // N(mean, sd²) restricted to [lower, upper]; the ends may be infinite.
  static Distribution truncated_normal(double mean, double sd, double lower, double upper,
                                       Germ germ = Germ::legendre());

  double pdf(double x) const;
  double cdf(double x) const;
  double quantile(double u) const;  // u ∈ [0, 1]
  double mean() const;
  double variance() const;
  double std() const;
  // The ends of the support (may be infinite).
  std::pair<double, double> support() const;

  const Germ& germ() const { return germ_; }
  // θ = T(ξ): affine for Wiener–Askey kinds, F_θ⁻¹(F_ξ(ξ)) otherwise.
  double from_germ(double xi) const;
  // θ = F_θ⁻¹(u), for sampling from uniforms (Monte Carlo, Latin hypercube).
  double from_unit(double u) const { return quantile(u); }
  // Whether from_germ is the affine Wiener–Askey map (false: inverse CDF).
  bool is_askey() const;

  // "normal", "uniform", "gamma", "exponential", "beta", "weibull",
  // "lognormal" or "truncated_normal".
  std::string kind_name() const;
  // (name, value) pairs in factory-argument order, e.g. {{"mean", 1}, {"sd", 2}},
  // for a settings echo; the germ is reported by germ().
  std::vector<std::pair<std::string, double>> parameters() const;

 private:
  Distribution(detail::DistributionKind kind, Germ germ) : kind_(kind), germ_(germ) {}

  detail::DistributionKind kind_;
  Germ germ_;
};

}  // namespace hps::chaos
