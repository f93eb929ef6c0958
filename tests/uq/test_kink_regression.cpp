// The split at kinks in many dimensions: the axial pilot, the switch it
// finds on the eight-parameter CSTR (uniform germs among its normal ones),
// moments against a Monte Carlo of the same scenario within the estimated
// errors, the budget, the same bits on 1 and 2 threads, and the settings
// refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hps/chaos/germ.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/io/scenario_file.hpp"
#include "hps/models/registry.hpp"
#include "hps/uq/methods/kink_detection.hpp"
#include "hps/uq/run.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::uq {
namespace {

RunOptions kink_split(std::int64_t runs, int threads) {
  RunOptions o;
  o.gpc.algorithm = GpcAlgorithm::KinkSplit;
  o.gpc.max_runs = runs;
  o.threads = threads;
  o.mc.seed = 11;
  return o;
}

TEST(KinkRegression, AxialPilotIsTheCentreAndTwoPointsPerAxis) {
  const Eigen::MatrixXd z = axial_pilot(8);
  ASSERT_EQ(z.rows(), 8);
  ASSERT_EQ(z.cols(), 17);
  EXPECT_EQ(z.col(0).norm(), 0.0);
  for (int j = 1; j < 17; ++j) {
    EXPECT_NEAR(z.col(j).norm(), std::sqrt(2.0), 1e-15);
    EXPECT_EQ((z.col(j).array() != 0.0).count(), 1);
  }
  EXPECT_LT(z.rowwise().sum().norm(), 1e-15);  // symmetric: the fit's slope is unbiased by the design
}

TEST(KinkRegression, FindsTheSwitchOnTheEightParameterCstrAndAgreesWithMonteCarlo) {
  const Scenario scenario = testing::shipped_scenario("cstr8_equations.toml");
  RunSummary summary;
  const Result split = run(scenario, kink_split(300, 2), &summary);
  EXPECT_TRUE(summary.kinks.used && summary.kinks.per_slab_regression);
  ASSERT_TRUE(summary.kinks.found);
  EXPECT_EQ(summary.kinks.input, "u1");
  EXPECT_EQ(summary.kinks.pilot_runs, 17);
  EXPECT_GE(summary.kinks.cuts.size(), 1u);
  EXPECT_LE(summary.samples, 300);
  for (const int runs : summary.kinks.points_along) EXPECT_GE(runs, kMinimumSlabRuns);
  ASSERT_TRUE(split.mean.allFinite());

  RunOptions mc;
  mc.method = Method::MonteCarlo;
  mc.mc.samples = 2000;
  mc.mc.seed = 4;
  mc.threads = 2;
  mc.keep_samples = true;
  const Result reference = run(scenario, mc);

  // The mass whose switch step the pilot's fit mispredicts, from the slabs'
  // closed loops, against the share of the Monte Carlo samples: each
  // sample's step from its u1, the prediction from n·z.
  ASSERT_EQ(summary.kinks.switch_steps.size(), summary.kinks.points_along.size());
  for (std::size_t k = 0; k < summary.kinks.switch_steps.size(); ++k) {
    int runs = 0;
    for (const RunSummary::KinkReport::StepCount& c : summary.kinks.switch_steps[k]) runs += c.runs;
    EXPECT_EQ(runs, summary.kinks.points_along[k]);  // none fails
  }
  KinkSplit pilot_fit;  // the pilot's fit, as the summary gives it
  pilot_fit.found = true;
  pilot_fit.bound = scenario.problem.input_lower(0);
  pilot_fit.tolerance = 1e-6 * (scenario.problem.input_upper(0) - scenario.problem.input_lower(0));
  ASSERT_GE(summary.kinks.cuts.size(), 2u);  // |g| from the cuts' spacing
  const double slope = 1.0 / (summary.kinks.cuts[1] - summary.kinks.cuts[0]);
  pilot_fit.offset_and_gradient = Eigen::Vector2d(summary.kinks.switch_step, slope);
  const Eigen::Map<const Eigen::VectorXd> n(summary.kinks.direction.data(),
                                            static_cast<Eigen::Index>(summary.kinks.direction.size()));
  int mispredicted = 0;
  for (const SampleRecord& sample : reference.samples) {
    Eigen::VectorXd z(sample.xi.size());  // a Monte Carlo sample's xi is its point of the unit cube
    for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = chaos::germ_from_unit(chaos::Germ::hermite(), sample.xi(i));
    const int states = static_cast<int>(scenario.problem.state_lower.size());
    mispredicted += observed_switch_step(pilot_fit, sample.values.row(states).transpose()) !=
                    predicted_switch_step(pilot_fit, n.dot(z));
  }
  const double share = static_cast<double>(mispredicted) / static_cast<double>(reference.samples.size());
  const double p = std::max(share, summary.kinks.mispredicted_mass);
  EXPECT_GT(share, 0.0);  // the cuts are planes; the CSTR's switching surfaces are not
  EXPECT_NEAR(summary.kinks.mispredicted_mass, share, 4.0 * std::sqrt(p * (1 - p) * (1.0 / 2000 + 1.0 / 283)));
  int checked = 0, covered = 0;
  for (int q = 0; q < split.quantity_count(); ++q) {
    for (int k = 0; k < split.instant_count(); ++k) {
      if (!(std::sqrt(reference.variance(q, k)) > reference.resolution(q))) continue;
      ++checked;
      covered += std::abs(split.mean(q, k) - reference.mean(q, k)) <=
                 split.mean_error(q, k) + 3.0 * reference.mean_standard_error(q, k);
    }
  }
  ASSERT_GT(checked, 100);
  EXPECT_GE(covered, checked * 95 / 100) << "of " << checked;
}

TEST(KinkRegression, SameBitsOnOneAndTwoThreads) {
  const Scenario scenario = testing::shipped_scenario("cstr8_equations.toml");
  const Result one = run(scenario, kink_split(80, 1));
  const Result two = run(scenario, kink_split(80, 2));
  EXPECT_TRUE(one.mean.cwiseEqual(two.mean).all());
  EXPECT_TRUE(one.variance.cwiseEqual(two.variance).all());
  EXPECT_TRUE(one.variance_error.cwiseEqual(two.variance_error).all());
}

// The eight-parameter CSTR whose model is NaN for k0 above mean + 1.94 σ
// (beyond the axial pilot's mean + √2 σ): a few slab runs fail.
Scenario cstr8_failing_at_large_k0() {
  std::ifstream file(std::string(HPS_SOURCE_DIR) + "/models/cstr8_equations.toml");
  std::stringstream text;
  text << file.rdbuf();
  std::string toml = text.str();
  const std::string rate = "rate = \"k0 * exp(-E / (R * T)) * CA\"";
  const auto at = toml.find(rate);
  if (at == std::string::npos) throw std::runtime_error("cstr8_equations.toml has no line " + rate);
  toml.replace(at, rate.size(), "rate = \"k0 * exp(-E / (R * T)) * CA + 0 * sqrt(7.9e10 - k0)\"");
  return io::parse_scenario(toml, "cstr8_failing", models::builtin_models());
}

TEST(KinkRegression, FailedSlabRunsAreLeftOutAndCountedSo) {
  const Scenario scenario = cstr8_failing_at_large_k0();
  RunSummary summary;
  const Result split = run(scenario, kink_split(150, 2), &summary);
  ASSERT_TRUE(summary.kinks.found);
  const std::int64_t slab_runs = summary.samples - summary.kinks.pilot_runs;
  EXPECT_GT(summary.failed_samples, 0);
  EXPECT_EQ(split.used_samples + summary.failed_samples, slab_runs);
  EXPECT_EQ(static_cast<std::int64_t>(split.failures.size()), summary.failed_samples);
  for (const auto& f : split.failures) EXPECT_GT(f.theta(0), 7.9e10);
  EXPECT_TRUE(summary.moments_valid);
  EXPECT_TRUE(split.mean.allFinite());
  EXPECT_TRUE(split.variance.allFinite());
}

TEST(KinkRegression, RefusesABudgetBelowThePilotAndOneSlab) {
  const Scenario scenario = testing::shipped_scenario("cstr8_equations.toml");
  try {
    run(scenario, kink_split(30, 1));
    FAIL() << "30 closed loops accepted";
  } catch (const InvalidSetting& e) {
    EXPECT_NE(std::string(e.what()).find("study.gpc.max_runs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("37"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hps::uq
