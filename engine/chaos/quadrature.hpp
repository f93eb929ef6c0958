#pragma once

// One-dimensional Gauss rules for a germ's probability measure.

#include <Eigen/Core>

#include "hps/chaos/germ.hpp"

namespace hps::chaos {

// Nodes in ascending order; weights positive and summing to 1 (the measure is
// a probability), so Σ_i w_i f(x_i) ≈ E[f(ξ)].
struct QuadratureRule {
  Eigen::VectorXd nodes;
  Eigen::VectorXd weights;
};

// The n-point Gauss rule (exact for polynomials of degree ≤ 2n - 1), by
// Golub–Welsch: nodes are the eigenvalues of the n × n Jacobi matrix of the
// germ's recurrence (Eigen's SelfAdjointEigenSolver), each polished by one
// Newton step on Φ_n. The weights are the Christoffel numbers
// 1 / Σ_{k<n} Φ_k(x_i)² at those nodes — mathematically the same as
// Golub–Welsch's squared first eigenvector components, but with full
// relative accuracy where weights are tiny (outer Hermite and Laguerre
// nodes), which keeps Σ w_i Φ_j(x_i) Φ_k(x_i) = δ_jk to rounding at high n.
// For symmetric measures (Hermite, Legendre, Jacobi with α = β) the rule is
// made exactly symmetric, with the middle node exactly 0 for odd n, so that
// sparse grids can merge the shared origin by exact comparison.
// A rule whose weights are not all finite and positive (at a few hundred
// points the outer Christoffel numbers of the Hermite and Laguerre germs
// under- or overflow) is a std::domain_error, never a grid. Studies use at
// most kMaxGaussRulePoints per parameter, where every germ's rule is accurate.
inline constexpr int kMaxGaussRulePoints = 100;
QuadratureRule gauss_rule(const Germ& germ, int points);

}  // namespace hps::chaos
