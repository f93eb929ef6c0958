#pragma once
// First-order optimality of a QP at a given primal-dual point, unscaled.

#include "hps/qp/qp_problem.hpp"
#include "hps/qp/qp_solution.hpp"

namespace hps::qp {

/// Infinity norms, in the problem's own units, with the sign convention of
/// QpSolution. For KKT checks in the SQP and in tests; allocates.
struct QpKktResiduals {
  double stationarity = 0.0;       ///< ‖Hz + g + Aᵀy + Cᵀλ − ν_l + ν_u‖∞
  double equality = 0.0;           ///< ‖Az − b‖∞
  double inequality = 0.0;         ///< max(0, max(Cz − d))
  double bounds = 0.0;             ///< largest bound violation
  double dual_feasibility = 0.0;   ///< largest negative part of λ, ν_l, ν_u, or a multiplier of an absent bound
  double complementarity = 0.0;    ///< max |multiplier × slack| over all one-sided rows
  double objective = 0.0;          ///< ½zᵀHz + gᵀz

  /// Largest of the residuals (objective excluded).
  double max() const;
};

QpKktResiduals kkt_residuals(const QpProblem& problem, const QpSolution& solution,
                             double infinity = 1e20);

}  // namespace hps::qp
