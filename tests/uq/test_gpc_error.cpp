// The gPC error estimate as a study carries it: the solver's resolution added
// to it, the largest relative error reported, and its coverage of a Monte
// Carlo's gap in compare_moments.

#include <gtest/gtest.h>

#include <cmath>

#include "hps/uq/analysis/gpc_error_summary.hpp"
#include "hps/uq/analysis/moment_comparison.hpp"
#include "hps/uq/study/result.hpp"

namespace hps::uq {
namespace {

// Two quantities, three instants, hand-made moments and estimates.
Result gpc_result() {
  Result r;
  r.method = Method::Gpc;
  r.quantities = {"a", "b"};
  r.times = Eigen::Vector3d(0.0, 0.5, 1.0);
  r.mean = Eigen::MatrixXd::Zero(2, 3);
  r.variance = (Eigen::MatrixXd(2, 3) << 1.0, 4.0, 1.0, 0.01, 0.01, 0.01).finished();
  r.mean_error = (Eigen::MatrixXd(2, 3) << 0.1, 0.2, 0.1, 0.0, 0.05, 0.0).finished();
  r.variance_error = (Eigen::MatrixXd(2, 3) << 0.1, 0.1, 0.1, 0.0, 0.0, 0.0).finished();
  return r;
}

TEST(GpcError, ResolutionWidensTheEstimate) {
  Result r = gpc_result();
  r.resolution = Eigen::Vector2d(0.01, 0.0);
  r.include_resolution_in_errors();
  EXPECT_DOUBLE_EQ(r.mean_error(0, 1), 0.21);
  // 2 σ r + r² with σ = 2.
  EXPECT_DOUBLE_EQ(r.variance_error(0, 1), 0.1 + 2 * 2 * 0.01 + 1e-4);
  EXPECT_DOUBLE_EQ(r.mean_error(1, 1), 0.05);
}

TEST(GpcError, LargestIsRelativeToTheQuantitysLargestSpread) {
  // a: 0.2 / max σ 2 = 0.1; b: 0.05 / 0.1 = 0.5, at t = 0.5.
  const auto s = largest_estimated_errors(gpc_result());
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->mean.quantity, "b");
  EXPECT_DOUBLE_EQ(s->mean.relative, 0.5);
  EXPECT_DOUBLE_EQ(s->mean.time, 0.5);
  EXPECT_EQ(s->variance.quantity, "a");
  EXPECT_DOUBLE_EQ(s->variance.relative, 0.1 / 4.0);
  EXPECT_NE(estimated_error_line(gpc_result()).find("b mean 0.05 at t = 0.5"), std::string::npos);
  Result mc = gpc_result();
  mc.mean_error.resize(0, 0);
  EXPECT_FALSE(largest_estimated_errors(mc).has_value());
  EXPECT_EQ(estimated_error_line(mc), "");
}

TEST(GpcError, CompareCountsTheInstantsTheEstimateDoesNotCover) {
  const Result g = gpc_result();
  Result m = gpc_result();
  m.method = Method::MonteCarlo;
  m.mean_error.resize(0, 0);
  m.variance_error.resize(0, 0);
  m.mean_standard_error = Eigen::MatrixXd::Constant(2, 3, 0.01);
  m.variance_standard_error = Eigen::MatrixXd::Constant(2, 3, 0.01);
  // a's mean gap 0.3 at t = 0.5 against 0.2 + 3 · 0.01: not covered there;
  // b's gap 0.05 against 0.05 + 0.03: covered.
  m.mean(0, 1) = 0.3;
  m.mean(1, 1) = 0.05;
  const std::vector<QuantityGap> gaps = compare_moments(g, m);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_EQ(gaps[0].mean_uncovered_instants, 1);
  EXPECT_NEAR(gaps[0].mean_coverage, (0.3 - 0.03) / 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(gaps[0].mean_coverage_time, 0.5);
  EXPECT_DOUBLE_EQ(gaps[0].estimated_mean_error, 0.2);
  EXPECT_EQ(gaps[1].mean_uncovered_instants, 0);
  EXPECT_LE(gaps[1].mean_coverage, 1.0);
  EXPECT_EQ(gaps[0].variance_uncovered_instants, 0);
}

}  // namespace
}  // namespace hps::uq
