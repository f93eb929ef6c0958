#pragma once
// What a QP solve did and how well.

#include <string>
#include <string_view>

namespace hps::qp {

enum class QpStatus {
  Solved,          ///< all scaled KKT measures below their tolerances
  SolvedInaccurate,  ///< stopped early (stall, cap), best iterate within QpOptions::tol_reduced
  Infeasible,      ///< primal infeasible; a Farkas certificate is in the multipliers
  Unbounded,       ///< dual infeasible; a descent ray is in z
  MaxIterations,   ///< iteration cap reached; the last iterate is returned
  NumericalError,  ///< factorization failed, non-finite values or no progress
  InvalidInput,    ///< sizes inconsistent, or validate() failed
};

std::string_view to_string(QpStatus status);

struct QpSummary {
  QpStatus status = QpStatus::InvalidInput;
  /// Why the solver stopped, one static sentence (never allocated).
  const char* message = "not solved";

  int iterations = 0;        ///< interior-point iterations (factorizations, start excluded)
  int factorizations = 0;    ///< including the start and regularization retries
  int refinement_steps = 0;  ///< iterative refinement steps, all solves summed

  /// Scaled measures at the returned point (z, y, ...):
  /// primal: max over groups of ‖residual‖∞ / max(1, ‖rhs‖∞, ‖lhs‖∞)
  ///         (Az = b, Cz + s = d, and each bound row relative to max(1, |bound|));
  /// dual:   ‖Hz + g + Aᵀy + Cᵀλ − ν_l + ν_u‖∞ / max(1, ‖g‖∞, ‖Hz‖∞, ‖Aᵀy‖∞, ‖Gᵀw‖∞);
  /// gap:    complementarity Σ slack·multiplier / max(1, |objective|).
  double primal_residual = 0.0;
  double dual_residual = 0.0;
  double gap = 0.0;
  double objective = 0.0;  ///< ½zᵀHz + gᵀz at the returned z

  double regularization = 0.0;  ///< largest primal regularization used
  bool block_structure = false; ///< the Schur-complement path was used
  bool warm_started = false;
  double solve_seconds = 0.0;   ///< wall time of solve()

  bool solved() const { return status == QpStatus::Solved; }
  /// Solved, or solved to the reduced tolerance: the point can be used.
  bool usable() const { return solved() || status == QpStatus::SolvedInaccurate; }
  /// One line: status, iterations, measures, time.
  std::string brief_report() const;
  /// Several lines, every field.
  std::string full_report() const;
};

}  // namespace hps::qp
