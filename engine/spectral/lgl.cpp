#include "hps/spectral/lgl.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hps::spectral {
namespace {

// Legendre polynomials P_{n-1}(x) and P_n(x) by the three-term recurrence.
void legendre_pair(int n, double x, double& p_prev, double& p_n) {
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  p_prev = p0;
  p_n = p1;
}

}  // namespace

LglRule lgl_rule(int points) {
  if (points < 2) {
    throw std::invalid_argument("lgl_rule: need at least 2 points, got " + std::to_string(points));
  }
  const int degree = points - 1;
  LglRule rule;
  rule.nodes.resize(points);
  rule.weights.resize(points);
  // Newton iteration on (1 - x²) P'_N(x) written through the recurrence identity
  // x P_N - P_{N-1} = ... (the classic Gauss–Lobatto update), started at the
  // Chebyshev–Gauss–Lobatto points, which lie close to the LGL points.
  for (int i = 0; i < points; ++i) {
    double x = -std::cos(std::numbers::pi * i / degree);
    double p_prev = 0.0, p_n = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      legendre_pair(degree, x, p_prev, p_n);
      const double step = (x * p_n - p_prev) / (points * p_n);
      x -= step;
      if (std::abs(step) <= 1e-16) break;
    }
    legendre_pair(degree, x, p_prev, p_n);
    rule.nodes(i) = x;
    rule.weights(i) = 2.0 / (degree * points * p_n * p_n);
  }
  // Symmetrize: the rule is exactly symmetric, so make the computed one so too.
  for (int i = 0; i < points / 2; ++i) {
    const int j = points - 1 - i;
    const double x = 0.5 * (rule.nodes(j) - rule.nodes(i));
    const double w = 0.5 * (rule.weights(i) + rule.weights(j));
    rule.nodes(i) = -x;
    rule.nodes(j) = x;
    rule.weights(i) = rule.weights(j) = w;
  }
  if (points % 2 == 1) rule.nodes(points / 2) = 0.0;
  rule.nodes(0) = -1.0;
  rule.nodes(points - 1) = 1.0;
  return rule;
}

Eigen::MatrixXd lgl_differentiation_matrix(const Eigen::VectorXd& lgl_nodes) {
  const int points = static_cast<int>(lgl_nodes.size());
  if (points < 2) {
    throw std::invalid_argument("lgl_differentiation_matrix: need at least 2 nodes");
  }
  const int degree = points - 1;
  Eigen::VectorXd p(points);
  for (int i = 0; i < points; ++i) {
    double p_prev = 0.0;
    legendre_pair(degree, lgl_nodes(i), p_prev, p(i));
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(points, points);
  for (int k = 0; k < points; ++k) {
    for (int j = 0; j < points; ++j) {
      if (j != k) d(k, j) = p(k) / (p(j) * (lgl_nodes(k) - lgl_nodes(j)));
    }
    d(k, k) = -d.row(k).sum();
  }
  return d;
}

}  // namespace hps::spectral
