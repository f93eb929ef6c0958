#pragma once

// Weighted Leja sequences: nested one-dimensional rules for any germ.
//
// x_0 is the germ's mean (the node of the 1-point Gauss rule) and
//   x_n = argmax_x  √ρ(x) Π_{j<n} |x − x_j|
// over the germ's support, ρ its density (Narayan & Jakeman 2014, "Adaptive
// Leja sparse grid constructions for stochastic collocation"). The √ρ weight
// keeps the points of unbounded germs (Hermite, Laguerre) where the measure
// lives. Bounded germs (Legendre, Jacobi) get the extra factor (1 − x²)^{1/4}
// (the √ of the Chebyshev weight of the second kind): it keeps the points
// off the ends ±1, where plain Leja puts its second and third points, and
// where a distribution of unbounded support mapped through a bounded germ
// (the paper's Weibull through U[−1, 1]) has an infinite parameter — no
// closed loop can run there. The rule's weights are those of the germ's own
// measure whatever the points. The greedy construction makes the rule of n points the first n
// points of the rule of n + 1: every closed loop already run stays a node.
// One point per level is what a dimension-adaptive sparse grid wants: each
// new multi-index adds exactly one node.
//
// The weights are interpolatory (the integral of the Lagrange basis): the
// n-point rule integrates every polynomial of degree ≤ n − 1 exactly, half
// the degree of a Gauss rule of the same size — the price of nestedness.

#include <vector>

#include "hps/chaos/germ.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {

// Beyond this the search interval of the unbounded germs would be too short.
inline constexpr int leja_max_points = 100;

// The first `points` (1 ≤ points ≤ leja_max_points) Leja points of the germ, in sequence order.
// Deterministic: a fixed candidate lattice, then Brent's method between the
// candidate's neighbours.
std::vector<double> leja_points(const Germ& germ, int points);

// The n-point Leja rule: nodes in sequence order (NOT ascending, unlike the
// Gauss rules, so that node i is the same point for every n > i), weights
// the interpolatory ones E[ℓ_i(ξ)] (sum 1; exact to degree n − 1).
QuadratureRule leja_rule(const Germ& germ, int points);

// E[ℓ_i(ξ)] for the Lagrange polynomials of distinct nodes x (any nodes):
// the interpolatory weights, in the nodes' order.
Eigen::VectorXd interpolatory_weights(const Germ& germ, const std::vector<double>& x);

}  // namespace hps::chaos
