// gPC by sparse regression, Monte Carlo with a control variate and the
// automatic choice of algorithm, on whole studies.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hps/uq/methods/regression_gpc.hpp"
#include "hps/uq/run.hpp"
#include "hps/uq/study/validate_run_options.hpp"
#include "tests/support/linear_study.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::uq {
namespace {

RunOptions regression(std::int64_t runs, int threads) {
  RunOptions o;
  o.gpc.algorithm = GpcAlgorithm::Regression;
  o.gpc.max_runs = runs;
  o.threads = threads;
  o.mc.seed = 7;
  return o;
}

TEST(RegressionGpc, AffineStudyHasTheGaussGridsExactMoments) {
  // u(t) is affine in the normal offset, x(t) does not depend on it: a
  // degree-1 expansion is exact, and so is the Gauss grid's projection.
  const Scenario scenario = testing::shifted_linear_study();
  RunOptions grid;
  grid.gpc.points = {4};
  grid.gpc.order = 3;
  const Result exact = run(scenario, grid);
  RunSummary summary;
  const Result fitted = run(scenario, regression(20, 1), &summary);
  EXPECT_EQ(summary.algorithm, "regression");
  EXPECT_EQ(fitted.used_samples, 20);
  const double scale = exact.variance.maxCoeff();
  EXPECT_LT((fitted.mean - exact.mean).cwiseAbs().maxCoeff(), 1e-8 * std::sqrt(scale));
  EXPECT_LT((fitted.variance - exact.variance).cwiseAbs().maxCoeff(), 1e-8 * scale);
  ASSERT_EQ(fitted.total_sobol.size(), 1u);
}

TEST(RegressionGpc, DesignIsTheGermsQuantilesOfTheMonteCarloPlan) {
  const Scenario scenario = testing::shipped_scenario("cstr_paper.toml");
  RunOptions o = regression(50, 1);
  o.gpc.design = Sampling::LatinHypercube;
  const Eigen::MatrixXd xi = regression_design(scenario, o);
  ASSERT_EQ(xi.rows(), 2);
  ASSERT_EQ(xi.cols(), 50);
  // Latin hypercube: exactly one point in each of the 50 strata of each germ.
  for (int i = 0; i < 2; ++i) {
    std::vector<int> strata;
    for (int j = 0; j < 50; ++j) strata.push_back(static_cast<int>(50 * 0.5 * std::erfc(-xi(i, j) / std::sqrt(2.0))));
    std::sort(strata.begin(), strata.end());
    for (int j = 0; j < 50; ++j) EXPECT_EQ(strata[static_cast<std::size_t>(j)], j) << "germ " << i;
  }
}

TEST(RegressionGpc, SameBitsOnOneAndTwoThreads) {
  const Scenario scenario = testing::shipped_scenario("cstr_paper.toml");
  const Result one = run(scenario, regression(40, 1));
  const Result two = run(scenario, regression(40, 2));
  EXPECT_TRUE(one.mean.cwiseEqual(two.mean).all());
  EXPECT_TRUE(one.variance.cwiseEqual(two.variance).all());
  EXPECT_TRUE(one.mean_error.cwiseEqual(two.mean_error).all());
  EXPECT_TRUE(one.skewness.array().isNaN().cwiseEqual(two.skewness.array().isNaN()).all());
  ASSERT_TRUE(one.expansion && two.expansion);
  EXPECT_TRUE(one.expansion->coefficients().cwiseEqual(two.expansion->coefficients()).all());
}

TEST(RegressionGpc, AgreesWithAFineGaussGridWithinItsEstimatedError) {
  // The paper's CSTR: 150 closed loops against the 12 x 12 Gauss grid (144),
  // whose own error is far smaller than the regression's.
  const Scenario scenario = testing::shipped_scenario("cstr_paper.toml");
  RunOptions fine;
  fine.gpc.points = {12};
  fine.gpc.order = 11;
  const Result reference = run(scenario, fine);
  const Result fitted = run(scenario, regression(150, 2));
  int uncovered = 0;
  for (int q = 0; q < fitted.quantity_count(); ++q) {
    for (int k = 0; k < fitted.instant_count(); ++k) {
      const double gap = std::abs(fitted.mean(q, k) - reference.mean(q, k));
      uncovered += gap > fitted.mean_error(q, k) + reference.mean_error(q, k);
    }
  }
  EXPECT_LE(uncovered, fitted.quantity_count() * fitted.instant_count() / 50) << "of "
                                                                              << fitted.quantity_count() * fitted.instant_count();
}

TEST(ControlVariateMc, ConsistentWithPlainMonteCarloAndMoreAccurate) {
  const Scenario scenario = testing::shipped_scenario("cstr_paper.toml");
  RunOptions o;
  o.method = Method::MonteCarlo;
  o.mc.samples = 200;
  o.mc.seed = 3;
  o.threads = 2;
  const Result plain = run(scenario, o);
  o.mc.control_variate = true;
  RunSummary summary;
  const Result cv = run(scenario, o, &summary);
  // Both estimate the same moments from the same samples.
  for (int q = 0; q < plain.quantity_count(); ++q) {
    for (int k = 0; k < plain.instant_count(); ++k) {
      EXPECT_LE(std::abs(cv.mean(q, k) - plain.mean(q, k)), 4.0 * plain.mean_standard_error(q, k) + 1e-12)
          << cv.quantities[q] << " at " << k;
    }
  }
  EXPECT_GT(summary.mean_variance_reduction, 10.0);
  EXPECT_GT(summary.variance_variance_reduction, 10.0);
  EXPECT_TRUE(cv.samples.empty());  // not asked to keep them
  o.threads = 1;
  const Result cv_one_thread = run(scenario, o);
  EXPECT_TRUE(cv.mean.cwiseEqual(cv_one_thread.mean).all());
  EXPECT_TRUE(cv.variance_standard_error.cwiseEqual(cv_one_thread.variance_standard_error).all());
}

TEST(AutomaticGpc, ATensorGridWhileItFitsTheBudgetElseTheSplitAtKinksOrRegression) {
  RunOptions o;
  o.gpc.algorithm = GpcAlgorithm::Automatic;
  o.gpc.max_runs = 500;
  std::string why;
  const RunOptions two = resolve_algorithm(o, 2, &why);
  EXPECT_EQ(two.gpc.algorithm, GpcAlgorithm::Grid);
  EXPECT_EQ(two.gpc.points, std::vector<int>{12});
  EXPECT_EQ(two.gpc.order, 11);
  EXPECT_NE(why.find("tensor"), std::string::npos);
  const RunOptions three = resolve_algorithm(o, 3);
  EXPECT_EQ(three.gpc.points, std::vector<int>{7});  // 7^3 = 343 <= 500 < 8^3
  const RunOptions eight = resolve_algorithm(o, 8, &why);
  EXPECT_EQ(eight.gpc.algorithm, GpcAlgorithm::KinkSplit);
  EXPECT_EQ(eight.gpc.max_runs, 500);
  EXPECT_NE(why.find("axial pilot of 17"), std::string::npos) << why;
  // A budget below the axial pilot and one slab: the regression.
  o.gpc.max_runs = 36;
  EXPECT_EQ(resolve_algorithm(o, 8).gpc.algorithm, GpcAlgorithm::Regression);
  // A budget too small for the algorithm it chooses is refused before the
  // study, as that algorithm's.
  o.gpc.max_runs = 9;
  const std::vector<SettingProblem> small = validate(o, 8);
  ASSERT_EQ(small.size(), 1u);
  EXPECT_EQ(small[0].key, "study.gpc.max_runs");
  EXPECT_NE(small[0].message.find("at least 10 closed loops for a sparse regression"), std::string::npos);
  o.gpc.max_runs = 10;
  EXPECT_TRUE(validate(o, 8).empty());
  o.gpc.max_runs = 500;
  o.method = Method::MonteCarlo;
  EXPECT_EQ(resolve_algorithm(o, 8).gpc.algorithm, GpcAlgorithm::Automatic);  // not a gPC study: untouched

  const Scenario scenario = testing::shifted_linear_study();
  o.method = Method::Gpc;
  o.gpc.max_runs = 30;
  RunSummary summary;
  run(scenario, o, &summary);
  EXPECT_EQ(summary.algorithm, "grid");
  EXPECT_EQ(summary.samples, 12);  // one parameter: 12 points
  EXPECT_NE(summary.algorithm_reason.find("12 points"), std::string::npos);
}

}  // namespace
}  // namespace hps::uq
