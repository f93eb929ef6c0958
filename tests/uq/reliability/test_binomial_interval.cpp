#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hps/uq/reliability/binomial_interval.hpp"

namespace {

using hps::uq::reliability::clopper_pearson;
using hps::uq::reliability::lognormal_interval;
using hps::uq::reliability::zero_failure_bound;
using hps::uq::reliability::zero_failure_runs;

// Reference values from SciPy 1.10.1 (Debian's python3-scipy), computed
// independently of Boost:
//   lower = scipy.stats.beta.ppf(α/2, k, n - k + 1)
//   upper = scipy.stats.beta.ppf(1 - α/2, k + 1, n - k)
struct Reference {
  long long hits, runs;
  double confidence, lower, upper;
};
constexpr Reference kScipy[] = {
    {3, 100, 0.95, 0.006229971538306395, 0.08517605297428002},
    {1, 1000, 0.95, 2.5317487491294045e-05, 0.005558924279826672},
    {50, 100000, 0.95, 0.000371131701783494, 0.0006591351958693718},
    {7, 20, 0.95, 0.15390920478454118, 0.5921885345328282},
    {5, 1000, 0.99, 0.001079506609804738, 0.01408514817525056},
};

TEST(ClopperPearson, MatchesScipyBetaQuantiles) {
  for (const Reference& r : kScipy) {
    const auto interval = clopper_pearson(r.hits, r.runs, r.confidence);
    EXPECT_NEAR(interval.lower, r.lower, 1e-12 * r.lower) << r.hits << "/" << r.runs;
    EXPECT_NEAR(interval.upper, r.upper, 1e-12 * r.upper) << r.hits << "/" << r.runs;
  }
}

TEST(ClopperPearson, ClosedFormsAtTheEnds) {
  // k = n: the lower end solves p^n = α/2 (Beta(n, 1) has cdf p^n).
  const auto all = clopper_pearson(100, 100, 0.95);
  EXPECT_NEAR(all.lower, std::pow(0.025, 1.0 / 100.0), 1e-13);
  EXPECT_EQ(all.upper, 1.0);
  // k = 1 of n = 1: Beta(1, 1) is uniform, the lower end is α/2.
  EXPECT_NEAR(clopper_pearson(1, 1, 0.9).lower, 0.05, 1e-14);
}

TEST(ClopperPearson, NoHitGivesTheZeroFailureBound) {
  const auto none = clopper_pearson(0, 3000, 0.95);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_EQ(none.upper, zero_failure_bound(3000, 0.95));
}

TEST(ClopperPearson, RejectsImpossibleCounts) {
  EXPECT_THROW(clopper_pearson(5, 4, 0.95), std::invalid_argument);
  EXPECT_THROW(clopper_pearson(-1, 4, 0.95), std::invalid_argument);
  EXPECT_THROW(clopper_pearson(1, 4, 1.0), std::invalid_argument);
}

TEST(ZeroFailure, BoundIsOneMinusAlphaToTheOneOverN) {
  for (long long n : {1LL, 10LL, 2996LL, 1000000LL}) {
    // In long double, so that the reference's own cancellation stays below the tolerance.
    const auto expected = static_cast<double>(1.0L - std::pow(0.05L, 1.0L / static_cast<long double>(n)));
    EXPECT_NEAR(zero_failure_bound(n, 0.95), expected, 1e-12 * expected) << n;
  }
  // The "rule of three": about 3/n at 95 %.
  EXPECT_NEAR(zero_failure_bound(1000000, 0.95) * 1e6, -std::log(0.05), 1e-5);
}

TEST(ZeroFailure, RunsForACertificate) {
  // ln(0.05)/ln(1 - 1e-3) = 2994.2: 2995 loops certify P ≤ 1e-3.
  EXPECT_EQ(zero_failure_runs(1e-3, 0.95), 2995);
  EXPECT_LE(zero_failure_bound(2995, 0.95), 1e-3);
  EXPECT_GT(zero_failure_bound(2994, 0.95), 1e-3);
  EXPECT_EQ(zero_failure_runs(1e-6, 0.95), static_cast<long long>(std::ceil(std::log(0.05) / std::log1p(-1e-6))));
}

TEST(LognormalInterval, HasTheCovsSpread) {
  // σ = √ln(1 + 0.3²); z(0.975) = 1.959963984540054.
  const double sigma = std::sqrt(std::log(1.09));
  const auto interval = lognormal_interval(1e-5, 0.3, 0.95);
  EXPECT_NEAR(interval.lower, 1e-5 * std::exp(-1.959963984540054 * sigma), 1e-17);
  EXPECT_NEAR(interval.upper, 1e-5 * std::exp(1.959963984540054 * sigma), 1e-17);
}

}  // namespace
