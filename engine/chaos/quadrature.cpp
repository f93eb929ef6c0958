#include "hps/chaos/quadrature.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/orthonormal_polynomials.hpp"

namespace hps::chaos {
namespace {

bool is_symmetric(const Germ& g) {
  return g.family == GermFamily::Hermite || g.family == GermFamily::Legendre ||
         (g.family == GermFamily::Jacobi && g.alpha == g.beta);
}

// One Newton step on Φ_n(x) = 0, with Φ_n and Φ_n' from the differentiated
// recurrence. The eigenvalues are accurate to ~eps·‖J‖ in absolute terms;
// the step brings them to the polynomial's own rounding level, which cuts
// the orthonormality defect Σ w_i Φ_j(x_i) Φ_k(x_i) - δ_jk by ~30× at n ≈ 30
// (most for Jacobi germs with singular endpoint weights).
double newton_polished(const Germ& germ, double x, int n) {
  double previous = 0, value = 1, d_previous = 0, d_value = 0, sqrt_b = 0;
  for (int k = 0; k < n; ++k) {
    const double sqrt_b_next = std::sqrt(recurrence_b(germ, k + 1));
    const double shift = x - recurrence_a(germ, k);
    const double next = (shift * value - sqrt_b * previous) / sqrt_b_next;
    const double d_next = (value + shift * d_value - sqrt_b * d_previous) / sqrt_b_next;
    previous = value;
    value = next;
    d_previous = d_value;
    d_value = d_next;
    sqrt_b = sqrt_b_next;
  }
  return x - value / d_value;
}

}  // namespace

QuadratureRule gauss_rule(const Germ& germ, int points) {
  validate(germ);
  detail::require(points >= 1, "gauss_rule", "points", ">= 1", points);
  const int n = points;
  const RecurrenceCoefficients rc = recurrence_coefficients(germ, n);

  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    jacobi(k, k) = rc.a[k];
    if (k + 1 < n) jacobi(k, k + 1) = jacobi(k + 1, k) = std::sqrt(rc.b[k + 1]);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("gauss_rule: eigenvalue iteration did not converge");

  QuadratureRule rule{solver.eigenvalues(), Eigen::VectorXd(n)};  // ascending
  for (int i = 0; i < n; ++i) rule.nodes[i] = newton_polished(germ, rule.nodes[i], n);
  if (is_symmetric(germ)) {
    for (int i = 0; i < n / 2; ++i) {
      const double x = 0.5 * (rule.nodes[n - 1 - i] - rule.nodes[i]);
      rule.nodes[i] = -x;
      rule.nodes[n - 1 - i] = x;
    }
    if (n % 2 == 1) rule.nodes[n / 2] = 0.0;
  }

  Eigen::VectorXd phi(n);
  for (int i = 0; i < n; ++i) {
    orthonormal_values(germ, rule.nodes[i], n - 1, phi);
    rule.weights[i] = 1.0 / phi.squaredNorm();
  }
  if (is_symmetric(germ)) {
    for (int i = 0; i < n / 2; ++i)
      rule.weights[i] = rule.weights[n - 1 - i] = 0.5 * (rule.weights[i] + rule.weights[n - 1 - i]);
  }
  // The Christoffel numbers sum to 1 only to rounding; make it exact so that
  // a constant integrates to itself.
  rule.weights /= rule.weights.sum();
  for (int i = 0; i < n; ++i) {
    if (!(std::isfinite(rule.weights[i]) && rule.weights[i] > 0.0 && std::isfinite(rule.nodes[i]))) {
      throw std::domain_error("gauss_rule: the " + std::to_string(n) + "-point rule has a weight of " +
                              std::to_string(rule.weights[i]) + " at node " + std::to_string(rule.nodes[i]) +
                              ": too many points for double precision");
    }
  }
  return rule;
}

}  // namespace hps::chaos
