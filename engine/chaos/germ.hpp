#pragma once

// The standard random variables ("germs") of the Wiener–Askey scheme. A germ
// fixes both the probability measure the polynomial chaos is orthonormal
// against and the support of the Gauss rules; every uncertain parameter is a
// function θ = T(ξ) of one germ (see distribution.hpp).

#include <string>

namespace hps::chaos {

enum class GermFamily {
  Hermite,   // ξ ~ N(0, 1); probabilists' Hermite polynomials
  Legendre,  // ξ ~ U[-1, 1]
  Laguerre,  // ξ ~ Gamma(shape α + 1, scale 1) on [0, ∞); weight ξ^α e^{-ξ}
  Jacobi,    // ξ on [-1, 1] with weight ∝ (1 - ξ)^α (1 + ξ)^β,
             // i.e. (ξ + 1)/2 ~ Beta(β + 1, α + 1)
};

struct Germ {
  GermFamily family = GermFamily::Legendre;
  double alpha = 0;  // Laguerre α, Jacobi α (exponent of 1 - ξ); > -1
  double beta = 0;   // Jacobi β (exponent of 1 + ξ); > -1

  static Germ hermite() { return {GermFamily::Hermite, 0, 0}; }
  static Germ legendre() { return {GermFamily::Legendre, 0, 0}; }
  static Germ laguerre(double alpha = 0) { return {GermFamily::Laguerre, alpha, 0}; }
  static Germ jacobi(double alpha, double beta) { return {GermFamily::Jacobi, alpha, beta}; }

  // "hermite", "legendre", "laguerre" or "jacobi" (the parameters are
  // reported separately, as numbers, by whoever echoes settings).
  std::string name() const;

  friend bool operator==(const Germ&, const Germ&) = default;
};

// Throws std::invalid_argument unless the germ's parameters define a
// probability measure (Laguerre α > -1; Jacobi α, β > -1; all finite).
void validate(const Germ& germ);

// The germ's probability density, cdf, complementary cdf and quantile.
// germ_to_unit_complement(g, ξ) = 1 - germ_to_unit(g, ξ), computed without
// cancellation so that inverse-CDF maps stay accurate in the upper tail.
double germ_pdf(const Germ& germ, double xi);
double germ_to_unit(const Germ& germ, double xi);
double germ_to_unit_complement(const Germ& germ, double xi);
// The germ's quantile at u ∈ [0, 1] (±∞ or the support's end at 0 and 1),
// so that Monte Carlo and Latin hypercube can draw germ values from uniforms.
double germ_from_unit(const Germ& germ, double u);

// Mean and variance of the germ's measure (used by tests and by the settings
// echo; the polynomial chaos itself never needs them).
double germ_mean(const Germ& germ);
double germ_variance(const Germ& germ);

}  // namespace hps::chaos
