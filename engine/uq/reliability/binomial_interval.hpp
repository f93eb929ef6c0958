#pragma once

// Exact intervals for a probability estimated by counting: k hits in n
// independent closed loops.

#include <cstdint>

namespace hps::uq::reliability {

struct ProbabilityInterval {
  double lower = 0.0, upper = 1.0;
};

// The Clopper–Pearson interval at `confidence` (two-sided, α/2 each side):
// lower = the α/2 quantile of Beta(k, n − k + 1), upper = the 1 − α/2
// quantile of Beta(k + 1, n − k); 0 and 1 at the ends. With k = 0 the
// interval is the one-sided [0, zero_failure_bound(n, confidence)] instead,
// which is what a zero-failure certificate states. Throws
// std::invalid_argument unless 0 ≤ k ≤ n, n ≥ 1 and 0 < confidence < 1.
ProbabilityInterval clopper_pearson(std::int64_t hits, std::int64_t runs, double confidence);

// n loops, none hit: P ≤ 1 − (1 − confidence)^{1/n} with that confidence.
double zero_failure_bound(std::int64_t runs, double confidence);

// The fewest loops whose zero-failure bound is ≤ probability:
// ⌈ln(1 − confidence) / ln(1 − probability)⌉ (≈ 3/p at 95 %).
std::int64_t zero_failure_runs(double probability, double confidence);

// An interval from an estimate and its coefficient of variation, for the
// estimators that are products or weighted means (subset simulation,
// importance sampling): the estimate taken as lognormal with that CoV, so
// σ² = ln(1 + CoV²) and the interval is p·exp(∓z σ) with z the normal
// quantile at (1 + confidence)/2 (positive, and asymmetric as the estimators'
// distributions are at small sample counts).
ProbabilityInterval lognormal_interval(double probability, double cov, double confidence);

}  // namespace hps::uq::reliability
