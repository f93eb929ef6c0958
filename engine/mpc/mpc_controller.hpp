#pragma once

#include <memory>
#include <vector>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <Eigen/Dense>

#include "hps/mpc/lgl_transcription.hpp"
#include "hps/mpc/mpc_options.hpp"
#include "hps/mpc/mpc_summary.hpp"
#include "hps/mpc/nlp_backend.hpp"

namespace hps::mpc {

// The receding-horizon controller: at each sample instant it solves the LGL
// NLP from the measured state, warm-started from the previous solution shifted
// by Δt (the part beyond the old horizon filled in by the terminal controller)
// and, for backends that use them, from the previous multipliers shifted the
// same way; it checks the returned point itself and retries a failure from a
// cold start (zero multipliers). Each attempt follows the options' plan
// (solver_plan(): the SQP with SLSQP as its fallback, the SQP alone, or
// SLSQP alone); the controller builds the plan's backends, each from its own
// settings. One per worker; reset() per sample. Its
// results depend only on the sample's θ and the states measured so far.
// No allocation inside solve() with the SQP backend (SLSQP's NLopt allocates).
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
  Eigen::Ref<const Eigen::VectorXd> first_input() const;  // a view: no copy per step
  // Node values of the last accepted solution: states nx × N (deviation,
  // column 0 = the measured state) and inputs nu × N.
  const Eigen::MatrixXd& predicted_states() const { return states_; }
  const Eigen::MatrixXd& predicted_inputs() const { return inputs_; }
  // Multipliers of the last accepted solution (zero from SLSQP).
  const NlpMultipliers& multipliers() const { return solution_multipliers_; }
  // z (scaled) of the last accepted solution.
  const Eigen::VectorXd& solution() const { return solution_z_; }
  // The point the last solve's first attempt started from (the shifted
  // previous solution, or the cold start), within the bounds: for comparing
  // solvers from the same start.
  const Eigen::VectorXd& last_start() const { return start_z_; }

  const LglTranscription& transcription() const { return nlp_; }
  LglTranscription& transcription() { return nlp_; }

 private:
  void cold_start(const Eigen::VectorXd& x);
  void shifted_start();
  void shift_multipliers();
  // Node-wise values (rows × N) moved by Δt like the states: interpolated
  // where the new node lies on the old horizon, held at the old end beyond it.
  void shift_nodes(const Eigen::MatrixXd& values, Eigen::MatrixXd& shifted) const;
  // One attempt from z_; true when the result is feasible.
  bool attempt(MpcStepStats& stats);
  // One solve from z_ by the plan: the first backend, then the fallback
  // from the same start if the first failed.
  BackendResult solve_by_plan();

  LglTranscription nlp_;
  MpcOptions options_;
  std::unique_ptr<NlpBackend> first_;     // the SQP, or SLSQP alone
  std::unique_ptr<NlpBackend> fallback_;  // SLSQP after a failed SQP solve; null without one
  Eigen::VectorXd plan_start_;            // where the first backend started

  // The shift of the warm start: node i of the new horizon sits at τ_i + δ on
  // the old one (δ = 2Δt/Tp). Nodes with τ_i + δ ≤ 1 are interpolated, the
  // others lie past the old horizon's end, at tail_offsets_ (time units).
  Eigen::MatrixXd shift_rows_;  // interpolated nodes × N
  int interpolated_nodes_ = 0;
  std::vector<double> tail_offsets_;

  bool has_solution_ = false;
  Eigen::VectorXd z_, solution_z_, start_z_;
  NlpMultipliers multipliers_;           // the solve's guess in, its multipliers out
  NlpMultipliers solution_multipliers_;  // of the last accepted solution
  Eigen::MatrixXd states_, inputs_;
  Eigen::MatrixXd shifted_states_, shifted_inputs_;
  // Workspaces of the shifts (the terminal-controller tail is integrated by
  // RK4 on std::vector states).
  Eigen::MatrixXd state_nodes_, input_nodes_, shifted_state_nodes_, shifted_input_nodes_;
  Eigen::VectorXd tail_state_, tail_absolute_, tail_input_, tail_rate_;
  std::vector<double> tail_buffer_;
  boost::numeric::odeint::runge_kutta4<std::vector<double>> tail_stepper_;
};

}  // namespace hps::mpc
