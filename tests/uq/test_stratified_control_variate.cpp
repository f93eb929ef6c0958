// Monte Carlo with a control variate stratified at a switch: chosen by
// run() for three or more parameters, the switch found on the
// eight-parameter CSTR, moments against an independent plain Monte Carlo
// within the two estimates' standard errors, the variance reduction, the
// same bits on 1 and 2 threads, and the settings it refuses.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hps/invalid_setting.hpp"
#include "hps/uq/run.hpp"
#include "hps/uq/study/validate_run_options.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::uq {
namespace {

RunOptions control_variate(std::int64_t samples, int threads) {
  RunOptions o;
  o.method = Method::MonteCarlo;
  o.mc.samples = samples;
  o.mc.seed = 5;
  o.mc.control_variate = true;
  o.threads = threads;
  return o;
}

TEST(StratifiedControlVariate, ChosenForManyParametersAndConsistentWithPlainMonteCarlo) {
  const Scenario scenario = testing::shipped_scenario("cstr8_equations.toml");
  RunSummary summary;
  const Result cv = run(scenario, control_variate(300, 2), &summary);
  EXPECT_EQ(cv.method, Method::MonteCarlo);
  EXPECT_EQ(summary.algorithm, "stratified control variate");
  EXPECT_TRUE(summary.kinks.strata_for_control_variate);
  ASSERT_TRUE(summary.kinks.found);
  EXPECT_EQ(summary.kinks.input, "u1");
  EXPECT_EQ(summary.kinks.pilot_runs, 17);
  EXPECT_EQ(summary.samples, 300);
  for (const int runs : summary.kinks.points_along) EXPECT_GE(runs, kMinimumSlabRuns);
  EXPECT_GT(summary.mean_variance_reduction, 10.0);
  EXPECT_GT(summary.variance_variance_reduction, 10.0);
  ASSERT_TRUE(cv.mean.allFinite() && cv.mean_standard_error.allFinite());
  EXPECT_TRUE(cv.samples.empty());  // not asked to keep them

  RunOptions plain;
  plain.method = Method::MonteCarlo;
  plain.mc.samples = 2000;
  plain.mc.seed = 4;
  plain.threads = 2;
  const Result reference = run(scenario, plain);
  int checked = 0, mean_covered = 0, variance_covered = 0;
  for (int q = 0; q < cv.quantity_count(); ++q) {
    for (int k = 0; k < cv.instant_count(); ++k) {
      if (!(std::sqrt(reference.variance(q, k)) > reference.resolution(q))) continue;
      ++checked;
      mean_covered += std::abs(cv.mean(q, k) - reference.mean(q, k)) <=
                      3.0 * (cv.mean_standard_error(q, k) + reference.mean_standard_error(q, k));
      variance_covered += std::abs(cv.variance(q, k) - reference.variance(q, k)) <=
                          3.0 * (cv.variance_standard_error(q, k) + reference.variance_standard_error(q, k));
    }
  }
  // Not 99.7 %: the plain Monte Carlo's own standard errors are too small
  // where its 2,000 samples hold too few of the early switches (mass ~1e-3).
  ASSERT_GT(checked, 100);
  EXPECT_GE(mean_covered, checked * 95 / 100) << "of " << checked;
  EXPECT_GE(variance_covered, checked * 95 / 100) << "of " << checked;
}

TEST(StratifiedControlVariate, SameBitsOnOneAndTwoThreads) {
  const Scenario scenario = testing::shipped_scenario("cstr8_equations.toml");
  const Result one = run(scenario, control_variate(80, 1));
  const Result two = run(scenario, control_variate(80, 2));
  EXPECT_TRUE(one.mean.cwiseEqual(two.mean).all());
  EXPECT_TRUE(one.variance.cwiseEqual(two.variance).all());
  EXPECT_TRUE(one.mean_standard_error.cwiseEqual(two.mean_standard_error).all());
  EXPECT_TRUE(one.variance_standard_error.cwiseEqual(two.variance_standard_error).all());
}

TEST(StratifiedControlVariate, NotForTwoParametersNorOtherSamplingNorCheckpoints) {
  const auto expect_refused = [](const Scenario& scenario, const RunOptions& o, const std::string& key) {
    try {
      run(scenario, o);
      ADD_FAILURE() << key << ": accepted";
    } catch (const InvalidSetting& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  // Two parameters: the plain control variate, and `stratified` by hand is refused.
  const Scenario paper = testing::shipped_scenario("cstr_paper.toml");
  RunSummary summary;
  run(paper, control_variate(40, 1), &summary);
  EXPECT_FALSE(summary.kinks.strata_for_control_variate);
  RunOptions by_hand = control_variate(40, 1);
  by_hand.mc.stratified = true;
  expect_refused(paper, by_hand, "study.mc.stratified");

  const Scenario eight = testing::shipped_scenario("cstr8_equations.toml");
  RunOptions lhs = control_variate(80, 1);
  lhs.mc.sampling = Sampling::LatinHypercube;
  expect_refused(eight, lhs, "study.mc.sampling");
  // The strata are cut within kink_reach: checked as for the split, before any closed loop.
  RunOptions unreachable = control_variate(80, 1);
  unreachable.gpc.kink_reach = -1.0;
  expect_refused(eight, unreachable, "study.gpc.kink_reach");
  ASSERT_EQ(validate(unreachable, eight.dimension()).size(), 1u);
  EXPECT_EQ(validate(unreachable, eight.dimension())[0].key, "study.gpc.kink_reach");
  EXPECT_TRUE(validate(control_variate(80, 1), eight.dimension()).empty());
  RunOptions checkpointed = control_variate(80, 1);
  checkpointed.checkpoint.path = "unused.checkpoint";
  expect_refused(eight, checkpointed, "checkpoint");
  // Fewer samples than the pilot and a stratum: the plain control variate.
  run(eight, control_variate(30, 1), &summary);
  EXPECT_FALSE(summary.kinks.strata_for_control_variate);
}

}  // namespace
}  // namespace hps::uq
