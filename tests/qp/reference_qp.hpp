#pragma once
// Independent reference for small strictly convex QPs: enumerate every
// active set, solve its equality-constrained KKT system, keep the one that
// is primal and dual feasible.

#include "hps/qp/qp_problem.hpp"
#include "hps/qp/qp_solution.hpp"

#include <random>

namespace hps::qp::testing {

struct ReferenceSolution {
  bool found = false;
  QpSolution solution;
  /// Smallest of (slack of inactive constraints, multiplier of active ones):
  /// how far the problem is from degenerate. Small means the active set is
  /// nearly ambiguous and an interior-point answer is less accurate.
  double margin = 0.0;
  int kkt_points = 0;  ///< feasible active sets found (more than 1 only if degenerate)
};

/// Exhaustive: 3^(#bounded variables) · 2^m_i KKT solves; use n ≤ 8.
ReferenceSolution enumerate_active_sets(const QpProblem& problem, double tolerance = 1e-9);

/// Random strictly convex QP, feasible by construction (a point strictly
/// inside all constraints exists), with some infinite bounds and a
/// gradient large enough to make a few constraints active.
QpProblem random_strictly_convex_qp(int n, int me, int mi, std::mt19937_64& rng);

}  // namespace hps::qp::testing
