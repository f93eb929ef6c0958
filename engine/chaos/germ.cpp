#include "hps/chaos/germ.hpp"

#include <algorithm>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/uniform.hpp>
#include <cmath>

#include "hps/chaos/detail/boost_policy.hpp"
#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {
namespace {

using detail::BoostPolicy;
using Normal = boost::math::normal_distribution<double, BoostPolicy>;
using Uniform = boost::math::uniform_distribution<double, BoostPolicy>;
using Gamma = boost::math::gamma_distribution<double, BoostPolicy>;
using Beta = boost::math::beta_distribution<double, BoostPolicy>;

Gamma laguerre_measure(const Germ& g) { return Gamma(g.alpha + 1, 1); }
// (ξ + 1)/2 ~ Beta(β + 1, α + 1): α is the exponent of (1 - ξ), which is the
// Beta's second shape parameter.
Beta jacobi_measure(const Germ& g) { return Beta(g.beta + 1, g.alpha + 1); }

}  // namespace

std::string Germ::name() const {
  switch (family) {
    case GermFamily::Hermite: return "hermite";
    case GermFamily::Legendre: return "legendre";
    case GermFamily::Laguerre: return "laguerre";
    case GermFamily::Jacobi: return "jacobi";
  }
  return "unknown";
}

void validate(const Germ& g) {
  switch (g.family) {
    case GermFamily::Hermite:
    case GermFamily::Legendre: return;
    case GermFamily::Laguerre:
      detail::require(std::isfinite(g.alpha) && g.alpha > -1, "Germ (laguerre)", "alpha",
                      "finite and > -1", g.alpha);
      return;
    case GermFamily::Jacobi:
      detail::require(std::isfinite(g.alpha) && g.alpha > -1, "Germ (jacobi)", "alpha",
                      "finite and > -1", g.alpha);
      detail::require(std::isfinite(g.beta) && g.beta > -1, "Germ (jacobi)", "beta",
                      "finite and > -1", g.beta);
      return;
  }
  detail::throw_invalid("Germ", "family", "one of hermite, legendre, laguerre, jacobi",
                        static_cast<int>(g.family));
}

double germ_pdf(const Germ& g, double xi) {
  validate(g);
  switch (g.family) {
    case GermFamily::Hermite: return boost::math::pdf(Normal(0, 1), xi);
    case GermFamily::Legendre: return boost::math::pdf(Uniform(-1, 1), xi);
    case GermFamily::Laguerre: return xi < 0 ? 0.0 : boost::math::pdf(laguerre_measure(g), xi);
    case GermFamily::Jacobi:
      return (xi < -1 || xi > 1) ? 0.0 : 0.5 * boost::math::pdf(jacobi_measure(g), (xi + 1) / 2);
  }
  return 0;
}

double germ_to_unit(const Germ& g, double xi) {
  validate(g);
  switch (g.family) {
    case GermFamily::Hermite: return boost::math::cdf(Normal(0, 1), xi);
    case GermFamily::Legendre: return boost::math::cdf(Uniform(-1, 1), std::clamp(xi, -1.0, 1.0));
    case GermFamily::Laguerre: return xi <= 0 ? 0.0 : boost::math::cdf(laguerre_measure(g), xi);
    case GermFamily::Jacobi:
      return boost::math::cdf(jacobi_measure(g), std::clamp((xi + 1) / 2, 0.0, 1.0));
  }
  return 0;
}

double germ_to_unit_complement(const Germ& g, double xi) {
  validate(g);
  using boost::math::complement;
  switch (g.family) {
    case GermFamily::Hermite: return boost::math::cdf(complement(Normal(0, 1), xi));
    // (1 - ξ)/2 directly: as a difference 1 - F it would lose the digits that
    // matter near ξ = 1 (the log singularity of an exponential's quantile).
    case GermFamily::Legendre: return std::clamp((1 - xi) / 2, 0.0, 1.0);
    case GermFamily::Laguerre:
      return xi <= 0 ? 1.0 : boost::math::cdf(complement(laguerre_measure(g), xi));
    case GermFamily::Jacobi:
      return boost::math::cdf(complement(jacobi_measure(g), std::clamp((xi + 1) / 2, 0.0, 1.0)));
  }
  return 0;
}

double germ_from_unit(const Germ& g, double u) {
  validate(g);
  detail::require(u >= 0 && u <= 1, "germ_from_unit", "u", "in [0, 1]", u);
  switch (g.family) {
    case GermFamily::Hermite: return boost::math::quantile(Normal(0, 1), u);
    case GermFamily::Legendre: return 2 * u - 1;
    case GermFamily::Laguerre: return boost::math::quantile(laguerre_measure(g), u);
    case GermFamily::Jacobi: return 2 * boost::math::quantile(jacobi_measure(g), u) - 1;
  }
  return 0;
}

double germ_mean(const Germ& g) {
  validate(g);
  switch (g.family) {
    case GermFamily::Hermite:
    case GermFamily::Legendre: return 0;
    case GermFamily::Laguerre: return g.alpha + 1;
    case GermFamily::Jacobi: return 2 * boost::math::mean(jacobi_measure(g)) - 1;
  }
  return 0;
}

double germ_variance(const Germ& g) {
  validate(g);
  switch (g.family) {
    case GermFamily::Hermite: return 1;
    case GermFamily::Legendre: return 1.0 / 3.0;
    case GermFamily::Laguerre: return g.alpha + 1;
    case GermFamily::Jacobi: return 4 * boost::math::variance(jacobi_measure(g));
  }
  return 0;
}

}  // namespace hps::chaos
