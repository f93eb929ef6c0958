#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hps/uq/reliability/subset_genealogy.hpp"

// The family-tree covariance of subset simulation's levels on trees whose
// answer follows by hand.

namespace {

namespace rel = hps::uq::reliability;

// N indicators, the first `hits` of them 1.
std::vector<char> first_hits(std::int64_t n, std::int64_t hits) {
  std::vector<char> h(static_cast<std::size_t>(n), 0);
  for (std::int64_t i = 0; i < hits; ++i) h[static_cast<std::size_t>(i)] = 1;
  return h;
}

TEST(SubsetGenealogy, IndependentPointsGiveTheBinomialCoV) {
  rel::SubsetGenealogy g(1000);
  g.add_level(first_hits(1000, 100), 0.1);
  EXPECT_NEAR(g.cov(), std::sqrt(0.9 / (0.1 * 1000)), 1e-14);
}

// Chains that never move (every state its seed): a chain is all hits or
// none, so level 1's δ² is L times the binomial one, Au & Beck's with
// γ = L − 1.
TEST(SubsetGenealogy, ChainsThatNeverMoveCountOncePerChain) {
  const std::int64_t n = 1000, length = 10, chains = n / length;
  rel::SubsetGenealogy g(n);
  g.add_level(first_hits(n, chains), 0.1);
  std::vector<std::int64_t> seeds(static_cast<std::size_t>(chains));
  for (std::int64_t c = 0; c < chains; ++c) seeds[static_cast<std::size_t>(c)] = c;
  g.start_chains(seeds, length);
  std::vector<char> hit(static_cast<std::size_t>(n), 0);
  for (std::int64_t c = 0; c < 20; ++c) {  // 20 of 100 chains hit in every state: p̂ = 0.2
    for (std::int64_t s = 0; s < length; ++s) hit[static_cast<std::size_t>(c * length + s)] = 1;
  }
  g.add_level(hit, 0.2);
  ASSERT_EQ(g.level_covs().size(), 2u);
  EXPECT_NEAR(g.level_covs()[1], std::sqrt(length * 0.8 / (0.2 * n)), 1e-12);
  // Level 0's seeds all hit alike: no covariance between the two levels.
  EXPECT_NEAR(g.successive_correlations()[0], 0.0, 1e-14);
  EXPECT_NEAR(g.cov(), std::hypot(g.level_covs()[0], g.level_covs()[1]), 1e-14);
}

// Level 2's chains are the children of level 1's, and a level-1 chain with
// more hits has more children. Level 1 (10 chains of 10): chain 0 hits in 6
// states, chain 1 in 4, the others in none (p̂₁ = 0.1); chain 0's 6 children
// hit in every state, chain 1's 4 in none (p̂₂ = 0.6). By hand, with each
// chain's deviation Σ (I − p̂)/(N p̂): level 1's are 0.5, 0.3 and −0.1 (8
// times), δ₁² = 0.42; level 2's families sum to 0.4 and −0.4, δ₂² = 0.32;
// their covariance 0.5 · 0.4 − 0.3 · 0.4 = 0.08; level 0 gives δ₀² = 0.09
// and no covariance (its seeds all hit alike). CoV² = 0.09 + 0.42 + 0.32 +
// 2 · 0.08 = 0.99.
TEST(SubsetGenealogy, ChildrenOfTheChainsThatHitMoreCorrelateTheLevels) {
  const std::int64_t n = 100, length = 10;
  rel::SubsetGenealogy g(n);
  g.add_level(first_hits(n, 10), 0.1);
  std::vector<std::int64_t> seeds;
  for (std::int64_t c = 0; c < 10; ++c) seeds.push_back(c);
  g.start_chains(seeds, length);
  std::vector<char> hit1(static_cast<std::size_t>(n), 0);
  for (int s = 0; s < 6; ++s) hit1[static_cast<std::size_t>(s)] = 1;
  for (int s = 0; s < 4; ++s) hit1[static_cast<std::size_t>(10 + s)] = 1;
  g.add_level(hit1, 0.1);
  g.start_chains({0, 1, 2, 3, 4, 5, 10, 11, 12, 13}, length);
  g.add_level(first_hits(n, 60), 0.6);
  ASSERT_EQ(g.level_covs().size(), 3u);
  EXPECT_NEAR(g.level_covs()[0], 0.3, 1e-14);
  EXPECT_NEAR(g.level_covs()[1], std::sqrt(0.42), 1e-14);
  EXPECT_NEAR(g.level_covs()[2], std::sqrt(0.32), 1e-14);
  EXPECT_NEAR(g.successive_correlations()[0], 0.0, 1e-14);
  EXPECT_NEAR(g.successive_correlations()[1], 0.08 / std::sqrt(0.42 * 0.32), 1e-14);
  EXPECT_NEAR(g.cov(), std::sqrt(0.99), 1e-14);
}

}  // namespace
