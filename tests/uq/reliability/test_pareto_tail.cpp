#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "hps/uq/reliability/importance_sampling.hpp"
#include "hps/uq/reliability/pareto_tail.hpp"

// The tail diagnostic against samples of known shape, and on importance
// sampling with a biasing density that is right and one that is not.

namespace {

namespace rel = hps::uq::reliability;

// 1 + a generalized Pareto variate of shape k and scale 1, by its quantile.
std::vector<double> generalized_pareto(double k, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) {
    const double u = 1.0 - uniform(rng);  // (0, 1]
    v = 1.0 + (k == 0.0 ? -std::log(u) : (std::pow(u, -k) - 1.0) / k);
  }
  return x;
}

TEST(ParetoTail, RecoversTheShapeOfGeneralizedParetoSamples) {
  for (const double k : {0.0, 0.3, 0.6, 0.9}) {
    double sum = 0.0;
    const int repetitions = 20;
    for (int r = 0; r < repetitions; ++r) {
      sum += rel::pareto_tail_shape(generalized_pareto(k, 5000, 100 + static_cast<std::uint64_t>(r)));
    }
    // 212 tail values each: one estimate's spread is ≈ (1 + k)/√212 ≤ 0.13,
    // the mean of 20 ≈ 0.03; the shrinkage towards 0.5 moves it by ≤ 0.02.
    EXPECT_NEAR(sum / repetitions, k, 0.1) << "k = " << k;
  }
}

TEST(ParetoTail, NeedsTwentyFivePositiveValues) {
  EXPECT_TRUE(std::isnan(rel::pareto_tail_shape(std::vector<double>(24, 1.0))));
  EXPECT_TRUE(std::isnan(rel::pareto_tail_shape(std::vector<double>(100, 2.0))));  // a tail of equal values
  EXPECT_FALSE(std::isnan(rel::pareto_tail_shape(generalized_pareto(0.5, 25, 1))));
  EXPECT_THROW(rel::pareto_tail_shape({1.0, 0.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(rel::pareto_tail_shape({1.0, NAN, 2.0}), std::invalid_argument);
}

// g = ξ1 + ξ2 − β√2, P = Φ(−β) = 1e-3.
rel::FunctionLimitState plane() {
  return rel::FunctionLimitState(2, [](const Eigen::Ref<const Eigen::VectorXd>& z) {
    return z(0) + z(1) - 3.090232306167813 * std::sqrt(2.0);
  });
}

// A density at the design point has light-tailed weights; one moved along
// the limit surface, far from where most of the event's probability lies,
// has weights whose few largest dominate: the diagnostic tells them apart,
// and the second's own CoV understates the spread of its estimates.
TEST(ImportanceSampling, ParetoShapeFlagsADensityAwayFromTheDesignPoint) {
  const double beta = 3.090232306167813;
  const rel::BiasingDensity good(Eigen::Vector2d(beta / std::sqrt(2.0), beta / std::sqrt(2.0)),
                                 Eigen::Matrix2d::Identity());
  const rel::BiasingDensity moved(Eigen::Vector2d(beta / std::sqrt(2.0) + 2.0, beta / std::sqrt(2.0) - 2.0),
                                  Eigen::Matrix2d::Identity());
  auto g = plane();
  const int repetitions = 40;
  double good_k = 0.0, moved_k = 0.0, moved_reported = 0.0, sum = 0.0, sum2 = 0.0;
  for (int r = 0; r < repetitions; ++r) {
    rel::ImportanceOptions o;
    o.runs = 1000;
    o.seed = 40 + static_cast<std::uint64_t>(r);
    good_k += rel::estimate_importance(g, good, o).pareto_k / repetitions;
    const rel::RiskEstimate e = rel::estimate_importance(g, moved, o);
    moved_k += e.pareto_k / repetitions;
    moved_reported += e.cov / repetitions;
    sum += e.probability;
    sum2 += e.probability * e.probability;
  }
  const double mean = sum / repetitions;
  const double observed_cov = std::sqrt(std::max(0.0, sum2 / repetitions - mean * mean)) / mean;
  EXPECT_LT(good_k, 0.5);
  EXPECT_GE(moved_k, rel::kUnreliableParetoShape);
  EXPECT_GT(observed_cov, 1.5 * moved_reported) << "observed " << observed_cov << " reported " << moved_reported;
}

}  // namespace
