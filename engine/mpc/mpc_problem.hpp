#pragma once

#include <vector>

#include <Eigen/Dense>

#include "hps/invalid_setting.hpp"
#include "hps/mpc/model.hpp"

namespace hps::mpc {

// How the terminal controller u = u_s − Kx is chosen (paper section 2.1).
enum class TerminalGain { PolePlacement, Lqr };
// How the terminal level a of Xf = {x : ½xᵀPx ≤ a} is chosen.
enum class TerminalLevel { Fixed, Maximal };

struct TerminalSettings {
  TerminalGain gain = TerminalGain::PolePlacement;
  Eigen::VectorXd poles;  // real closed-loop poles of A − BK, one per state (pole placement)
  TerminalLevel level_rule = TerminalLevel::Fixed;
  double level = 10.0;          // a, when level_rule is Fixed
  double level_fraction = 1.0;  // a = fraction · a_max(θ), when level_rule is Maximal
};

// The optimal control problem solved at every sample instant (docs/nlp.md,
// "The problem at one sample instant"): what to optimize, over which
// horizon, under which constraints. Solver choices live in MpcOptions.
struct MpcProblem {
  int nodes = 10;            // N LGL points per horizon
  double horizon = 0.0;      // Tp
  double sample_time = 0.0;  // Δt between MPC solves
  double final_time = 0.0;   // T; the loop solves at t_k = kΔt, k = 0..T/Δt
  Eigen::MatrixXd state_weight;  // Q (nx × nx, symmetric positive definite)
  Eigen::MatrixXd input_weight;  // R (nu × nu, symmetric positive definite)
  Eigen::VectorXd initial_state;               // x(0), deviation coordinates
  Eigen::VectorXd state_lower, state_upper;    // deviation coordinates
  Eigen::VectorXd input_lower, input_upper;    // absolute input
  // Characteristic sizes: the NLP works in x / state_scale, u / input_scale,
  // and divides the defect rows by state_scale (SLSQP is scale-sensitive).
  Eigen::VectorXd state_scale, input_scale;
  double terminal_scale = 1.0;  // the terminal row is terminal_scale · (Vf − a)/a ≤ 0
  TerminalSettings terminal;

  // Number of sample intervals K = T/Δt (K + 1 solves).
  int steps() const;
  // t_k = kΔt, rounded to 12 significant digits so that 12 × 0.025 is 0.3
  // and not 0.30000000000000004 in every output.
  double time_of_step(int k) const;

  // Every size that does not match the model and every value out of its
  // range, keyed as in the scenario file (e.g. "mpc.nodes"); empty when
  // the problem can be solved.
  std::vector<SettingProblem> validate(const ModelInfo& model) const;

  // A problem with the model's default bounds, unit scales and no weights yet.
  static MpcProblem with_model_defaults(const ModelInfo& model);
};

// `problem`, or one InvalidSetting listing problem.validate(model), for
// member initializer lists: everything built from a problem checks it
// before any numerics see it.
const MpcProblem& validated(const MpcProblem& problem, const ModelInfo& model);

}  // namespace hps::mpc
