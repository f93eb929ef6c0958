#pragma once

#include <Eigen/Dense>

#include "hps/mpc/lgl_transcription.hpp"
#include "hps/mpc/nlp_multipliers.hpp"

namespace hps::mpc {

// What a backend reports about one attempt. Feasibility is judged by the
// controller afterwards, with the transcription's own violation measure.
struct BackendResult {
  bool stopped_normally = false;  // the solver met its own convergence test
  // Whether the final point is a solution if it is feasible: false after an
  // iteration cap (SLSQP) or any failed SQP solve.
  bool accept_if_feasible = false;
  // SLSQP: evaluations with gradient. SQP: SQP iterations (QP subproblems
  // solved). The controller adds a fallback's SLSQP evaluations to the SQP's.
  int iterations = 0;
  int qp_iterations = 0;          // SQP: QP solver iterations, all QPs summed
  bool fell_back = false;         // set by the controller: the SQP failed and SLSQP solved the attempt
  double cost = 0.0;               // J at the final z
  const char* message = "";       // static string
};

// An NLP solver for the LGL transcription, one per worker (not thread-safe),
// reused across steps and samples. A backend keeps no state from one solve
// to the next that is not passed in: results depend only on the arguments.
class NlpBackend {
 public:
  virtual ~NlpBackend() = default;
  // z: the start on entry (within bounds), the solver's final point on exit.
  // multipliers: the guess on entry (zero: none), the multipliers at the final
  // point on exit (zero from backends that do not compute them).
  // Throws only for errors raised by the model itself (they are the sample's
  // failure reason, not the solver's).
  virtual BackendResult solve(LglTranscription& nlp, Eigen::VectorXd& z, NlpMultipliers& multipliers) = 0;
};

}  // namespace hps::mpc
