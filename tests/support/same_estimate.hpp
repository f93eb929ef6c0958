#pragma once

// Two risk estimates with the same bits: what resuming, sharding and sharing
// closed loops among events must keep.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hps/uq/reliability/risk_estimate.hpp"

namespace hps::testing {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline void expect_same_estimate(const uq::reliability::RiskEstimate& a, const uq::reliability::RiskEstimate& b) {
  EXPECT_TRUE(same_bits(a.probability, b.probability)) << a.probability << " " << b.probability;
  EXPECT_TRUE(same_bits(a.lower, b.lower));
  EXPECT_TRUE(same_bits(a.upper, b.upper));
  EXPECT_TRUE(same_bits(a.cov, b.cov));
  EXPECT_EQ(a.runs, b.runs);
  EXPECT_EQ(a.hits, b.hits);
  EXPECT_EQ(a.failed_runs, b.failed_runs);
  EXPECT_EQ(a.interval_kind, b.interval_kind);
  ASSERT_EQ(a.hit_samples.size(), b.hit_samples.size());
  for (std::size_t i = 0; i < a.hit_samples.size(); ++i) {
    EXPECT_EQ(a.hit_samples[i].z, b.hit_samples[i].z);
    EXPECT_TRUE(same_bits(a.hit_samples[i].margin, b.hit_samples[i].margin));
    EXPECT_TRUE(same_bits(a.hit_samples[i].time, b.hit_samples[i].time) ||
                (std::isnan(a.hit_samples[i].time) && std::isnan(b.hit_samples[i].time)));
  }
}

}  // namespace hps::testing
