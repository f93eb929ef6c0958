// Finding the kinks from what the solver did (engine/uq/methods/kink_detection.hpp)
// and sharing the points over the slabs (engine/uq/methods/kink_gpc.hpp), on
// synthetic closed loops whose input is max(bound, v_k(ξ)) with a known
// switch time τ(ξ): the fit must return τ's gradient direction and cut at
// every step τ passes.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "hps/chaos/grid.hpp"
#include "hps/uq/methods/kink_detection.hpp"
#include "hps/uq/methods/kink_gpc.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/run.hpp"
#include "hps/uq/study/validate_run_options.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::uq {
namespace {

TEST(KinkDetection, SwitchTimeExtrapolatesTheDistanceToZero) {
  // Leaves at τ = 3.25: d_k = 2 (k − 3.25) for k > 3.25.
  Eigen::VectorXd d(8);
  for (int k = 0; k < 8; ++k) d(k) = std::max(0.0, 2.0 * (k - 3.25));
  EXPECT_NEAR(switch_time(d, 1e-9), 3.25, 1e-12);
  // Reaches the bound at τ = 4.6: d_k = 1.5 (4.6 − k) before.
  for (int k = 0; k < 8; ++k) d(k) = std::max(0.0, 1.5 * (4.6 - k));
  EXPECT_NEAR(switch_time(d, 1e-9), 4.6, 1e-12);
  EXPECT_TRUE(std::isnan(switch_time(Eigen::VectorXd::Zero(8), 1e-9)));
  EXPECT_TRUE(std::isnan(switch_time(Eigen::VectorXd::Ones(8), 1e-9)));
}

TEST(KinkDetection, SwitchStepIsTheFirstStepWhoseActivityDiffersFromTheStart) {
  // On the bound (within the tolerance) for steps 0..3, off it from step 4.
  EXPECT_EQ(switch_step((Eigen::VectorXd(6) << 0, 1e-10, 0, 5e-10, 0.2, 0.4).finished(), 1e-9), 4);
  // Off the bound until it reaches it at step 2, and off again later.
  EXPECT_EQ(switch_step((Eigen::VectorXd(6) << 0.3, 0.1, 0, 0, 0.5, 0.5).finished(), 1e-9), 2);
  EXPECT_EQ(switch_step(Eigen::VectorXd::Zero(6), 1e-9), -1);
  EXPECT_EQ(switch_step(Eigen::VectorXd::Ones(6), 1e-9), -1);
  // The switch time lies in the step before its switch step.
  const Eigen::VectorXd d = (Eigen::VectorXd(6) << 0, 0, 0, 0.05, 0.25, 0.45).finished();
  EXPECT_GT(switch_time(d, 1e-9), switch_step(d, 1e-9) - 1);
  EXPECT_LE(switch_time(d, 1e-9), switch_step(d, 1e-9));
}

TEST(KinkDetection, FindsTheDirectionAndTheCutsOfALinearSwitchTime) {
  // One state, two inputs; input 1 sits on its lower bound −1 until
  // τ(ξ) = 10 + 1.5 ξ_1 − 0.5 ξ_2 and rises at 0.05 per step; input 0
  // never touches its bounds.
  const chaos::Grid pilot = chaos::tensor_grid({chaos::Germ::hermite(), chaos::Germ::hermite()}, {3, 3});
  std::vector<SampleResult> runs;
  for (int j = 0; j < pilot.size(); ++j) {
    SampleResult r;
    r.xi = pilot.nodes.col(j);
    const double tau = 10.0 + 1.5 * r.xi(0) - 0.5 * r.xi(1);
    r.values.resize(3, 30);
    for (int k = 0; k < 30; ++k) {
      r.values(0, k) = 0.1 * k;
      r.values(1, k) = 0.3 * std::sin(k);
      r.values(2, k) = -1.0 + std::max(0.0, 0.05 * (k - tau));
    }
    runs.push_back(r);
  }
  const KinkSplit split = detect_kinks(runs, 1, Eigen::Vector2d(-2, -1), Eigen::Vector2d(2, 1), 3.0);
  ASSERT_TRUE(split.found);
  EXPECT_EQ(split.input, 1);
  EXPECT_FALSE(split.upper);
  const Eigen::Vector2d expected = Eigen::Vector2d(1.5, -0.5).normalized();
  EXPECT_NEAR((split.direction - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR(split.offset_and_gradient(0), 10.0, 1e-12);
  // |g| = 1.58: within |n·ξ| < 3, τ passes 10 ± 4.74, steps 6..14.
  ASSERT_EQ(split.cuts.size(), 9u);
  const double slope = std::sqrt(1.5 * 1.5 + 0.25);
  for (std::size_t i = 0; i < split.cuts.size(); ++i) {
    EXPECT_NEAR(split.cuts[i], (6.0 + static_cast<double>(i) - 10.0) / slope, 1e-12);
  }
  // A run's observed step is the first step off the bound, ⌈τ⌉ here, and
  // the fit predicts it from n·ξ alone; the prediction changes at the cuts.
  const auto input = [](double tau) {
    Eigen::VectorXd u(30);
    for (int k = 0; k < 30; ++k) u(k) = -1.0 + std::max(0.0, 0.05 * (k - tau));
    return u;
  };
  for (const Eigen::Vector2d& xi : {Eigen::Vector2d(0.3, -1.0), Eigen::Vector2d(-1.7, 0.4), Eigen::Vector2d(2.2, 2.9)}) {
    const double tau = 10.0 + 1.5 * xi(0) - 0.5 * xi(1);
    EXPECT_EQ(observed_switch_step(split, input(tau)), static_cast<int>(std::ceil(tau)));
    EXPECT_EQ(predicted_switch_step(split, split.direction.dot(xi)), static_cast<int>(std::ceil(tau)));
  }
  EXPECT_EQ(observed_switch_step(split, Eigen::VectorXd::Constant(30, -1.0)), -1);
  for (std::size_t i = 0; i < split.cuts.size(); ++i) {
    EXPECT_EQ(predicted_switch_step(split, split.cuts[i] - 1e-9), 6 + static_cast<int>(i));
    EXPECT_EQ(predicted_switch_step(split, split.cuts[i] + 1e-9), 7 + static_cast<int>(i));
  }
  // No run switches in the other input, and a failed run hides nothing.
  runs[0].failed = true;
  EXPECT_FALSE(detect_kinks(runs, 1, Eigen::Vector2d(-2, -1), Eigen::Vector2d(2, 1), 3.0).found);
}

TEST(KinkGpc, PilotGrids) {
  GpcOptions options;  // the corners by default
  const Eigen::MatrixXd two = pilot_grid(options, 2);
  ASSERT_EQ(two.rows(), 2);
  ASSERT_EQ(two.cols(), 4);
  // Every corner once; each coordinate's mean square that of (0, ±√3): 2.
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(two.row(i).cwiseAbs().minCoeff(), std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(two.row(i).squaredNorm() / 4, 2.0, 1e-14);
    EXPECT_NEAR(two.row(i).sum(), 0.0, 1e-15);
  }
  EXPECT_NEAR(two.row(0).dot(two.row(1)), 0.0, 1e-15);  // uncorrelated: the slopes fit apart
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) EXPECT_GT((two.col(a) - two.col(b)).norm(), 1.0);
  EXPECT_EQ(pilot_grid(options, 3).cols(), 8);
  // One parameter: the two corners and the centre, so the fit keeps a residual.
  const Eigen::MatrixXd one = pilot_grid(options, 1);
  ASSERT_EQ(one.cols(), 3);
  EXPECT_DOUBLE_EQ(one(0, 2), 0.0);
  options.pilot = PilotKind::Gauss;
  options.pilot_points = 3;
  EXPECT_EQ(pilot_grid(options, 2).cols(), 9);
  EXPECT_NEAR(pilot_grid(options, 2).row(0).cwiseAbs().maxCoeff(), std::sqrt(3.0), 1e-14);
}

TEST(KinkGpc, ManyParametersNeedNoCornerPilot) {
  // 13 parameters: 2^13 corners would be refused; the axial pilot needs 27.
  RunOptions options;
  options.method = Method::Gpc;
  options.gpc.algorithm = GpcAlgorithm::KinkSplit;
  options.gpc.max_runs = minimum_slab_split_runs(13);
  EXPECT_TRUE(validate(options, 13).empty());
  options.gpc.max_runs -= 1;
  std::vector<SettingProblem> problems = validate(options, 13);
  ASSERT_EQ(problems.size(), 1u) << "a budget below the axial pilot and one slab was accepted";
  EXPECT_EQ(problems[0].key, "study.gpc.max_runs");
  options.gpc.max_runs = 200;
  options.gpc.pilot = PilotKind::Gauss;
  options.gpc.pilot_points = 11;
  problems = validate(options, 13);  // checked whatever the dimension
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "study.gpc.pilot_points");
}

TEST(KinkGpc, PointsPerSlabGiveAtLeastTwoAndFollowTheMass) {
  const std::vector<double> masses{0.05, 0.2, 0.5, 0.2, 0.05};
  const std::vector<int> p = points_per_slab(masses, 20);
  EXPECT_EQ(std::accumulate(p.begin(), p.end(), 0), 20);
  for (const int n : p) EXPECT_GE(n, 2);
  EXPECT_GT(p[2], p[1]);
  EXPECT_GE(p[1], p[0]);
  EXPECT_EQ(p[0], p[4]);
  const std::vector<int> few = points_per_slab(masses, 3);
  for (const int n : few) EXPECT_EQ(n, 2);
}

}  // namespace
}  // namespace hps::uq

namespace hps::uq {
namespace {

// The paper's CSTR: u1 leaves its lower bound near step 11 at a θ-dependent
// step. The split grid must find that switch, and its moments must agree
// with a much finer Gauss tensor grid (16 × 16, 256 closed loops) within
// the two estimates — the independent check that the estimate covers.
TEST(KinkGpc, CstrFindsTheSwitchOfU1AndAgreesWithAFineTensorGrid) {
  const Scenario scenario = testing::shipped_scenario("cstr_paper.toml");
  RunOptions split = scenario.study;
  split.gpc.algorithm = GpcAlgorithm::KinkSplit;
  split.threads = 2;
  RunSummary summary;
  const Result kinks = run(scenario, split, &summary);
  ASSERT_TRUE(summary.kinks.found);
  EXPECT_EQ(summary.kinks.input, "u1");
  EXPECT_EQ(summary.kinks.bound, "lower");
  EXPECT_NEAR(summary.kinks.switch_step, 10.7, 0.5);
  EXPECT_FALSE(summary.kinks.cuts.empty());
  EXPECT_EQ(summary.samples, 4 + 14 * 3);  // the corner pilot
  // The 3 × 3 Gauss pilot the corners stand in for finds the same cuts to
  // within a few hundredths (BENCHMARKS.md, "Kinks": 3 digits).
  RunOptions gauss_pilot = split;
  gauss_pilot.gpc.pilot = PilotKind::Gauss;
  RunSummary gauss_summary;
  run(scenario, gauss_pilot, &gauss_summary);
  EXPECT_EQ(gauss_summary.kinks.pilot_runs, 9);
  ASSERT_EQ(gauss_summary.kinks.cuts.size(), summary.kinks.cuts.size());
  for (std::size_t c = 0; c < summary.kinks.cuts.size(); ++c) {
    EXPECT_NEAR(summary.kinks.cuts[c], gauss_summary.kinks.cuts[c], 0.02) << c;
  }

  RunOptions fine = scenario.study;
  fine.gpc.points = {16};
  fine.gpc.order = 15;
  fine.threads = 2;
  const Result tensor = run(scenario, fine);
  for (int q = 0; q < kinks.quantity_count(); ++q) {
    for (int k = 0; k < kinks.instant_count(); ++k) {
      EXPECT_LE(std::abs(kinks.mean(q, k) - tensor.mean(q, k)), kinks.mean_error(q, k) + tensor.mean_error(q, k))
          << kinks.quantities[q] << " at " << kinks.times(k);
      EXPECT_LE(std::abs(kinks.variance(q, k) - tensor.variance(q, k)),
                kinks.variance_error(q, k) + tensor.variance_error(q, k))
          << kinks.quantities[q] << " at " << kinks.times(k);
    }
  }
}

}  // namespace
}  // namespace hps::uq
