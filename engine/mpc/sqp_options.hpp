#pragma once

#include "hps/qp/qp_options.hpp"

#include <optional>
#include <string_view>
#include <vector>

#include "hps/invalid_setting.hpp"

namespace hps::mpc {

// Which engine/qp solver takes the SQP's QP subproblems.
enum class SqpQpSolver {
  // The dual active-set method (qp::ActiveSetSolver), warm-started from the
  // current multipliers' active set; a QP it does not solve to the
  // tolerances goes to the interior-point method from the same guess.
  ActiveSet,
  // The interior-point method only (qp::InteriorPointSolver).
  InteriorPoint,
};

inline const char* sqp_qp_solver_name(SqpQpSolver s) {
  return s == SqpQpSolver::ActiveSet ? "active_set" : "interior_point";
}
inline std::optional<SqpQpSolver> parse_sqp_qp_solver(std::string_view text) {
  for (const SqpQpSolver s : {SqpQpSolver::ActiveSet, SqpQpSolver::InteriorPoint}) {
    if (text == sqp_qp_solver_name(s)) return s;
  }
  return std::nullopt;
}

// Settings of the SQP backend (engine/mpc/sqp), with documented defaults.
// All measures are in the NLP's scaled units (LglTranscription). The type
// lives beside MpcOptions rather than in sqp/ because the controller's
// options hold every backend's settings, and engine/mpc does not include
// its backend rooms.
struct SqpOptions {
  // Cap on SQP iterations (QP subproblems) per solve: far above what a
  // warm-started step needs, so that only a solve that is going nowhere
  // reaches it.
  int max_iterations = 40;

  // Termination, on the KKT conditions at the iterate with its multipliers
  // (see KktResiduals): stationarity ‖∇L‖∞ / max(1, ‖∇J‖∞), feasibility (max
  // scaled defect, terminal row, bound violation) and complementarity (max
  // |multiplier × slack|). Tight, so that z is accurate even along weakly
  // curved directions of the NLP, where a small residual still leaves a
  // large error in z; the quadratic convergence makes the last digits
  // nearly free.
  double stationarity_tolerance = 1e-10;
  double feasibility_tolerance = 1e-10;
  double complementarity_tolerance = 1e-10;

  // Convexification: each node block of the Lagrangian Hessian is projected
  // onto {eigenvalues ≥ eigenvalue_floor × its largest |eigenvalue|} (a block
  // that already satisfies this, checked by a Cholesky factorization, is
  // left exactly as it is). Keeps every QP strictly convex; at a solution
  // where the exact blocks are convex it changes nothing.
  double eigenvalue_floor = 1e-8;

  // Globalization: backtracking line search on the ℓ1 merit function
  // φ = J + ρ(‖c‖₁ + max(0, t)), Armijo condition with this constant;
  // the step is halved until accepted or shorter than min_step (then the
  // solve has failed). ρ ≥ penalty_margin × the largest QP multiplier.
  double armijo = 1e-4;
  double min_step = 1e-6;
  double penalty_margin = 2.0;

  // Part of the controller's plan (SolverPlan), not read by the backend: a
  // solve that fails (iteration cap, QP failure, line search failure,
  // non-finite values) is solved again by SLSQP from the same start, and
  // the step counts as a fallback (MpcStepStats::fell_back).
  bool fall_back_to_slsqp = true;

  // A QP solution the interior-point method could not finish (degenerate
  // bounds) is replaced by the exact solution on its guessed active set when
  // that is feasible and has multipliers of the right signs to this
  // (relative) tolerance (QpPolish).
  double polish_tolerance = 1e-9;

  // The QP solver. The active-set method is the default: between MPC steps
  // and SQP iterations the active set rarely changes, so most of its solves
  // are one factorization.
  SqpQpSolver qp_solver = SqpQpSolver::ActiveSet;

  // The QP subproblem (engine/qp). warm_start is set by the backend:
  // every QP starts from zero step and the current multipliers.
  qp::QpOptions qp = default_qp_options();

  // The QP solver's defaults, with the primal tolerance tightened from 1e-10
  // to 1e-13: near convergence the SQP's violation is ~1e-11, and a step that
  // meets its linearized constraints only to 1e-10 makes it larger, so the
  // ℓ1 line search rejects it and the SQP stalls.
  static qp::QpOptions default_qp_options() {
    qp::QpOptions o;
    o.tol_primal = 1e-13;
    return o;
  }
};

// Every problem of `options`, keyed as in a scenario file
// ("solver.sqp.max_iterations"); empty when the backend can use them.
std::vector<SettingProblem> validate(const SqpOptions& options);

}  // namespace hps::mpc
