#pragma once

#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "engine/mpc/lgl_transcription.hpp"
#include "engine/mpc/mpc_options.hpp"
#include "engine/mpc/mpc_summary.hpp"
#include "engine/mpc/nlp_backend.hpp"

namespace hps::mpc {

// The receding-horizon controller: at each sample instant it solves the LGL
// NLP from the measured state, warm-started from the previous solution shifted
// by Δt (the part beyond the old horizon filled in by the terminal controller),
// checks the returned point itself and retries a failure from a cold start.
// One per worker; reset() per sample.
class MpcController {
 public:
  MpcController(std::shared_ptr<const Model> model, const MpcProblem& problem, const MpcOptions& options);
  ~MpcController();
  MpcController(const MpcController&) = delete;
  MpcController& operator=(const MpcController&) = delete;

  // A new sample: parameters and their terminal ingredients; forgets the
  // previous solution.
  void reset(const Eigen::VectorXd& theta, const TerminalIngredients& terminal);

  // Solves the problem at the measured deviation state x at step k (time t).
  // On success, first_input() is the U_0 to apply.
  MpcStepStats solve(int step, double time, const Eigen::VectorXd& x);

  // U_0 of the last accepted solution (absolute input).
  Eigen::VectorXd first_input() const;
  // Node values of the last accepted solution: states nx × N (deviation,
  // column 0 = the measured state) and inputs nu × N.
  const Eigen::MatrixXd& predicted_states() const { return states_; }
  const Eigen::MatrixXd& predicted_inputs() const { return inputs_; }

  const LglTranscription& transcription() const { return nlp_; }
  LglTranscription& transcription() { return nlp_; }

 private:
  void cold_start(const Eigen::VectorXd& x);
  void shifted_start();
  // One attempt from z_; true when the result is feasible.
  bool attempt(MpcStepStats& stats);

  LglTranscription nlp_;
  MpcOptions options_;
  std::unique_ptr<NlpBackend> backend_;

  // The shift of the warm start: node i of the new horizon sits at τ_i + δ on
  // the old one (δ = 2Δt/Tp). Nodes with τ_i + δ ≤ 1 are interpolated, the
  // others lie past the old horizon's end, at tail_offsets_ (time units).
  Eigen::MatrixXd shift_rows_;  // interpolated nodes × N
  int interpolated_nodes_ = 0;
  std::vector<double> tail_offsets_;

  bool has_solution_ = false;
  Eigen::VectorXd z_;
  Eigen::MatrixXd states_, inputs_;
  Eigen::MatrixXd shifted_states_, shifted_inputs_;
};

}  // namespace hps::mpc
