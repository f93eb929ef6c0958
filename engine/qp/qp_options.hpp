#pragma once
// Settings of the interior-point QP solver, with documented defaults.

namespace hps::qp {

/// What solve() does with the QpSolution passed in (a guess with a
/// non-finite entry is ignored: cold start).
enum class WarmStart {
  None,        ///< ignore it; start from the standard point (one extra factorization)
  Primal,      ///< take z from it, duals from the standard start
  PrimalDual,  ///< take z, y, lambda and the bound multipliers from it
};

struct QpOptions {
  /// Hard cap on interior-point iterations (each: one factorization, three
  /// solves). Mehrotra steps converge in ~10-15 on well-scaled problems.
  int max_iterations = 50;

  /// Termination: all three scaled measures below their tolerance (see
  /// QpSummary for their definitions). The error in z is about
  /// tol_gap / (strict-complementarity margin); 1e-11 costs ~0.3 iterations
  /// more than 1e-9 and gives z to ~1e-9 on nondegenerate problems.
  double tol_primal = 1e-10;
  double tol_dual = 1e-10;
  double tol_gap = 1e-11;

  /// A run that stops early returns its best iterate, as
  /// QpStatus::SolvedInaccurate when all three measures are ≤ tol_reduced.
  /// It stops early at the iteration cap, after three steps shorter than
  /// 1e-8, or when the best iterate is within tol_reduced and has not been
  /// bettered for stall_iterations iterations (an accuracy floor: badly
  /// scaled data, huge multipliers).
  double tol_reduced = 1e-6;
  int stall_iterations = 5;

  /// Certificates of infeasibility / unboundedness are accepted when the
  /// normalized ray residual is below tol_infeasibility times its
  /// (negative) objective; see QpSummary::status.
  double tol_infeasibility = 1e-8;

  /// Fraction of the step to the boundary of the positive orthant taken
  /// (raised towards 1 − μ as the complementarity μ goes to zero).
  double step_fraction = 0.99;

  /// Static regularization of the KKT matrix: +rho on H + Σ and −delta on
  /// the equality block. Iterative refinement against the unregularized
  /// system removes its effect on the step and, more importantly, the
  /// rounding error of eliminating the bound rows when a slack is near zero
  /// (without it the iteration can stall; with one step it does not). rho
  /// grows by 100× (up to 4 times) when H + Σ + rho I is not numerically
  /// positive definite. The predictor step is never refined.
  double primal_regularization = 1e-9;
  double dual_regularization = 1e-9;
  int max_refinement_steps = 2;
  /// A solve is refined while its residual exceeds this times the
  /// right-hand side's max-norm.
  double refinement_tolerance = 1e-9;

  /// |bound| ≥ infinity means no bound.
  double infinity = 1e20;

  WarmStart warm_start = WarmStart::None;
  /// Warm start: slacks and multipliers below this are raised to it, so the
  /// start is interior and not too close to the boundary.
  double warm_start_margin = 1e-2;

  /// Use the block-diagonal Schur-complement path when the problem carries a
  /// block hint; false forces the dense KKT path (for comparison).
  bool use_block_structure = true;

  /// Check the problem with validate() before solving (O(n²), includes the
  /// block-diagonal check of H). On by default in debug builds only.
#ifdef NDEBUG
  bool validate_input = false;
#else
  bool validate_input = true;
#endif

  /// Log one line per iteration to the engine logger at trace level (engine/log.hpp);
  /// off by default so that the iteration loop never looks a logger up.
  bool verbose = false;
};

}  // namespace hps::qp
