#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "hps/uq/study/sample_plan.hpp"
#include "tests/support/paper_problems.hpp"

namespace hps::uq {
namespace {

Scenario two_parameter_scenario() {
  Scenario s;
  s.model = testing::cstr_model();
  s.nominal_theta = s.model->info().nominal_parameters;
  s.uncertain.push_back({"k0", 0, chaos::Distribution::normal(7.2e10, 3.6e9)});
  s.uncertain.push_back({"dH", 1, chaos::Distribution::uniform(-5e4, -4.5e4)});
  return s;
}

TEST(SamplePlan, MonteCarloDrawsDependOnlyOnSeedAndIndex) {
  const Scenario s = two_parameter_scenario();
  McOptions o;
  o.samples = 1000;
  o.seed = 42;
  const SamplePlan a = SamplePlan::monte_carlo(s, o);
  const SamplePlan b = SamplePlan::monte_carlo(s, o);
  // Any order of drawing gives the same sample i.
  for (std::int64_t i : {999, 3, 500, 0}) {
    EXPECT_EQ(a.sample(i).theta, b.sample(i).theta);
    EXPECT_EQ(a.sample(i).weight, 1.0 / 1000);
  }
  EXPECT_NE(a.sample(1).theta, a.sample(2).theta);
  o.seed = 43;
  EXPECT_NE(SamplePlan::monte_carlo(s, o).sample(1).theta, a.sample(1).theta);
  // The draws have the distributions' moments (to Monte Carlo accuracy).
  double mean = 0, var = 0;
  for (int i = 0; i < 1000; ++i) mean += a.sample(i).theta(0) / 1000;
  for (int i = 0; i < 1000; ++i) var += std::pow(a.sample(i).theta(0) - mean, 2) / 1000;
  EXPECT_NEAR(mean, 7.2e10, 4 * 3.6e9 / std::sqrt(1000.0));
  EXPECT_NEAR(std::sqrt(var), 3.6e9, 0.1 * 3.6e9);
}

TEST(SamplePlan, LatinHypercubeHitsEveryStratumOnce) {
  const Scenario s = two_parameter_scenario();
  McOptions o;
  o.samples = 200;
  o.sampling = Sampling::LatinHypercube;
  const SamplePlan plan = SamplePlan::monte_carlo(s, o);
  for (int d = 0; d < 2; ++d) {
    std::set<int> strata;
    for (int i = 0; i < 200; ++i) {
      const double u = plan.sample(i).xi(d);
      ASSERT_GT(u, 0.0);
      ASSERT_LT(u, 1.0);
      strata.insert(static_cast<int>(u * 200));
    }
    EXPECT_EQ(strata.size(), 200u);
  }
}

TEST(SamplePlan, SobolPointsAreTheSequence) {
  const Scenario s = two_parameter_scenario();
  McOptions o;
  o.samples = 8;
  o.sampling = Sampling::Sobol;
  const SamplePlan plan = SamplePlan::monte_carlo(s, o);
  // Points 1..4 of the 2-D Sobol sequence: (1/2,1/2), (3/4,1/4), (1/4,3/4), (3/8,3/8).
  const double expected[4][2] = {{0.5, 0.5}, {0.75, 0.25}, {0.25, 0.75}, {0.375, 0.375}};
  for (int i = 0; i < 4; ++i) {
    for (int d = 0; d < 2; ++d) EXPECT_NEAR(plan.sample(i).xi(d), expected[i][d], 1e-15) << i << " " << d;
  }
}

TEST(SamplePlan, GpcTensorNodesMapThroughTheDistributions) {
  const Scenario s = two_parameter_scenario();
  GpcOptions o;
  o.points = {3, 2};
  o.order = 1;
  const SamplePlan plan = SamplePlan::gpc(s, o);
  ASSERT_EQ(plan.size(), 6);
  double weight = 0;
  for (int i = 0; i < 6; ++i) {
    const Sample smp = plan.sample(i);
    weight += smp.weight;
    EXPECT_DOUBLE_EQ(smp.theta(0), 7.2e10 + 3.6e9 * smp.xi(0));
    EXPECT_DOUBLE_EQ(smp.theta(1), -4.75e4 + 2.5e3 * smp.xi(1));
  }
  EXPECT_NEAR(weight, 1.0, 1e-15);
  // Gauss–Hermite 3 points: 0, ±√3.
  EXPECT_NEAR(plan.sample(2).xi(0), std::sqrt(3.0), 1e-14);
  EXPECT_EQ(plan.basis()->size(), 3);  // total degree 1 in 2-D
}

}  // namespace
}  // namespace hps::uq
