#include "hps/chaos/truncated_normal_rule.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {
namespace {

constexpr double cut = 12.0;        // the density is below 1e-31 beyond
constexpr int discrete_points = 200;

// Q(x) = P(ξ > x), accurate in the upper tail.
double upper_tail(double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); }

}  // namespace

double standard_normal_mass(double lower, double upper) {
  // Above the origin subtract upper tails, below it lower tails (Φ(x) = Q(−x)):
  // each difference is then of two small numbers and keeps its digits.
  if (lower >= 0) return upper_tail(lower) - upper_tail(upper);
  if (upper <= 0) return upper_tail(-upper) - upper_tail(-lower);
  return 1.0 - upper_tail(-lower) - upper_tail(upper);
}

TruncatedNormalRule truncated_normal_rule(double lower, double upper, int points) {
  detail::require(points >= 1 && points <= 30, "truncated_normal_rule", "points", "in [1, 30]", points);
  detail::require(!std::isnan(lower) && !std::isnan(upper) && lower < upper, "truncated_normal_rule",
                  "lower, upper", "an interval with lower < upper", detail::format_pair(lower, upper));
  TruncatedNormalRule out;
  out.mass = standard_normal_mass(lower, upper);
  const double lo = std::max(lower, -cut), hi = std::min(upper, cut);
  detail::require(out.mass > 1e-300 && lo < hi, "truncated_normal_rule", "lower, upper",
                  "an interval carrying probability mass", detail::format_pair(lower, upper));

  // The discretized measure: Gauss–Legendre nodes of [lo, hi], weights times the density.
  // Built once: a 200-point Golub–Welsch is most of the cost of a small rule.
  static const QuadratureRule legendre = gauss_rule(Germ::legendre(), discrete_points);
  const Eigen::ArrayXd x = lo + (hi - lo) * 0.5 * (legendre.nodes.array() + 1.0);
  Eigen::ArrayXd w = legendre.weights.array() * (-0.5 * x.square()).exp();
  w /= w.sum();

  // Stieltjes: the monic polynomials' recurrence from discrete inner products.
  out.recurrence.a.resize(points);
  out.recurrence.b.resize(points);
  Eigen::ArrayXd previous = Eigen::ArrayXd::Zero(x.size()), current = Eigen::ArrayXd::Ones(x.size());
  double previous_norm = 1.0;
  for (int k = 0; k < points; ++k) {
    const double norm = (w * current.square()).sum();
    out.recurrence.a(k) = (w * x * current.square()).sum() / norm;
    out.recurrence.b(k) = k == 0 ? 1.0 : norm / previous_norm;
    const Eigen::ArrayXd next = (x - out.recurrence.a(k)) * current - out.recurrence.b(k) * previous;
    previous = current;
    current = next;
    previous_norm = norm;
  }

  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(points, points);
  for (int k = 0; k < points; ++k) {
    jacobi(k, k) = out.recurrence.a(k);
    if (k + 1 < points) jacobi(k, k + 1) = jacobi(k + 1, k) = std::sqrt(out.recurrence.b(k + 1));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) throw std::runtime_error("truncated_normal_rule: eigenvalues did not converge");
  out.rule.nodes = solver.eigenvalues();
  out.rule.weights.resize(points);
  Eigen::VectorXd phi(points);
  for (int i = 0; i < points; ++i) {
    // Christoffel numbers, as gauss_rule: accurate where weights are tiny.
    orthonormal_values(out.recurrence, out.rule.nodes(i), points - 1, phi);
    out.rule.weights(i) = 1.0 / phi.squaredNorm();
  }
  out.rule.weights /= out.rule.weights.sum();
  return out;
}

void orthonormal_values(const RecurrenceCoefficients& r, double x, int max_degree, Eigen::Ref<Eigen::VectorXd> out) {
  out(0) = 1.0;
  double previous = 0.0, sqrt_b = 0.0;
  for (int k = 0; k < max_degree; ++k) {
    const double sqrt_b_next = std::sqrt(r.b(k + 1));
    const double next = ((x - r.a(k)) * out(k) - sqrt_b * previous) / sqrt_b_next;
    previous = out(k);
    out(k + 1) = next;
    sqrt_b = sqrt_b_next;
  }
}

}  // namespace hps::chaos
