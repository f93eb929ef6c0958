#pragma once

// The normal distribution N(μ, σ²) restricted to [lower, upper] — the one
// distribution hps needs that Boost.Math (1.74) does not ship. Built on
// Boost's normal cdf, complementary cdf and quantiles; every formula picks the
// tail (Φ or Q = 1 - Φ) in which it does not cancel, so an interval far out in
// a tail (say [μ + 8σ, μ + 9σ]) keeps full relative accuracy in cdf and
// quantile. The variance formula still subtracts terms of size ~α², so its
// relative accuracy there is ~1e-16·α² (α the standardized lower end).

namespace hps::chaos {

class TruncatedNormal {
 public:
  // σ > 0; lower < upper, either may be infinite; the interval must carry
  // probability mass representable in double precision.
  TruncatedNormal(double mean, double sd, double lower, double upper);

  double pdf(double x) const;
  double cdf(double x) const;
  double cdf_complement(double x) const;  // 1 - cdf(x) without cancellation
  double quantile(double u) const;
  double quantile_complement(double q) const;  // x with 1 - cdf(x) = q
  double mean() const;
  double variance() const;

  double lower() const { return lower_; }
  double upper() const { return upper_; }

 private:
  double standardized(double x) const { return (x - mu_) / sigma_; }
  double from_standardized(double z) const;

  double mu_, sigma_, lower_, upper_;
  double alpha_, beta_;         // standardized ends
  double phi_lower_, q_lower_;  // Φ(α), 1 - Φ(α)
  double phi_upper_, q_upper_;  // Φ(β), 1 - Φ(β)
  double mass_;                 // Φ(β) - Φ(α), computed in the accurate tail
};

}  // namespace hps::chaos
