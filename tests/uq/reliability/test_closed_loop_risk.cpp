#include <gtest/gtest.h>

#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/reliability/closed_loop_limit_state.hpp"
#include "hps/uq/reliability/risk_study.hpp"
#include "tests/support/cstr_events.hpp"
#include "tests/support/same_estimate.hpp"
#include "tests/support/shipped_scenarios.hpp"

// The estimators on true closed loops of the paper's CSTR: the same bits on
// one and on two threads, and the limit state against a closed loop run
// alone.

namespace {

namespace rel = hps::uq::reliability;
using hps::testing::warm_after_start;

// The estimate of `event` with `o` on one thread and on two.
std::pair<rel::RiskEstimate, rel::RiskEstimate> on_one_and_two_threads(const hps::uq::Scenario& s,
                                                                       const hps::uq::Event& event,
                                                                       rel::RiskOptions o) {
  o.threads = 1;
  rel::RiskEstimate one = rel::estimate_risk(s, event, o);
  o.threads = 2;
  return {std::move(one), rel::estimate_risk(s, event, o)};
}

// Subset simulation of `warm` with N points per level within max_runs.
rel::RiskOptions subset_options(rel::SubsetChains chains, std::int64_t per_level, std::int64_t max_runs) {
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Subset;
  o.subset_chains = chains;
  o.samples_per_level = per_level;
  o.max_runs = max_runs;
  o.seed = 4;
  return o;
}

TEST(ClosedLoopRisk, SubsetSameBitsOnOneAndTwoThreads) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  const auto [one, two] =
      on_one_and_two_threads(s, warm_after_start(s), subset_options(rel::SubsetChains::Plain, 100, 300));
  EXPECT_GT(one.hits, 0);
  EXPECT_GE(one.levels.size(), 2u);
  hps::testing::expect_same_estimate(one, two);
}

// Delayed acceptance: the 36-loop surrogate first (counted), then chains
// screened on it, the same bits on one and two threads.
TEST(ClosedLoopRisk, DelayedAcceptanceSubsetSameBitsOnOneAndTwoThreads) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  const auto [one, two] =
      on_one_and_two_threads(s, warm_after_start(s), subset_options(rel::SubsetChains::DelayedAcceptance, 100, 336));
  EXPECT_EQ(one.surrogate_runs, 36);
  EXPECT_LE(one.runs, 336);
  EXPECT_GT(one.hits, 0);
  ASSERT_GE(one.levels.size(), 2u);
  EXPECT_LT(one.levels[1].screen_pass, 1.0);
  EXPECT_LT(one.levels[1].runs, 90);  // 90 candidates, some screened out
  hps::testing::expect_same_estimate(one, two);
}

// N from the budget (samples_per_level 0): sized on the surrogate's P, the
// loops within max_runs, the same N and bits on one and two threads (and so
// on a resume, which fits the same surrogate); that N given explicitly runs
// the very same estimate, and with it risk.json's N fields stay empty.
TEST(ClosedLoopRisk, SubsetLevelSizeFromTheBudget) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  const hps::uq::Event warm = warm_after_start(s);
  const rel::RiskOptions o = subset_options(rel::SubsetChains::DelayedAcceptance, 0, 36 + 400);
  const auto [one, two] = on_one_and_two_threads(s, warm, o);
  hps::testing::expect_same_estimate(one, two);
  EXPECT_EQ(one.level_runs, two.level_runs);
  ASSERT_GE(one.level_runs, 100);
  EXPECT_EQ(one.level_runs % 10, 0);
  EXPECT_LE(one.runs, o.max_runs);
  EXPECT_NE(one.level_runs_choice.find("surrogate's P"), std::string::npos) << one.level_runs_choice;
  EXPECT_GT(one.surrogate_probability, 0.0);
  EXPECT_EQ(one.levels.front().runs, one.level_runs);  // level 0 is N loops
  rel::RiskOptions given = o;
  given.samples_per_level = one.level_runs;
  given.threads = 2;
  const rel::RiskEstimate explicit_n = rel::estimate_risk(s, warm, given);
  hps::testing::expect_same_estimate(one, explicit_n);
  EXPECT_EQ(explicit_n.level_runs, 0);
  EXPECT_TRUE(explicit_n.level_runs_choice.empty());
  EXPECT_LT(explicit_n.surrogate_probability, 0.0);  // no biasing fit for a given N
}

// A budget too small for a level of 10/p0 points is refused naming
// max_runs: before anything runs when it is below 10/p0, after the
// surrogate's fit when the levels the surrogate's P needs leave too little.
TEST(ClosedLoopRisk, SubsetLevelSizeFromTooSmallABudgetIsRefused) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  hps::uq::Event hot = warm_after_start(s);
  hot.level = 3.815;  // P ≈ 1e-3: four levels
  rel::RiskOptions o = subset_options(rel::SubsetChains::DelayedAcceptance, 0, 90);
  std::vector<std::string> keys;
  for (const hps::SettingProblem& p : rel::validate(o)) keys.push_back(p.key);
  EXPECT_EQ(keys, std::vector<std::string>{"risk.max_runs"});
  rel::RiskOptions plain = subset_options(rel::SubsetChains::Plain, 0, 279);  // three levels of 100: 280
  keys.clear();
  for (const hps::SettingProblem& p : rel::validate(plain)) keys.push_back(p.key);
  EXPECT_EQ(keys, std::vector<std::string>{"risk.max_runs"});
  plain.max_runs = 280;
  EXPECT_TRUE(rel::validate(plain).empty());
  o.max_runs = 36 + 150;  // 150 / 2.44 → 60 points
  o.threads = 2;
  try {
    rel::estimate_risk(s, hot, o);
    ADD_FAILURE() << "a level of fewer than 100 points was run";
  } catch (const hps::InvalidSetting& e) {
    EXPECT_EQ(e.key(), "risk.max_runs");
    EXPECT_NE(e.expectation().find("at 60 points"), std::string::npos) << e.what();
    EXPECT_NE(e.expectation().find("risk.samples_per_level"), std::string::npos) << e.what();
  }
  o.samples_per_level = 100;  // given: runs as before, the budget ending it early
  EXPECT_LE(rel::estimate_risk(s, hot, o).runs, o.max_runs);
}

TEST(ClosedLoopRisk, ImportanceSameBitsOnOneAndTwoThreads) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Importance;
  o.max_runs = 36 + 100;  // the 6 x 6 surrogate fit and 100 weighted loops
  o.seed = 4;
  const auto [one, two] = on_one_and_two_threads(s, warm_after_start(s), o);
  EXPECT_EQ(one.surrogate_runs, 36);
  EXPECT_EQ(one.runs, 136);
  EXPECT_GT(one.hits, 0);
  hps::testing::expect_same_estimate(one, two);
  EXPECT_EQ(one.surrogate_probability, two.surrogate_probability);
}

TEST(ClosedLoopRisk, AutoRunsTheCheapestWithinTheBudget) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Auto;
  o.max_runs = 200;
  o.target_cov = 0.2;
  o.seed = 4;
  o.threads = 2;
  const rel::RiskEstimate e = rel::estimate_risk(s, warm_after_start(s), o);
  EXPECT_NE(e.method, rel::RiskMethod::Auto);
  EXPECT_NE(e.choice.find("predicted loops for CoV 0.2"), std::string::npos) << e.choice;
  EXPECT_LE(e.runs, 200);
  EXPECT_GT(e.surrogate_probability, 0.0);
  // P ≈ 0.1 with the fit's weights alike: importance sampling is predicted cheapest.
  EXPECT_EQ(e.method, rel::RiskMethod::Importance) << e.choice;
  EXPECT_GT(e.probability, 0.0);
}

TEST(ClosedLoopRisk, MarginIsTheLoopsWorstExcess) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  const hps::uq::Event e = warm_after_start(s);
  rel::ClosedLoopLimitState g(s, e, 2);
  Eigen::MatrixXd z(2, 2);
  z << 0.0, 1.5,  //
      0.0, -1.0;
  const rel::LimitStateValues v = g.evaluate(z);
  for (int i = 0; i < 2; ++i) {
    hps::mpc::ClosedLoop loop(s.model, s.problem, s.mpc);
    const hps::mpc::ClosedLoopResult r = loop.run(g.parameters(z.col(i)));
    double worst = -1e300;
    for (Eigen::Index k = 1; k < r.times.size(); ++k) worst = std::max(worst, r.states(1, k) - e.level);
    EXPECT_EQ(v.g(i), worst);
  }
  // θ at z = 0 is the means (Hermite germs).
  EXPECT_EQ(g.parameters(z.col(0)), s.nominal_theta);
}

// On the integration grid: the loops' instants are the same bits (the watch
// only observes the plant's steps), so the margin is never below the
// instants'; the same bits on one and two threads, for the margins and for an
// estimate.
TEST(ClosedLoopRisk, IntegrationGridMarginSameBitsAndNeverBelowTheInstants) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  const hps::uq::Event at_instants = warm_after_start(s);
  hps::uq::Event between = at_instants;
  between.check = hps::uq::EventCheck::Integration;
  Eigen::MatrixXd z(2, 6);
  z << 0.0, 1.5, -0.7, 2.2, 0.3, -1.9,  //
      0.0, -1.0, 0.4, 1.1, -2.0, 0.8;
  rel::ClosedLoopLimitState instants(s, at_instants, 1), one(s, between, 1), two(s, between, 2);
  const rel::LimitStateValues vi = instants.evaluate(z), v1 = one.evaluate(z), v2 = two.evaluate(z);
  EXPECT_EQ(v1.g, v2.g);
  EXPECT_EQ(v1.time, v2.time);
  for (Eigen::Index i = 0; i < z.cols(); ++i) {
    EXPECT_GE(v1.g(i), vi.g(i));
    EXPECT_LT(v1.g(i) - vi.g(i), 0.5) << "T moves little within 0.025 min";
    EXPECT_TRUE(v1.time(i) >= s.problem.sample_time && v1.time(i) <= s.problem.final_time);
  }
  const auto [a, b] = on_one_and_two_threads(s, between, subset_options(rel::SubsetChains::DelayedAcceptance, 100, 300));
  EXPECT_GT(a.hits, 0);
  hps::testing::expect_same_estimate(a, b);
}

}  // namespace
