// Monte Carlo Sobol indices on whole studies: against the Gauss grid's
// indices (computed from the expansion's coefficients, an independent
// method), the same bits on 1 and 2 threads, and the settings refused.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hps/invalid_setting.hpp"
#include "hps/uq/run.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::uq {
namespace {

RunOptions sobol_mc(std::int64_t rows, int threads) {
  RunOptions o;
  o.method = Method::MonteCarlo;
  o.mc.sobol = true;
  o.mc.samples = rows;
  o.mc.seed = 5;
  o.threads = threads;
  return o;
}

TEST(SobolMc, AgreesWithTheGaussGridsIndicesOnTheCstr) {
  const Scenario scenario = testing::shipped_scenario("cstr_paper.toml");
  RunOptions grid;
  grid.gpc.points = {8};
  grid.gpc.order = 7;
  const Result reference = run(scenario, grid);
  RunSummary summary;
  const Result mc = run(scenario, sobol_mc(200, 2), &summary);
  EXPECT_EQ(summary.samples, 200 * 4);
  EXPECT_EQ(summary.sobol_rows, 200);
  EXPECT_EQ(mc.method, Method::MonteCarlo);
  ASSERT_EQ(mc.total_sobol.size(), 2u);
  ASSERT_EQ(mc.total_sobol_low.size(), 2u);
  // One study's intervals over the instants share their samples, so their
  // misses come in runs; their coverage over repetitions is the estimator's
  // test (tests/chaos/test_pick_freeze_sobol.cpp). Here: every index within
  // twice its interval's half-width of the interval's centre, where the
  // grid is accurate (u1 switches at a θ-dependent time, a kink the grid's
  // indices blur).
  int cells = 0, first_near = 0, total_near = 0;
  const auto near = [](double value, double low, double high) {
    return std::abs(value - 0.5 * (low + high)) <= (high - low);
  };
  for (std::size_t p = 0; p < 2; ++p) {
    for (int q = 0; q < mc.quantity_count(); ++q) {
      if (mc.quantities[q] == "u1") continue;
      for (int k = 0; k < mc.instant_count(); ++k) {
        const double s = reference.first_order_sobol[p](q, k), st = reference.total_sobol[p](q, k);
        if (std::isnan(s) || std::isnan(mc.first_order_sobol[p](q, k))) continue;
        ++cells;
        first_near += near(s, mc.first_order_sobol_low[p](q, k), mc.first_order_sobol_high[p](q, k));
        total_near += near(st, mc.total_sobol_low[p](q, k), mc.total_sobol_high[p](q, k));
      }
    }
  }
  ASSERT_GT(cells, 100);
  EXPECT_GE(first_near, cells * 95 / 100) << "of " << cells;
  EXPECT_GE(total_near, cells * 95 / 100) << "of " << cells;
  // The moments are plain Monte Carlo's over the 400 A and B points.
  EXPECT_EQ(mc.used_samples, 400);
  for (int q = 0; q < mc.quantity_count(); ++q) {
    for (int k = 0; k < mc.instant_count(); ++k) {
      EXPECT_LE(std::abs(mc.mean(q, k) - reference.mean(q, k)),
                5.0 * mc.mean_standard_error(q, k) + reference.mean_error(q, k))
          << mc.quantities[q] << " at " << k;
    }
  }
}

TEST(SobolMc, SameBitsOnOneAndTwoThreads) {
  const Scenario scenario = testing::shipped_scenario("cstr_paper.toml");
  const Result one = run(scenario, sobol_mc(40, 1));
  const Result two = run(scenario, sobol_mc(40, 2));
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_TRUE(one.total_sobol[p].array().isNaN().cwiseEqual(two.total_sobol[p].array().isNaN()).all());
    EXPECT_TRUE((one.total_sobol[p].array().isNaN() || one.total_sobol[p].array() == two.total_sobol[p].array()).all());
    EXPECT_TRUE((one.first_order_sobol_high[p].array().isNaN() ||
                 one.first_order_sobol_high[p].array() == two.first_order_sobol_high[p].array())
                    .all());
  }
  EXPECT_TRUE(one.mean.cwiseEqual(two.mean).all());
}

TEST(SobolMc, RefusesOtherSamplingAndTheControlVariateTogether) {
  const Scenario scenario = testing::shipped_scenario("cstr_paper.toml");
  RunOptions o = sobol_mc(20, 1);
  o.mc.sampling = Sampling::LatinHypercube;
  try {
    run(scenario, o);
    FAIL() << "Latin hypercube accepted";
  } catch (const InvalidSetting& e) {
    EXPECT_NE(std::string(e.what()).find("study.mc.sampling"), std::string::npos) << e.what();
  }
  o = sobol_mc(20, 1);
  o.mc.control_variate = true;
  EXPECT_THROW(run(scenario, o), InvalidSetting);
  o = sobol_mc(20, 1);
  o.mc.sobol_confidence = 1.5;
  EXPECT_THROW(run(scenario, o), InvalidSetting);
}

}  // namespace
}  // namespace hps::uq
