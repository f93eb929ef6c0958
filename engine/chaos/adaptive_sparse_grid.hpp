#pragma once

// A dimension-adaptive sparse grid (Gerstner & Griebel 2003, "Dimension-
// adaptive tensor-product quadrature") on Leja points, refined until the
// estimated error of every output's mean and variance is below a tolerance.
//
// The grid is a downward-closed set of multi-indices split into an old set O
// (refined) and an active set A (its margin, already evaluated). Each index
// ℓ ∈ A carries its surplus: how much adding ℓ to O changed every output's
// mean and variance, Δ_ℓ = m(O ∪ {ℓ}) − m(O), m the moments of the Leja
// interpolant (leja_interpolation.hpp). The mean's surplus is the classical
// Δ_ℓ = ⊗_i (Q_{ℓ_i} − Q_{ℓ_i−1}) of the nested rules, whatever O is.
//
// The error estimate of the reported moments m(O ∪ A) is twice the sum of
// the active surpluses, 2 Σ_{ℓ ∈ A} |Δ_ℓ| per output (Gerstner–Griebel's
// indicator). The error of m(O ∪ A) is the sum of the surpluses not yet
// added; where they fall geometrically by a ratio r per level that tail is
// about Σ_A |Δ_ℓ| · r / (1 − r), and the factor 2 covers r ≤ 2/3 (the plain
// sum under-covered the variance of exp(a·ξ) on Hermite germs 1.8×). It is
// an estimate, not a bound: it forgets an index the moment it is refined,
// and on 1 / (1 + 0.5 ξ_1 + 0.2 ξ_2) over U[−1, 1]² it is 5–9× below the
// true error at tolerance 1e-5 (the mean still meets it, the variance is
// 5.4× over). Counting
// the refined indices whose forward neighbours are missing too covered that
// case but tripled the nodes on the Hermite one. Each step moves the active index with the
// largest relative surplus to O and activates those of its forward
// neighbours ℓ + e_i whose backward neighbours are all in O; every node
// evaluated is kept, never evaluated twice.
//
// 1-D level ℓ is the Leja rule of 2ℓ + 1 points. Why not one point per
// level: the new point's interpolatory weight is E[Π_{j<n} (ξ − x_j)] /
// Π_{j<n} (x_n − x_j), which is zero whenever the points so far make that
// polynomial's mean vanish — always at n = 1 (x_0 is the mean), and at
// n = 3 for symmetric germs ({0, ±1} on U[−1, 1]). A zero-weight level has
// a zero surplus for every function and would stop the refinement on a
// wrong answer (the tests caught it); two points per level never both have
// weight zero on the germs hps has. The grid of a set of levels is the union
// of the tensor boxes of their points, where the quadrature and the
// interpolant are those of leja_interpolation.hpp.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/leja_interpolation.hpp"
#include "hps/chaos/multi_index_set.hpp"

namespace hps::chaos {

// The factor on the active surpluses (see above).
inline constexpr double surplus_tail_factor = 2.0;

struct AdaptiveSparseGridOptions {
  // Stop when, for every output o, 2 Σ_A |Δ mean_o| ≤ tolerance × s_g and
  // 2 Σ_A |Δ var_o| ≤ tolerance × s_g², s_g the largest standard deviation
  // over the outputs of o's group (a quantity over time).
  double tolerance = 1e-3;
  // Stop before a step would evaluate more nodes than this; ≥ 1.
  int max_nodes = 1000;
  // The highest 1-D level (2 max_level + 1 Leja points per germ). Why a cap:
  // at a kink the surpluses along one germ stop decaying and the refinement
  // would run out that axis to points of no probability (the 50th Hermite
  // Leja point is at 14σ, where a closed loop is as likely to fail as to
  // tell anything); capped indices stay in the estimate but are not refined.
  int max_level = 12;
  // output_group[o]: the group of output o (outputs of a group share the
  // scale s_g). Empty: every output is its own group.
  std::vector<int> output_group;
};

enum class AdaptiveStop {
  Tolerance,    // the estimate met the tolerance
  Budget,       // the next step would exceed max_nodes
  NonFinite,    // an evaluation returned NaN or ±∞ (a failed closed loop)
  Exhausted,    // no active index can grow (all at max_level)
  Fixed,        // a fixed Leja grid (leja_grid), no refinement
};
const char* adaptive_stop_name(AdaptiveStop stop);  // "tolerance", "budget", "non-finite", "exhausted", "fixed"

// The state after one step (the first step is the initial O = {0}, A = {e_i}).
struct AdaptiveStep {
  std::vector<int> refined;  // the level index moved to O (empty for the first step)
  int nodes = 0;             // nodes evaluated so far
  // max over outputs of the estimate relative to the scale (s_g, s_g²)
  double mean_estimate = 0, variance_estimate = 0;
};

struct AdaptiveSparseGridResult {
  MultiIndexSet levels;      // O ∪ A, graded order
  MultiIndexSet set;         // the Leja point indices of those levels
  Eigen::MatrixXd nodes;     // dim × |set|, column k the node of row k of set
  Eigen::MatrixXd values;    // Q × |set|
  Expansion expansion;       // the interpolant on the set (surrogate, Sobol indices)
  // The reported moments per output: the sparse quadrature's mean (the
  // interpolant's mean too) and variance Q[y²] − Q[y]² (clamped at 0).
  Eigen::VectorXd mean, variance;
  Eigen::VectorXd mean_error, variance_error;  // per output, 2 Σ_A |Δ|
  std::vector<AdaptiveStep> history;
  AdaptiveStop stop = AdaptiveStop::Tolerance;
};

// evaluate(nodes) gets dim × B germ points and returns Q × B values (the
// same Q every call); it is called once per step with that step's new nodes.
using BatchEvaluator = std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>;

// Throws std::invalid_argument for a bad option (tolerance not > 0 and
// finite, max_nodes < 1, output_group of the wrong length).
AdaptiveSparseGridResult adapt_sparse_grid(const LejaInterpolation& leja, const BatchEvaluator& evaluate,
                                           const AdaptiveSparseGridOptions& options);

// A fixed grid on the same nested rules: the Leja points of a downward-
// closed point set (a tensor box, or a total-degree set for Smolyak), all
// evaluated in one batch. Its error estimate is the difference to the grid
// one level lower, which is nested in it and so costs no run:
// |m(points) − m(lower)| per output (lower must be a downward-closed subset;
// empty: the estimate is zero). history and levels stay empty, stop is Fixed.
AdaptiveSparseGridResult leja_grid(const LejaInterpolation& leja, const MultiIndexSet& points,
                                   const std::vector<std::vector<int>>& lower, const BatchEvaluator& evaluate);

}  // namespace hps::chaos
