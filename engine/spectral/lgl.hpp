#pragma once

#include <Eigen/Dense>

namespace hps::spectral {

// Legendre–Gauss–Lobatto rule on [-1, 1]: the N points are ±1 and the roots of
// P'_{N-1}; the rule integrates polynomials of degree ≤ 2N-3 exactly.
struct LglRule {
  Eigen::VectorXd nodes;    // ascending; nodes(0) = -1, nodes(N-1) = 1
  Eigen::VectorXd weights;  // sum to 2
};

// The N-point LGL rule, N ≥ 2 (throws std::invalid_argument otherwise).
// Accurate to ~1e-15 for N ≤ 64.
LglRule lgl_rule(int points);

// The LGL differentiation matrix (paper eq. 18): (D f)_k = Σ_j D_kj f(τ_j) is the
// derivative at τ_k of the degree N-1 interpolant of f. The diagonal is set by
// the negative-sum trick (rows of D annihilate constants exactly), which is
// more accurate than the closed-form corner entries ±N(N-1)/4 in floating point.
Eigen::MatrixXd lgl_differentiation_matrix(const Eigen::VectorXd& lgl_nodes);

}  // namespace hps::spectral
