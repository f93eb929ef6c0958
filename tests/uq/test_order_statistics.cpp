// Type-7 quantiles by bucket selection against the definition on a full sort.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hps/uq/analysis/order_statistics.hpp"

namespace hps::uq {
namespace {

std::vector<double> by_sorting(std::vector<double> values, const std::vector<double>& levels) {
  std::sort(values.begin(), values.end());
  std::vector<double> out;
  const double n1 = static_cast<double>(values.size() - 1);
  for (const double p : levels) {
    const double position = p * n1;
    const auto lo = static_cast<std::size_t>(std::floor(position));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    out.push_back(values[lo] + (position - static_cast<double>(lo)) * (values[hi] - values[lo]));
  }
  return out;
}

void expect_exact(const std::vector<double>& values, const std::vector<double>& levels, OrderStatisticsWorkspace& w) {
  std::vector<double> copy = values, out(levels.size());
  type7_quantiles(copy, levels, out, w);
  const std::vector<double> expected = by_sorting(values, levels);
  for (std::size_t i = 0; i < levels.size(); ++i) {
    if (std::isnan(expected[i])) {
      EXPECT_TRUE(std::isnan(out[i])) << "level " << levels[i];  // ∞ − ∞ between two infinite neighbours
    } else {
      EXPECT_EQ(out[i], expected[i]) << "level " << levels[i];
    }
  }
  std::sort(copy.begin(), copy.end());
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(copy, sorted);  // reordered, nothing lost
}

const std::vector<double> kLevels{0.0, 0.001, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 0.999, 1.0};

TEST(OrderStatistics, EqualTheSortedDefinition) {
  std::mt19937_64 rng(3);
  OrderStatisticsWorkspace w;  // reused across calls of different sizes
  std::normal_distribution<double> normal;
  std::lognormal_distribution<double> heavy(0.0, 3.0);
  for (const std::size_t n : {2u, 3u, 17u, 1000u, 100001u}) {
    std::vector<double> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = normal(rng);
      b[i] = heavy(rng);  // most values in the first bucket
    }
    expect_exact(a, kLevels, w);
    expect_exact(b, kLevels, w);
  }
}

TEST(OrderStatistics, HandleTiesAndMassesAtABound) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  OrderStatisticsWorkspace w;
  std::vector<double> clipped(50000), ties(20000), constant(1000, 0.25);
  for (double& v : clipped) v = std::clamp(u(rng), -1.0, 1.0);  // a quarter at each bound
  for (std::size_t i = 0; i < ties.size(); ++i) ties[i] = static_cast<double>(i % 7);
  expect_exact(clipped, kLevels, w);
  expect_exact(ties, kLevels, w);
  expect_exact(constant, kLevels, w);
  // Values a few ulps apart: the buckets' width is far below 1e-16.
  std::vector<double> close(3000);
  for (std::size_t i = 0; i < close.size(); ++i) close[i] = std::nextafter(1.0, 2.0) * (1.0 + static_cast<double>(i % 5) * 1e-16);
  expect_exact(close, kLevels, w);
}

TEST(OrderStatistics, FallBackToASortWhenNotFinite) {
  OrderStatisticsWorkspace w;
  const double inf = std::numeric_limits<double>::infinity();
  expect_exact({3.0, -inf, 1.0, inf, 2.0, 0.5}, {0.0, 0.3, 0.5, 1.0}, w);
  expect_exact({1.0, std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 0.0}, {0.2, 0.5, 0.8}, w);
}

}  // namespace
}  // namespace hps::uq
