// `--tolerance`: the adaptive sparse-grid study end to end on a closed loop
// whose moments are known in closed form, its budget, its summary, its
// determinism across thread counts and its option checks.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "hps/io/result_files.hpp"
#include "hps/mpc/autodiff_model.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/run.hpp"
#include "tests/support/linear_study.hpp"
#include "tests/support/test_folder.hpp"
#include "tests/support/test_models.hpp"

namespace hps::uq {
namespace {

RunOptions adaptive_options(double tolerance, int threads) {
  RunOptions o;
  o.gpc.algorithm = GpcAlgorithm::Adaptive;
  o.gpc.tolerance = tolerance;
  o.threads = threads;
  return o;
}

TEST(AdaptiveGpc, StopsByItselfWithTheClosedFormMoments) {
  const Scenario s = testing::shifted_linear_study();
  RunSummary summary;
  const Result r = run(s, adaptive_options(1e-3, 2), &summary);
  ASSERT_EQ(summary.failed_samples, 0);
  EXPECT_EQ(summary.refinement_stop, "tolerance");
  ASSERT_FALSE(summary.refinement.empty());
  EXPECT_EQ(summary.refinement.back().runs, summary.samples);
  EXPECT_LE(summary.refinement.back().mean_estimate, 1e-3);
  EXPECT_LE(summary.refinement.back().variance_estimate, 1e-3);
  EXPECT_LE(summary.samples, 10);  // an affine response needs the first levels only
  mpc::ClosedLoop loop(s.model, s.problem, s.mpc);
  const mpc::ClosedLoopResult nominal = loop.run(s.nominal_theta);
  const Eigen::Vector2d e = testing::ShiftedLinear::disturbance();
  for (int k = 0; k < r.instant_count(); ++k) {
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(r.mean(i, k), nominal.states(i, k), 1e-9);
      EXPECT_NEAR(r.mean(2 + i, k), nominal.inputs(i, k), 1e-9);
      EXPECT_NEAR(r.variance(2 + i, k), e(i) * e(i) * 0.01, 1e-9);
      // What it reports covers what it got.
      EXPECT_LE(std::abs(r.mean(2 + i, k) - nominal.inputs(i, k)), r.mean_error(2 + i, k) + 1e-12);
    }
  }
  // Every closed loop ran once, at its own node.
  std::set<double> nodes;
  for (const SampleRecord& rec : r.samples) nodes.insert(rec.xi(0));
  EXPECT_EQ(static_cast<std::int64_t>(nodes.size()), summary.samples);
}

TEST(AdaptiveGpc, HonoursTheBudgetAndSaysSo) {
  const Scenario s = testing::shifted_linear_study();
  RunOptions o = adaptive_options(1e-9, 1);
  o.gpc.max_runs = 3;
  RunSummary summary;
  const Result r = run(s, o, &summary);
  EXPECT_EQ(summary.refinement_stop, "budget");
  EXPECT_LE(summary.samples, 3);
  EXPECT_NE(summary.full_report().find("tolerance NOT met"), std::string::npos);
  // The history goes into summary.json.
  const testing::TestFolder folder;
  io::write_result_files(folder.path().string(), s, o, r, summary);
  std::ifstream in(folder / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("\"refinement\""), std::string::npos);
  EXPECT_NE(text.str().find("\"stop\": \"budget\""), std::string::npos);
  EXPECT_NE(text.str().find("\"history\""), std::string::npos);
}

TEST(AdaptiveGpc, OneAndTwoThreadsGiveTheSameBits) {
  const Scenario s = testing::shifted_linear_study();
  RunSummary one, two;
  const Result a = run(s, adaptive_options(1e-4, 1), &one);
  const Result b = run(s, adaptive_options(1e-4, 2), &two);
  EXPECT_EQ(one.samples, two.samples);
  EXPECT_TRUE(a.mean == b.mean);
  EXPECT_TRUE(a.variance == b.variance);
  EXPECT_TRUE(a.mean_error == b.mean_error);
}

TEST(AdaptiveGpc, FixedLejaGridsFromTheOptions) {
  // rule = leja: the tensor box of 3 Leja points and the Smolyak set of
  // level 2 (3 points in 1-D); an affine response is interpolated exactly,
  // so the moments are the closed form's and the one-level-lower estimate
  // (which sees the affine part already) is ~0.
  const Scenario s = testing::shifted_linear_study();
  const Eigen::Vector2d e = testing::ShiftedLinear::disturbance();
  for (const GridKind grid : {GridKind::Tensor, GridKind::Smolyak}) {
    RunOptions o;
    o.gpc.rule = RuleKind::Leja;
    o.gpc.grid = grid;
    o.gpc.points = {3};
    o.gpc.level = 2;
    o.threads = 1;
    RunSummary summary;
    const Result r = run(s, o, &summary);
    EXPECT_EQ(summary.samples, 3) << grid_name(grid);
    EXPECT_TRUE(summary.refinement_stop.empty());
    const int last = r.instant_count() - 1;
    EXPECT_NEAR(r.variance(2, last), e(0) * e(0) * 0.01, 1e-9) << grid_name(grid);
    EXPECT_LT(r.mean_error(2, last), 1e-6) << grid_name(grid);
  }
}

TEST(AdaptiveGpc, RejectsBadTolerancesAndBudgets) {
  const Scenario s = testing::shifted_linear_study();
  RunOptions o = adaptive_options(1.5, 1);
  EXPECT_THROW(run(s, o), InvalidSetting);
  o = adaptive_options(-1e-3, 1);
  EXPECT_THROW(run(s, o), InvalidSetting);
  o = adaptive_options(1e-3, 1);
  o.gpc.max_runs = 0;
  EXPECT_THROW(run(s, o), InvalidSetting);
}

}  // namespace
}  // namespace hps::uq
