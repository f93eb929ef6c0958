#include "hps/chaos/distribution.hpp"

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/exponential.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/uniform.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hps/chaos/detail/boost_policy.hpp"
#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/truncated_normal.hpp"

namespace hps::chaos {
namespace {

using detail::BoostPolicy;

// A Boost.Math distribution of t, placed as θ = offset + scale·t (only the
// Beta, which Boost keeps on [0, 1], needs that), behind the interface
// TruncatedNormal has. The support is handled here: Boost treats x outside
// it as a domain error, hps as density 0 and cdf 0 or 1. Its ends are given
// explicitly because Boost reports [0, ∞) as [min_value, max_value].
template <class D>
struct BoostMath {
  D d;
  double lower_end, upper_end;
  double offset = 0, scale = 1;

  double lower() const { return lower_end; }
  double upper() const { return upper_end; }
  double standard(double x) const { return (x - offset) / scale; }
  double pdf(double x) const {
    return (x < lower_end || x > upper_end) ? 0.0 : boost::math::pdf(d, standard(x)) / scale;
  }
  double cdf(double x) const {
    return x <= lower_end ? 0.0 : x >= upper_end ? 1.0 : boost::math::cdf(d, standard(x));
  }
  double quantile(double u) const { return offset + scale * boost::math::quantile(d, u); }
  double quantile_complement(double q) const {
    return offset + scale * boost::math::quantile(boost::math::complement(d, q));
  }
  double mean() const { return offset + scale * boost::math::mean(d); }
  double variance() const { return scale * scale * boost::math::variance(d); }
};

constexpr double infinity = std::numeric_limits<double>::infinity();

template <class D>
BoostMath<D> boost_math(D d, double lower, double upper) {
  return BoostMath<D>{d, lower, upper};
}

namespace bm = boost::math;

auto math(const detail::NormalKind& k) {
  return boost_math(bm::normal_distribution<double, BoostPolicy>(k.mean, k.sd), -infinity,
                    infinity);
}
auto math(const detail::UniformKind& k) {
  return boost_math(bm::uniform_distribution<double, BoostPolicy>(k.lower, k.upper), k.lower,
                    k.upper);
}
auto math(const detail::GammaKind& k) {
  return boost_math(bm::gamma_distribution<double, BoostPolicy>(k.shape, k.scale), 0.0, infinity);
}
auto math(const detail::ExponentialKind& k) {
  return boost_math(bm::exponential_distribution<double, BoostPolicy>(1 / k.scale), 0.0, infinity);
}
auto math(const detail::BetaKind& k) {
  return BoostMath<bm::beta_distribution<double, BoostPolicy>>{
      bm::beta_distribution<double, BoostPolicy>(k.alpha, k.beta), k.lower, k.upper, k.lower,
      k.upper - k.lower};
}
auto math(const detail::WeibullKind& k) {
  return boost_math(bm::weibull_distribution<double, BoostPolicy>(k.shape, k.scale), 0.0, infinity);
}
auto math(const detail::LognormalKind& k) {
  return boost_math(bm::lognormal_distribution<double, BoostPolicy>(k.mu, k.sigma), 0.0, infinity);
}
auto math(const detail::TruncatedNormalKind& k) {
  return TruncatedNormal(k.mean, k.sd, k.lower, k.upper);
}

// θ = F_θ⁻¹(F_ξ(ξ)), through the complements in the upper half so that a
// germ node close to its upper end does not round u to 1 (e.g. the Weibull's
// -s ln(1 - b) at b → 1).
template <class M>
double inverse_cdf_map(const M& m, const Germ& germ, double xi) {
  const double u = germ_to_unit(germ, xi);
  if (u <= 0.5) return m.quantile(u);
  return m.quantile_complement(germ_to_unit_complement(germ, xi));
}

// The affine Wiener–Askey maps; the remaining kinds fall through to the
// inverse-CDF map (lognormal only has its closed form with the Hermite germ).
double map_from_germ(const detail::NormalKind& k, const Germ&, double xi) {
  return k.mean + k.sd * xi;
}
double map_from_germ(const detail::UniformKind& k, const Germ&, double xi) {
  return 0.5 * (k.lower + k.upper) + 0.5 * (k.upper - k.lower) * xi;
}
double map_from_germ(const detail::GammaKind& k, const Germ&, double xi) { return k.scale * xi; }
double map_from_germ(const detail::ExponentialKind& k, const Germ&, double xi) {
  return k.scale * xi;
}
double map_from_germ(const detail::BetaKind& k, const Germ&, double xi) {
  return k.lower + (k.upper - k.lower) * 0.5 * (xi + 1);
}
double map_from_germ(const detail::WeibullKind& k, const Germ& germ, double xi) {
  // Exp(1) to Weibull in closed form: s ξ^{1/k} (exact; for k = 1 affine).
  if (germ.family == GermFamily::Laguerre && germ.alpha == 0) {
    return k.shape == 1 ? k.scale * xi : k.scale * std::pow(std::max(xi, 0.0), 1 / k.shape);
  }
  return inverse_cdf_map(math(k), germ, xi);
}
double map_from_germ(const detail::LognormalKind& k, const Germ& germ, double xi) {
  if (germ.family == GermFamily::Hermite) return std::exp(k.mu + k.sigma * xi);
  return inverse_cdf_map(math(k), germ, xi);
}
double map_from_germ(const detail::TruncatedNormalKind& k, const Germ& germ, double xi) {
  return inverse_cdf_map(math(k), germ, xi);
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0; }

void require_finite_ordered(const char* where, double lower, double upper) {
  detail::require(std::isfinite(lower) && std::isfinite(upper) && lower < upper, where,
                  "lower, upper", "finite with lower < upper", detail::format_pair(lower, upper));
}

}  // namespace

Distribution Distribution::normal(double mean, double sd) {
  detail::require(std::isfinite(mean), "Distribution::normal", "mean", "finite", mean);
  detail::require(finite_positive(sd), "Distribution::normal", "sd", "finite and > 0", sd);
  return Distribution(detail::NormalKind{mean, sd}, Germ::hermite());
}

Distribution Distribution::uniform(double lower, double upper) {
  require_finite_ordered("Distribution::uniform", lower, upper);
  return Distribution(detail::UniformKind{lower, upper}, Germ::legendre());
}

Distribution Distribution::gamma(double shape, double scale) {
  detail::require(finite_positive(shape), "Distribution::gamma", "shape", "finite and > 0", shape);
  detail::require(finite_positive(scale), "Distribution::gamma", "scale", "finite and > 0", scale);
  return Distribution(detail::GammaKind{shape, scale}, Germ::laguerre(shape - 1));
}

Distribution Distribution::exponential(double scale) {
  detail::require(finite_positive(scale), "Distribution::exponential", "scale",
                  "finite and > 0 (the mean, 1/rate)", scale);
  return Distribution(detail::ExponentialKind{scale}, Germ::laguerre(0));
}

Distribution Distribution::beta(double alpha, double beta, double lower, double upper) {
  detail::require(finite_positive(alpha), "Distribution::beta", "alpha", "finite and > 0", alpha);
  detail::require(finite_positive(beta), "Distribution::beta", "beta", "finite and > 0", beta);
  require_finite_ordered("Distribution::beta", lower, upper);
  return Distribution(detail::BetaKind{alpha, beta, lower, upper},
                      Germ::jacobi(beta - 1, alpha - 1));
}

Germ Distribution::default_weibull_germ(double shape) {
  return shape == 1 ? Germ::laguerre(0) : Germ::hermite();
}

Distribution Distribution::weibull(double shape, double scale) {
  return weibull(shape, scale, default_weibull_germ(shape));
}

Distribution Distribution::weibull(double shape, double scale, Germ germ) {
  detail::require(finite_positive(shape), "Distribution::weibull", "shape", "finite and > 0",
                  shape);
  detail::require(finite_positive(scale), "Distribution::weibull", "scale", "finite and > 0",
                  scale);
  validate(germ);
  return Distribution(detail::WeibullKind{shape, scale}, germ);
}

Distribution Distribution::lognormal(double mu, double sigma, Germ germ) {
  detail::require(std::isfinite(mu), "Distribution::lognormal", "mu", "finite", mu);
  detail::require(finite_positive(sigma), "Distribution::lognormal", "sigma", "finite and > 0",
                  sigma);
  validate(germ);
  return Distribution(detail::LognormalKind{mu, sigma}, germ);
}

Distribution Distribution::truncated_normal(double mean, double sd, double lower, double upper,
                                            Germ germ) {
  validate(germ);
  // TruncatedNormal's constructor checks the parameters; build one here so
  // that a bad one fails at the factory, not at first use.
  try {
    TruncatedNormal check(mean, sd, lower, upper);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("Distribution::truncated_normal: ") + e.what());
  }
  return Distribution(detail::TruncatedNormalKind{mean, sd, lower, upper}, germ);
}

double Distribution::pdf(double x) const {
  return std::visit([&](const auto& k) { return math(k).pdf(x); }, kind_);
}

double Distribution::cdf(double x) const {
  return std::visit([&](const auto& k) { return math(k).cdf(x); }, kind_);
}

double Distribution::quantile(double u) const {
  detail::require(u >= 0 && u <= 1, "Distribution::quantile", "u", "in [0, 1]", u);
  return std::visit([&](const auto& k) { return math(k).quantile(u); }, kind_);
}

double Distribution::mean() const {
  return std::visit([](const auto& k) { return math(k).mean(); }, kind_);
}

double Distribution::variance() const {
  return std::visit([](const auto& k) { return math(k).variance(); }, kind_);
}

double Distribution::std() const { return std::sqrt(variance()); }

std::pair<double, double> Distribution::support() const {
  return std::visit(
      [](const auto& k) {
        const auto m = math(k);
        return std::pair<double, double>(m.lower(), m.upper());
      },
      kind_);
}

double Distribution::from_germ(double xi) const {
  return std::visit([&](const auto& k) { return map_from_germ(k, germ_, xi); }, kind_);
}

bool Distribution::is_askey() const {
  return !std::holds_alternative<detail::WeibullKind>(kind_) &&
         !std::holds_alternative<detail::LognormalKind>(kind_) &&
         !std::holds_alternative<detail::TruncatedNormalKind>(kind_);
}

std::string Distribution::kind_name() const {
  struct Name {
    std::string operator()(const detail::NormalKind&) const { return "normal"; }
    std::string operator()(const detail::UniformKind&) const { return "uniform"; }
    std::string operator()(const detail::GammaKind&) const { return "gamma"; }
    std::string operator()(const detail::ExponentialKind&) const { return "exponential"; }
    std::string operator()(const detail::BetaKind&) const { return "beta"; }
    std::string operator()(const detail::WeibullKind&) const { return "weibull"; }
    std::string operator()(const detail::LognormalKind&) const { return "lognormal"; }
    std::string operator()(const detail::TruncatedNormalKind&) const { return "truncated_normal"; }
  };
  return std::visit(Name{}, kind_);
}

std::vector<std::pair<std::string, double>> Distribution::parameters() const {
  using Parameters = std::vector<std::pair<std::string, double>>;
  struct List {
    Parameters operator()(const detail::NormalKind& k) const {
      return {{"mean", k.mean}, {"sd", k.sd}};
    }
    Parameters operator()(const detail::UniformKind& k) const {
      return {{"lower", k.lower}, {"upper", k.upper}};
    }
    Parameters operator()(const detail::GammaKind& k) const {
      return {{"shape", k.shape}, {"scale", k.scale}};
    }
    Parameters operator()(const detail::ExponentialKind& k) const { return {{"scale", k.scale}}; }
    Parameters operator()(const detail::BetaKind& k) const {
      return {{"alpha", k.alpha}, {"beta", k.beta}, {"lower", k.lower}, {"upper", k.upper}};
    }
    Parameters operator()(const detail::WeibullKind& k) const {
      return {{"shape", k.shape}, {"scale", k.scale}};
    }
    Parameters operator()(const detail::LognormalKind& k) const {
      return {{"mu", k.mu}, {"sigma", k.sigma}};
    }
    Parameters operator()(const detail::TruncatedNormalKind& k) const {
      return {{"mean", k.mean}, {"sd", k.sd}, {"lower", k.lower}, {"upper", k.upper}};
    }
  };
  return std::visit(List{}, kind_);
}

}  // namespace hps::chaos
