// The multi-element grid of a normal germ cut along one direction
// (engine/chaos/element_grid.hpp) and its truncated-normal Gauss rules
// (engine/chaos/truncated_normal_rule.hpp), against closed forms: moments of
// truncated normals, and the mean and variance of kinked functions
// max(0, ξ_1 + 0.5 ξ_2 − c), which a Gauss tensor grid gets only
// algebraically and the grid cut at the kink gets to rounding.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "hps/chaos/element_grid.hpp"
#include "hps/chaos/grid.hpp"
#include "hps/chaos/truncated_normal_rule.hpp"

namespace hps::chaos {
namespace {

double density(double x) { return std::isfinite(x) ? std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi) : 0.0; }
double upper_tail(double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); }

// E[ξ^k | a ≤ ξ ≤ b] by the recursion M_k = (k − 1) M_{k−2} + (a^{k−1} φ(a) − b^{k−1} φ(b)) / Z
// (integration by parts of x^{k−1} · x φ(x)), independent of the rule's recurrence.
double truncated_moment(double a, double b, int k) {
  const double z = standard_normal_mass(a, b);
  const auto term = [](double x, int p) { return std::isfinite(x) ? std::pow(x, p) * density(x) : 0.0; };
  double m_prev = 1.0, m = (density(a) - density(b)) / z;  // M_0, M_1
  if (k == 0) return 1.0;
  for (int j = 2; j <= k; ++j) {
    const double next = (j - 1) * m_prev + (term(a, j - 1) - term(b, j - 1)) / z;
    m_prev = m;
    m = next;
  }
  return m;
}

TEST(TruncatedNormalRule, IntegratesDegreeTwoNMinusOneExactly) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{-inf, -0.7}, {-0.3, 1.1}, {2.5, inf}, {-inf, inf}}) {
    for (const int n : {1, 2, 4, 7}) {
      const TruncatedNormalRule r = truncated_normal_rule(a, b, n);
      EXPECT_NEAR(r.rule.weights.sum(), 1.0, 1e-14);
      EXPECT_TRUE((r.rule.nodes.array() >= a).all() && (r.rule.nodes.array() <= b).all());
      for (int k = 0; k <= 2 * n - 1; ++k) {
        const double q = (r.rule.weights.array() * r.rule.nodes.array().pow(k)).sum();
        EXPECT_NEAR(q, truncated_moment(a, b, k), 1e-11 * std::max(1.0, std::abs(truncated_moment(a, b, k))))
            << "[" << a << ", " << b << "] n = " << n << " degree " << k;
      }
    }
  }
  EXPECT_NEAR(truncated_normal_rule(-inf, 0.0, 3).mass, 0.5, 1e-16);
  EXPECT_NEAR(standard_normal_mass(8.0, 9.0), upper_tail(8.0) - upper_tail(9.0), 1e-30);
}

TEST(TruncatedNormalRule, RejectsBadInput) {
  EXPECT_THROW(truncated_normal_rule(1.0, 1.0, 3), std::invalid_argument);
  EXPECT_THROW(truncated_normal_rule(0.0, 1.0, 0), std::invalid_argument);
  EXPECT_THROW(truncated_normal_rule(40.0, 50.0, 3), std::invalid_argument);  // no mass
}

// s = ξ_1 + 0.5 ξ_2 ~ N(0, 1.25); E[max(0, s − c)] = σ φ(c/σ) − c Q(c/σ),
// E[max(0, s − c)²] = (σ² + c²) Q(c/σ) − c σ φ(c/σ).
struct Kink {
  double c;
  double sigma = std::sqrt(1.25);
  double f(const Eigen::VectorXd& x) const { return std::max(0.0, x(0) + 0.5 * x(1) - c); }
  double mean() const { return sigma * density(c / sigma) - c * upper_tail(c / sigma); }
  double variance() const {
    const double second = (sigma * sigma + c * c) * upper_tail(c / sigma) - c * sigma * density(c / sigma);
    return second - mean() * mean();
  }
};

std::pair<double, double> moments(const Grid& g, const Kink& k, Eigen::MatrixXd* values = nullptr) {
  Eigen::MatrixXd y(1, g.size());
  for (int j = 0; j < g.size(); ++j) y(0, j) = k.f(g.nodes.col(j));
  const double mean = (y * g.weights)(0);
  const double variance = ((y.array() - mean).square().matrix() * g.weights)(0);
  if (values) *values = y;
  return {mean, variance};
}

TEST(ElementGrid, CutAtTheKinkIsExactWhereTheTensorGridIsNot) {
  const Eigen::Vector2d direction(1.0, 0.5);
  for (const double c : {0.0, 0.6, -1.3}) {
    const Kink kink{c};
    // n·ξ = s/σ: the kink at n·ξ = c/σ.
    const ElementGrid split = element_grid(direction, {c / kink.sigma}, {2, 2}, 2);
    ASSERT_EQ(split.grid.size(), 8);
    EXPECT_NEAR(split.grid.weights.sum(), 1.0, 1e-14);
    const auto [mean, variance] = moments(split.grid, kink);
    EXPECT_NEAR(mean, kink.mean(), 1e-13) << c;
    EXPECT_NEAR(variance, kink.variance(), 1e-13) << c;
    // A Gauss–Hermite tensor grid of 10 × 10 nodes is still off by far more.
    const auto [tensor_mean, tensor_variance] = moments(tensor_grid({Germ::hermite(), Germ::hermite()}, {10, 10}), kink);
    EXPECT_GT(std::abs(tensor_mean - kink.mean()) + std::abs(tensor_variance - kink.variance()), 1e-5) << c;
  }
}

TEST(ElementGrid, ErrorEstimateCoversAMisplacedCutAndVanishesOnAnExactOne) {
  const Kink kink{0.4};
  const Eigen::Vector2d direction(1.0, 0.5);
  Eigen::MatrixXd values;
  // Exact cut: the slabs hold linear functions (and (y − μ)² quadratic ones,
  // below the upper half of 6 points); the estimate is rounding.
  const ElementGrid exact = element_grid(direction, {0.4 / kink.sigma}, {6, 6}, 3);
  auto [mean, variance] = moments(exact.grid, kink, &values);
  MomentErrors e = element_moment_errors(exact, values, Eigen::VectorXd::Constant(1, mean));
  EXPECT_LT(e.mean(0), 1e-12);
  EXPECT_LT(e.variance(0), 1e-12);
  // A cut 0.3 off (a pilot's imperfect fit): the kink is inside a slab, and
  // the estimate must cover the true error.
  for (const int along : {4, 6, 10}) {
    const ElementGrid off = element_grid(direction, {0.4 / kink.sigma + 0.3}, {along, along}, 3);
    std::tie(mean, variance) = moments(off.grid, kink, &values);
    e = element_moment_errors(off, values, Eigen::VectorXd::Constant(1, mean));
    EXPECT_GE(e.mean(0), std::abs(mean - kink.mean())) << along;
    EXPECT_GE(e.variance(0), std::abs(variance - kink.variance())) << along;
    EXPECT_LT(e.mean(0), 100 * std::abs(mean - kink.mean()) + 1e-12) << along;  // an estimate, not a blanket
  }
}

TEST(ElementGrid, RotationKeepsTheStandardNormal) {
  // Σ w ξ ξᵀ = I and Σ w ξ = 0 for any direction and cuts.
  const ElementGrid g = element_grid(Eigen::Vector3d(0.3, -2.0, 1.0), {-1.0, 0.2, 1.5}, {2, 3, 3, 2}, 3);
  EXPECT_NEAR((g.grid.nodes * g.grid.weights).norm(), 0.0, 1e-13);
  const Eigen::MatrixXd second = g.grid.nodes * g.grid.weights.asDiagonal() * g.grid.nodes.transpose();
  EXPECT_NEAR((second - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((g.rotation.col(0) - Eigen::Vector3d(0.3, -2.0, 1.0).normalized()).norm(), 0.0, 1e-15);
  EXPECT_EQ(g.grid.size(), 10 * 9);
}

TEST(ElementGrid, RejectsBadInput) {
  EXPECT_THROW(element_grid(Eigen::Vector2d(0, 0), {}, {3}, 2), std::invalid_argument);
  EXPECT_THROW(element_grid(Eigen::Vector2d(1, 0), {0.5, 0.1}, {3, 3, 3}, 2), std::invalid_argument);
  EXPECT_THROW(element_grid(Eigen::Vector2d(1, 0), {0.5}, {3}, 2), std::invalid_argument);
  EXPECT_THROW(element_grid(Eigen::Vector2d(1, 0), {}, {3}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
