#include <gtest/gtest.h>

#include <cmath>

#include "hps/uq/reliability/subset_level_size.hpp"
#include "hps/uq/reliability/subset_simulation.hpp"
#include "tests/support/analytic_limit_states.hpp"

// Subset simulation's level size N from a budget: the closed form of the
// rule, and on a plane whose P is known, that the levels it was sized for
// run within the budget.

namespace {

namespace rel = hps::uq::reliability;

TEST(SubsetLevelSize, LevelsAndRunsAsTheRuleSays) {
  EXPECT_EQ(rel::predicted_subset_levels(0.5, 0.1, 12), 1);
  EXPECT_EQ(rel::predicted_subset_levels(1e-3, 0.1, 12), 3);  // exactly p0³: three levels
  EXPECT_EQ(rel::predicted_subset_levels(9.46e-4, 0.1, 12), 4);
  EXPECT_EQ(rel::predicted_subset_levels(1.667e-5, 0.1, 12), 5);
  EXPECT_EQ(rel::predicted_subset_levels(1e-30, 0.1, 12), 12);
  EXPECT_EQ(rel::predicted_subset_runs(1000, 3, 0.1, 1.0), 2800);
  EXPECT_EQ(rel::predicted_subset_runs(1000, 4, 0.1, 0.5), 2350);
  EXPECT_EQ(rel::prior_pass_share(rel::SubsetChains::Plain), 1.0);
  EXPECT_EQ(rel::prior_pass_share(rel::SubsetChains::DelayedAcceptance), 0.5);
}

TEST(SubsetLevelSize, NFromTheBudgetByHand) {
  // Screened, 4 levels: N (1 + 0.9 (0.5·2 + 0.6)) = 2.44 N ≤ 2964 → 1214 → 1210.
  rel::LevelSizeChoice c = rel::subset_level_size_for_budget(2964, 9.6e-4, rel::SubsetChains::DelayedAcceptance, 0.1, 12);
  EXPECT_EQ(c.samples_per_level, 1210);
  EXPECT_EQ(c.levels, 4);
  EXPECT_EQ(c.pass_share, 0.5);
  EXPECT_NE(c.reason.find("4 level(s)"), std::string::npos) << c.reason;
  // Screened, 2 levels: level 1 starts on the worst case, N + 0.9 N ≤ 1000 → 526 → 520.
  EXPECT_EQ(rel::subset_level_size_for_budget(1000, 0.05, rel::SubsetChains::DelayedAcceptance, 0.1, 12).samples_per_level,
            520);
  // Plain, 3 levels: 2.8 N ≤ 2964 → 1058 → 1050; one level: the whole budget.
  EXPECT_EQ(rel::subset_level_size_for_budget(2964, 1e-3, rel::SubsetChains::Plain, 0.1, 12).samples_per_level, 1050);
  EXPECT_EQ(rel::subset_level_size_for_budget(2964, 0.3, rel::SubsetChains::Plain, 0.1, 12).samples_per_level, 2960);
  // No estimate of P: 1000, or what fits three levels (2.8 N ≤ 2000 → 710).
  c = rel::subset_level_size_for_budget(10000, 0.0, rel::SubsetChains::Plain, 0.1, 12);
  EXPECT_EQ(c.samples_per_level, 1000);
  EXPECT_NE(c.reason.find("no estimate of P"), std::string::npos) << c.reason;
  EXPECT_EQ(rel::subset_level_size_for_budget(2000, std::nan(""), rel::SubsetChains::Plain, 0.1, 12).samples_per_level,
            710);
  // Too small a budget gives a level below 10/p0, for the caller to refuse.
  EXPECT_LT(rel::subset_level_size_for_budget(200, 1e-5, rel::SubsetChains::Plain, 0.1, 12).samples_per_level, 100);
}

// P = 5e-4 (four levels) on the plane: with N from the budget the four levels
// run within it, for plain chains (whose cost the rule knows exactly) and
// screened ones on a close surrogate (whose pass share is a prior), on every
// seed; a tenth more per level than the rule allows breaks the budget of
// plain chains' last level (the test can fail).
TEST(SubsetLevelSize, LevelsItWasSizedForRunWithinTheBudget) {
  const double beta = 3.290526731491926;  // Φ(−β) = 5e-4 (scipy.stats.norm.isf(5e-4))
  auto g = hps::testing::plane(beta);
  auto close = rel::FunctionLimitState(2, [beta](const Eigen::Ref<const Eigen::VectorXd>& z) {
    return (z(0) + z(1)) / std::sqrt(2.0) - beta + 0.05 * std::sin(3.0 * z(0));
  });
  for (const rel::SubsetChains chains : {rel::SubsetChains::Plain, rel::SubsetChains::DelayedAcceptance}) {
    SCOPED_TRACE(rel::subset_chains_name(chains));
    for (const std::int64_t budget : {2000, 3000, 5000}) {
      const rel::LevelSizeChoice c = rel::subset_level_size_for_budget(budget, 5e-4, chains, 0.1, 12);
      ASSERT_EQ(c.levels, 4);
      rel::SubsetOptions o;
      o.samples_per_level = c.samples_per_level;
      o.max_runs = budget;
      o.chains = chains;
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        o.seed = seed;
        const rel::RiskEstimate e = rel::estimate_subset(g, o, &close);
        EXPECT_LE(e.runs, budget);
        EXPECT_EQ(e.levels.size(), 4u) << "budget " << budget << " seed " << seed;
        EXPECT_TRUE(e.complete);
      }
      if (chains == rel::SubsetChains::Plain) {
        o.samples_per_level = c.samples_per_level + 10 * (c.samples_per_level / 100);
        o.seed = 1;
        EXPECT_LT(rel::estimate_subset(g, o).levels.size(), 4u) << "budget " << budget;
      }
    }
  }
}

}  // namespace
