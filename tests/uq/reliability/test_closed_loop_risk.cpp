#include <gtest/gtest.h>

#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/reliability/closed_loop_limit_state.hpp"
#include "hps/uq/reliability/risk_study.hpp"
#include "tests/support/shipped_scenarios.hpp"

// The estimators on true closed loops of the paper's CSTR: the same bits on
// one and on two threads, and the limit state against a closed loop run
// alone.

namespace {

namespace rel = hps::uq::reliability;

// T above 3.7 K after the initial instant: P ≈ 0.1, so a few hundred loops
// see hits.
hps::uq::Event warm_after_start(const hps::uq::Scenario& s) {
  hps::uq::Event e;
  e.name = "warm";
  e.quantity = "T";
  e.quantity_index = 1;
  e.level = 3.7;
  e.window_start = s.problem.sample_time;
  e.window_end = s.problem.final_time;
  return e;
}

void expect_same(const rel::RiskEstimate& a, const rel::RiskEstimate& b) {
  EXPECT_EQ(a.probability, b.probability);
  EXPECT_EQ(a.cov, b.cov);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_EQ(a.runs, b.runs);
  EXPECT_EQ(a.hits, b.hits);
  ASSERT_EQ(a.hit_samples.size(), b.hit_samples.size());
  for (std::size_t i = 0; i < a.hit_samples.size(); ++i) {
    EXPECT_EQ(a.hit_samples[i].z, b.hit_samples[i].z);
    EXPECT_EQ(a.hit_samples[i].margin, b.hit_samples[i].margin);
    EXPECT_EQ(a.hit_samples[i].time, b.hit_samples[i].time);
  }
}

TEST(ClosedLoopRisk, SubsetSameBitsOnOneAndTwoThreads) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Subset;
  o.subset_chains = rel::SubsetChains::Plain;
  o.samples_per_level = 100;
  o.max_runs = 300;
  o.seed = 4;
  o.threads = 1;
  const rel::RiskEstimate one = rel::estimate_risk(s, warm_after_start(s), o);
  o.threads = 2;
  const rel::RiskEstimate two = rel::estimate_risk(s, warm_after_start(s), o);
  EXPECT_GT(one.hits, 0);
  EXPECT_GE(one.levels.size(), 2u);
  expect_same(one, two);
}

// Delayed acceptance: the 36-loop surrogate first (counted), then chains
// screened on it, the same bits on one and two threads.
TEST(ClosedLoopRisk, DelayedAcceptanceSubsetSameBitsOnOneAndTwoThreads) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Subset;
  o.subset_chains = rel::SubsetChains::DelayedAcceptance;
  o.samples_per_level = 100;
  o.max_runs = 36 + 300;
  o.seed = 4;
  o.threads = 1;
  const rel::RiskEstimate one = rel::estimate_risk(s, warm_after_start(s), o);
  o.threads = 2;
  const rel::RiskEstimate two = rel::estimate_risk(s, warm_after_start(s), o);
  EXPECT_EQ(one.surrogate_runs, 36);
  EXPECT_LE(one.runs, 336);
  EXPECT_GT(one.hits, 0);
  ASSERT_GE(one.levels.size(), 2u);
  EXPECT_LT(one.levels[1].screen_pass, 1.0);
  EXPECT_LT(one.levels[1].runs, 90);  // 90 candidates, some screened out
  expect_same(one, two);
}

TEST(ClosedLoopRisk, ImportanceSameBitsOnOneAndTwoThreads) {
  const hps::uq::Scenario s = hps::testing::shipped_scenario("cstr_paper.toml");
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Importance;
  o.max_runs = 36 + 100;  // the 6 x 6 surrogate fit and 100 weighted loops
  o.seed = 4;
  o.threads = 1;
  const rel::RiskEstimate one = rel::estimate_risk(s, warm_after_start(s), o);
  o.threads = 2;
  const rel::RiskEstimate two = rel::estimate_risk(s, warm_after_start(s), o);
  EXPECT_EQ(one.surrogate_runs, 36);
  EXPECT_EQ(one.runs, 136);
  EXPECT_GT(one.hits, 0);
  expect_same(one, two);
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
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Subset;
  o.samples_per_level = 100;
  o.max_runs = 300;
  o.seed = 4;
  o.threads = 1;
  const rel::RiskEstimate a = rel::estimate_risk(s, between, o);
  o.threads = 2;
  const rel::RiskEstimate b = rel::estimate_risk(s, between, o);
  EXPECT_GT(a.hits, 0);
  expect_same(a, b);
}

}  // namespace
