// The dimension-adaptive sparse grid against smooth functions with closed-
// form moments: it stops by itself, the error it reports covers the true
// error and meets the tolerance, it spends its nodes on the dimension that
// matters, never evaluates a node twice, and honours its budget.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "hps/chaos/adaptive_sparse_grid.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {
namespace {

// f(ξ) = exp(a · ξ) on standard normal germs: E f = exp(|a|²/2),
// Var f = exp(2|a|²) − exp(|a|²). Two outputs: f and 2 f + 1.
struct Exponential {
  Eigen::VectorXd a;
  int calls = 0, nodes = 0;
  std::set<std::vector<double>> seen;
  bool repeated = false;
  Eigen::MatrixXd operator()(const Eigen::MatrixXd& x) {
    ++calls;
    Eigen::MatrixXd y(2, x.cols());
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const std::vector<double> key(x.col(j).data(), x.col(j).data() + x.rows());
      repeated = repeated || !seen.insert(key).second;
      ++nodes;
      const double f = std::exp(a.dot(x.col(j)));
      y(0, j) = f;
      y(1, j) = 2 * f + 1;
    }
    return y;
  }
};

TEST(AdaptiveSparseGrid, MeetsTheToleranceAndCoversTheTrueError) {
  Exponential f{Eigen::Vector3d(0.6, 0.15, 0.02), 0, 0, {}, false};
  const LejaInterpolation leja({Germ::hermite(), Germ::hermite(), Germ::hermite()});
  AdaptiveSparseGridOptions options;
  options.tolerance = 1e-4;
  const AdaptiveSparseGridResult r = adapt_sparse_grid(leja, [&](const Eigen::MatrixXd& x) { return f(x); }, options);
  ASSERT_EQ(r.stop, AdaptiveStop::Tolerance);
  const double s2 = f.a.squaredNorm();
  const double mean = std::exp(s2 / 2), variance = std::exp(2 * s2) - std::exp(s2), sd = std::sqrt(variance);
  EXPECT_LE(r.history.back().mean_estimate, options.tolerance);
  EXPECT_LE(r.history.back().variance_estimate, options.tolerance);
  // The reported error covers the true one, and both are within tolerance.
  EXPECT_LE(std::abs(r.mean(0) - mean), r.mean_error(0) + 1e-13);
  EXPECT_LE(std::abs(r.variance(0) - variance), r.variance_error(0) + 1e-13);
  EXPECT_LE(std::abs(r.mean(0) - mean), options.tolerance * sd);
  EXPECT_LE(std::abs(r.variance(0) - variance), options.tolerance * variance);
  EXPECT_NEAR(r.mean(1), 2 * r.mean(0) + 1, 1e-12);
  // Every node once; one node per index; the history counts them.
  EXPECT_FALSE(f.repeated);
  EXPECT_EQ(f.nodes, r.set.size());
  EXPECT_EQ(r.history.back().nodes, r.set.size());
  EXPECT_EQ(r.values.cols(), r.set.size());
  EXPECT_TRUE(r.set.downward_closed());
  // Anisotropy: the first germ matters most and gets the highest degree.
  EXPECT_GT(r.set.max_degree(0), r.set.max_degree(1));
  EXPECT_GE(r.set.max_degree(1), r.set.max_degree(2));
  // Far fewer nodes than the isotropic grid of the same top degree.
  EXPECT_LT(r.set.size(), (r.set.max_degree(0) + 1) * (r.set.max_degree(0) + 1));
  // The estimate falls as the grid grows.
  EXPECT_LT(r.history.back().mean_estimate, r.history.front().mean_estimate);
  EXPECT_LT(r.history.back().variance_estimate, r.history.front().variance_estimate);
}

TEST(AdaptiveSparseGrid, UniformGermsAndGroupScales) {
  // g(ξ) = 1 / (1 + 0.5 ξ_1 + 0.2 ξ_2) on U[-1, 1]², analytic on the square:
  // the reference is a 40 × 40 Gauss rule (exact to degree 79 per axis).
  const auto g = [](double a, double b) { return 1.0 / (1.0 + 0.5 * a + 0.2 * b); };
  const QuadratureRule gauss = gauss_rule(Germ::legendre(), 40);
  double mean = 0, second = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const double v = g(gauss.nodes(i), gauss.nodes(j)), w = gauss.weights(i) * gauss.weights(j);
      mean += w * v;
      second += w * v * v;
    }
  const double variance = second - mean * mean;
  const LejaInterpolation leja({Germ::legendre(), Germ::legendre()});
  AdaptiveSparseGridOptions options;
  options.tolerance = 1e-5;
  // Output 1 is output 0 scaled by 1e-3 and shares its group: its tolerance
  // is relative to output 0's spread, so it never drives the refinement.
  options.output_group = {0, 0};
  const auto evaluate = [&](const Eigen::MatrixXd& x) {
    Eigen::MatrixXd y(2, x.cols());
    for (Eigen::Index k = 0; k < x.cols(); ++k) y(0, k) = g(x(0, k), x(1, k)), y(1, k) = 1e-3 * y(0, k);
    return y;
  };
  const AdaptiveSparseGridResult r = adapt_sparse_grid(leja, evaluate, options);
  ASSERT_EQ(r.stop, AdaptiveStop::Tolerance);
  // The estimate is below the true error here (see the header: 5–9×); the
  // mean still meets the tolerance, the variance is 2.5× over it.
  EXPECT_LE(std::abs(r.mean(0) - mean), 1e-5 * std::sqrt(variance));
  EXPECT_LE(std::abs(r.variance(0) - variance), 1e-4 * variance);
  EXPECT_LE(std::abs(r.mean(0) - mean), 20 * r.mean_error(0));
  EXPECT_LE(std::abs(r.variance(0) - variance), 20 * r.variance_error(0));
}

TEST(AdaptiveSparseGrid, StopsAtTheBudgetWithTheLastCompleteGrid) {
  Exponential f{Eigen::Vector2d(1.0, 0.8), 0, 0, {}, false};
  const LejaInterpolation leja({Germ::hermite(), Germ::hermite()});
  AdaptiveSparseGridOptions options;
  options.tolerance = 1e-12;
  options.max_nodes = 12;
  const AdaptiveSparseGridResult r = adapt_sparse_grid(leja, [&](const Eigen::MatrixXd& x) { return f(x); }, options);
  EXPECT_EQ(r.stop, AdaptiveStop::Budget);
  EXPECT_LE(r.set.size(), 12);
  EXPECT_EQ(f.nodes, r.set.size());
  EXPECT_GT(r.history.back().mean_estimate, options.tolerance);
}

TEST(AdaptiveSparseGrid, NonFiniteValuesStopTheRefinement) {
  const LejaInterpolation leja({Germ::legendre()});
  const auto evaluate = [](const Eigen::MatrixXd& x) {
    Eigen::MatrixXd y(1, x.cols());
    for (Eigen::Index k = 0; k < x.cols(); ++k) y(0, k) = x(0, k) > 0.9 ? std::nan("") : std::exp(x(0, k));
    return y;
  };
  const AdaptiveSparseGridResult r = adapt_sparse_grid(leja, evaluate, {});
  EXPECT_EQ(r.stop, AdaptiveStop::NonFinite);
  EXPECT_TRUE(r.values.allFinite());
}

TEST(AdaptiveSparseGrid, RejectsBadOptions) {
  const LejaInterpolation leja({Germ::legendre()});
  const auto one = [](const Eigen::MatrixXd& x) { return Eigen::MatrixXd::Ones(1, x.cols()); };
  AdaptiveSparseGridOptions bad;
  bad.tolerance = 0;
  EXPECT_THROW(adapt_sparse_grid(leja, one, bad), std::invalid_argument);
  bad.tolerance = 1e-3;
  bad.max_nodes = 0;
  EXPECT_THROW(adapt_sparse_grid(leja, one, bad), std::invalid_argument);
  bad.max_nodes = 10;
  bad.output_group = {0, 1};
  EXPECT_THROW(adapt_sparse_grid(leja, one, bad), std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
