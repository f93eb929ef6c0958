#pragma once

#include <Eigen/Dense>

#include "engine/mpc/lgl_transcription.hpp"

namespace hps::mpc {

// What a backend reports about one attempt. Feasibility is judged by the
// controller afterwards, with the transcription's own violation measure.
struct BackendResult {
  bool stopped_normally = false;  // the solver met its own convergence test
  int iterations = 0;
  double cost = 0.0;
  const char* message = "";       // static string
};

// An NLP solver for the LGL transcription, one per worker (not thread-safe),
// reused across steps and samples.
class NlpBackend {
 public:
  virtual ~NlpBackend() = default;
  // z: the start on entry (within bounds), the solver's final point on exit.
  // Throws only for errors raised by the model itself (they are the sample's
  // failure reason, not the solver's).
  virtual BackendResult solve(LglTranscription& nlp, Eigen::VectorXd& z) = 0;
};

}  // namespace hps::mpc
