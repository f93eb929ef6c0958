#include "hps/qp/qp_summary.hpp"

#include "hps/formatted.hpp"

namespace hps::qp {

std::string_view to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Solved: return "Solved";
    case QpStatus::SolvedInaccurate: return "SolvedInaccurate";
    case QpStatus::Infeasible: return "Infeasible";
    case QpStatus::Unbounded: return "Unbounded";
    case QpStatus::MaxIterations: return "MaxIterations";
    case QpStatus::NumericalError: return "NumericalError";
    case QpStatus::InvalidInput: return "InvalidInput";
  }
  return "Unknown";
}

std::string QpSummary::brief_report() const {
  return formatted("QP %s after %d iterations (%s, %s): primal %.2e dual %.2e gap %.2e, "
                   "objective %.10g, %.1f us",
                   std::string(to_string(status)).c_str(), iterations,
                   block_structure ? "block Schur" : "dense KKT", warm_started ? "warm" : "cold",
                   primal_residual, dual_residual, gap, objective, solve_seconds * 1e6);
}

std::string QpSummary::full_report() const {
  return formatted("QP summary\n"
                   "  status            %s\n"
                   "  message           %s\n"
                   "  iterations        %d\n"
                   "  factorizations    %d\n"
                   "  refinement steps  %d\n"
                   "  primal residual   %.3e (scaled)\n"
                   "  dual residual     %.3e (scaled)\n"
                   "  gap               %.3e (scaled)\n"
                   "  objective         %.16g\n"
                   "  regularization    %.1e\n"
                   "  linear algebra    %s\n"
                   "  start             %s\n"
                   "  time              %.2f us\n",
                   std::string(to_string(status)).c_str(), message, iterations, factorizations,
                   refinement_steps, primal_residual, dual_residual, gap, objective, regularization,
                   block_structure ? "block-diagonal Schur complement" : "dense KKT (LDLT)",
                   warm_started ? "warm" : "cold", solve_seconds * 1e6);
}

}  // namespace hps::qp
