#pragma once

#include <Eigen/Dense>

#include "hps/mpc/nlp_backend.hpp"
#include "hps/mpc/sqp/sqp_convexification.hpp"
#include "hps/mpc/sqp/sqp_kkt.hpp"
#include "hps/mpc/sqp/sqp_qp_polish.hpp"
#include "hps/mpc/sqp_options.hpp"
#include "hps/qp/qp.hpp"

namespace hps::mpc {

// A structure-aware SQP for the LGL transcription (SqpOptions):
// - the exact Hessian of the Lagrangian (LglTranscription::
//   lagrangian_hessian: second-order forward AD of the model), block
//   diagonal by node,
//   each block projected onto the positive definite cone where it is not
//   (BlockConvexification);
// - the QP subproblem (linearized defects as equalities, the linearized
//   terminal row, bounds as bounds) solved by engine/qp's dual active-set
//   method warm-started from the current multipliers' active set
//   (SqpOptions::qp_solver), or — when that does not solve it, or by
//   choice — by its interior-point method on the block Schur-complement
//   path, warm-started from a zero step and the current multipliers, and
//   polished on its guessed active set when it stops short of its
//   tolerances (QpPolish);
// - globalization by a backtracking line search on the ℓ1 merit function;
// - termination on the scaled KKT residuals (SqpOptions tolerances).
// A failed solve leaves its last iterate in z and says why; whether SLSQP
// then solves the step is the controller's plan (SolverPlan).
// The multipliers passed in are the warm start of the duals (the controller
// shifts them in time like z); they come back as the solution's.
// One per worker; solve() allocates nothing.
class SqpBackend final : public NlpBackend {
 public:
  SqpBackend(const LglTranscription& nlp, const SqpOptions& options);
  BackendResult solve(LglTranscription& nlp, Eigen::VectorXd& z, NlpMultipliers& multipliers) override;

  // Of the last solve: blocks changed by the convexification (summed over
  // iterations), line-search step halvings, and QP solutions replaced by
  // their active-set polish. For tests and tuning.
  int convexified_blocks() const { return convexified_blocks_; }
  int backtracks() const { return backtracks_; }
  int polished_qps() const { return polished_qps_; }
  // QPs of the last solve that the active-set method solved (the others
  // went to the interior-point method).
  int active_set_qps() const { return active_set_qps_; }
  // Why the last solve failed ("" if it did not).
  const char* failure() const { return failure_; }

 private:
  // The SQP proper; false when it failed (result.message says why).
  bool iterate(LglTranscription& nlp, NlpMultipliers& multipliers, BackendResult& result);
  void build_qp(LglTranscription& nlp, const NlpMultipliers& multipliers);
  // The QP guess: zero step, the current multipliers.
  void set_guess(const NlpMultipliers& multipliers);

  SqpOptions options_;
  qp::QpOptions qp_options_;
  qp::QpProblem qp_;
  qp::QpSolution qp_solution_;
  qp::InteriorPointSolver qp_solver_;
  qp::ActiveSetSolver active_set_;
  BlockConvexification convexification_;
  QpPolish polish_;
  NlpPoint current_, trial_;
  Eigen::VectorXd start_, step_, work_;
  int convexified_blocks_ = 0;
  int backtracks_ = 0;
  int polished_qps_ = 0;
  int active_set_qps_ = 0;
  const char* failure_ = "";
};

}  // namespace hps::mpc
