#pragma once

// A multi-element grid of a standard normal germ ξ ~ N(0, I_d), cut along
// one direction n into slabs a_e ≤ n·ξ < a_{e+1}: where a closed loop's
// input leaves (or reaches) its bound at a θ-dependent step, its response
// has kinks along lines of constant n·ξ (engine/uq/methods/kink_detection.hpp).
// Inside a slab the response is smooth, so a Gauss rule converges there as
// it does on a smooth function. The rotation ξ = R η, with the first column
// of R equal to n, keeps N(0, I) (the reason it is limited to normal germs):
// η_1 ~ N(0, 1) is cut into the slabs, each with the Gauss rule of the
// truncated normal (truncated_normal_rule.hpp); the other η_i keep
// Gauss–Hermite rules. A slab's weights are its own rule's times its mass,
// so the weights of the whole grid sum to 1 and Σ β_j y_j is E[y].

#include <vector>

#include <Eigen/Core>

#include "hps/chaos/grid.hpp"
#include "hps/chaos/moment_error.hpp"
#include "hps/chaos/truncated_normal_rule.hpp"

namespace hps::chaos {

struct Element {
  double lower = 0, upper = 0;  // of η_1 = n·ξ
  TruncatedNormalRule along;    // the rule in η_1, its recurrence and mass
  int first_node = 0, nodes = 0;
};

struct ElementGrid {
  Grid grid;                 // nodes in ξ coordinates; slab after slab
  Eigen::MatrixXd rotation;  // R: ξ = R η, R(:, 0) = n
  std::vector<Element> elements;
  int across = 1;            // Gauss–Hermite points per other direction
};

// direction: d ≥ 1 entries, not all zero (normalized here); cuts: strictly
// increasing finite values of n·ξ; points_along: one count ≥ 1 per slab
// (cuts.size() + 1 of them); across ≥ 1 Gauss–Hermite points in each of
// the d − 1 other directions.
ElementGrid element_grid(const Eigen::VectorXd& direction, const std::vector<double>& cuts,
                         const std::vector<int>& points_along, int across);

// The error estimate of the grid's mean and variance, slab by slab: the rule
// of estimate_moment_errors (the energy of the upper half of the resolved
// discrete spectrum, capped at K times the top two degrees) on each slab's
// tensor rule, with the slab's own orthonormal polynomials in η_1 (and the
// linear term of a direction with 3 or more points never charged), summed
// with the slabs' masses as weights (the errors of the slabs' quadratures
// add up to at most that). values: outputs × nodes; mean: the grid's
// quadrature of them.
MomentErrors element_moment_errors(const ElementGrid& grid, const Eigen::MatrixXd& values,
                                   const Eigen::VectorXd& mean);

}  // namespace hps::chaos
