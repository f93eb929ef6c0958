#pragma once

#include <Eigen/Dense>

#include "hps/qp/qp.hpp"

namespace hps::mpc {

// Active-set polishing of an interior-point QP solution (as OSQP polishes
// ADMM's). An interior-point method converges like √μ on degenerate QPs —
// a bound that is active with a multiplier near zero, as when an input
// leaves its saturation — and can stall at an accuracy floor (~1e-6 in z)
// far above what the SQP needs for its last steps. Given the IPM's point, the
// polish guesses the active set (a bound or row whose multiplier exceeds its
// slack), solves the equality-constrained QP on it exactly (one dense LU of
// the KKT matrix, full size: a fixed variable or an inactive row gets an
// identity row, so the size never changes and nothing allocates), and keeps
// the result only if it is primal and dual feasible to `tolerance` (then it
// is the QP's exact solution, up to rounding).
class QpPolish {
 public:
  explicit QpPolish(const qp::QpDimensions& dims);

  // Overwrites *solution (z and all multipliers) and returns true when the
  // polished point passed the checks; else leaves it as it was.
  bool polish(const qp::QpProblem& problem, qp::QpSolution* solution, double tolerance);

 private:
  int n_, me_, mi_;
  Eigen::MatrixXd kkt_;
  Eigen::VectorXd rhs_, x_, stationarity_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  // Per variable: −1 fixed at the lower bound, +1 at the upper, 0 free.
  Eigen::VectorXi fixed_;
  Eigen::VectorXi row_active_;
};

}  // namespace hps::mpc
