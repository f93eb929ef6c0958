#include "hps/chaos/truncated_normal.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <cmath>

#include "hps/chaos/detail/boost_policy.hpp"
#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {
namespace {

using StandardNormal = boost::math::normal_distribution<double, detail::BoostPolicy>;

// Built per call (it is two doubles) rather than held as a namespace-scope
// object, which another translation unit's static initializer could reach
// before it is constructed.
double Phi(double z) { return boost::math::cdf(StandardNormal(), z); }
double Q(double z) { return boost::math::cdf(boost::math::complement(StandardNormal(), z)); }
// Arguments clamped to [0, 1]: they are differences such as Q(α) - u·Z, which
// rounding can push just outside.
double Phi_inverse(double p) {
  return boost::math::quantile(StandardNormal(), std::clamp(p, 0.0, 1.0));
}
double Q_inverse(double q) {
  return boost::math::quantile(boost::math::complement(StandardNormal(), std::clamp(q, 0.0, 1.0)));
}
double density(double z) { return std::isfinite(z) ? boost::math::pdf(StandardNormal(), z) : 0.0; }
// z φ(z), which is 0 at ±∞ (where the product would be ∞ · 0).
double z_density(double z) { return std::isfinite(z) ? z * density(z) : 0.0; }

}  // namespace

TruncatedNormal::TruncatedNormal(double mean, double sd, double lower, double upper)
    : mu_(mean), sigma_(sd), lower_(lower), upper_(upper) {
  constexpr const char* where = "TruncatedNormal";
  detail::require(std::isfinite(mean), where, "mean", "finite", mean);
  detail::require(std::isfinite(sd) && sd > 0, where, "sd", "finite and > 0", sd);
  detail::require(!std::isnan(lower) && !std::isnan(upper) && lower < upper, where, "lower, upper",
                  "lower < upper (either may be infinite)", detail::format_pair(lower, upper));
  alpha_ = standardized(lower);
  beta_ = standardized(upper);
  phi_lower_ = Phi(alpha_);
  q_lower_ = Q(alpha_);
  phi_upper_ = Phi(beta_);
  q_upper_ = Q(beta_);
  mass_ = alpha_ > 0 ? q_lower_ - q_upper_ : phi_upper_ - phi_lower_;
  detail::require(mass_ > 0, where, "[lower, upper]",
                  "an interval with probability mass > 0 in double precision",
                  detail::format_pair(lower, upper));
}

double TruncatedNormal::from_standardized(double z) const {
  return std::clamp(mu_ + sigma_ * std::clamp(z, alpha_, beta_), lower_, upper_);
}

double TruncatedNormal::pdf(double x) const {
  if (x < lower_ || x > upper_) return 0;
  return density(standardized(x)) / (sigma_ * mass_);
}

double TruncatedNormal::cdf(double x) const {
  if (x <= lower_) return 0;
  if (x >= upper_) return 1;
  const double z = standardized(x);
  return (z <= 0 ? Phi(z) - phi_lower_ : q_lower_ - Q(z)) / mass_;
}

double TruncatedNormal::cdf_complement(double x) const {
  if (x <= lower_) return 1;
  if (x >= upper_) return 0;
  const double z = standardized(x);
  return (z > 0 ? Q(z) - q_upper_ : phi_upper_ - Phi(z)) / mass_;
}

double TruncatedNormal::quantile(double u) const {
  detail::require(u >= 0 && u <= 1, "TruncatedNormal::quantile", "u", "in [0, 1]", u);
  const double p = phi_lower_ + u * mass_;
  return from_standardized(p <= 0.5 ? Phi_inverse(p) : Q_inverse(q_lower_ - u * mass_));
}

double TruncatedNormal::quantile_complement(double q) const {
  detail::require(q >= 0 && q <= 1, "TruncatedNormal::quantile_complement", "q", "in [0, 1]", q);
  const double upper_tail = q_upper_ + q * mass_;
  return from_standardized(upper_tail <= 0.5 ? Q_inverse(upper_tail)
                                             : Phi_inverse(phi_upper_ - q * mass_));
}

double TruncatedNormal::mean() const {
  return mu_ + sigma_ * (density(alpha_) - density(beta_)) / mass_;
}

double TruncatedNormal::variance() const {
  const double shift = (density(alpha_) - density(beta_)) / mass_;
  return sigma_ * sigma_ * (1 + (z_density(alpha_) - z_density(beta_)) / mass_ - shift * shift);
}

}  // namespace hps::chaos
