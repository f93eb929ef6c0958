#pragma once

#include <Eigen/Dense>

#include "hps/mpc/model.hpp"
#include "hps/mpc/mpc_problem.hpp"

namespace hps::mpc {

// The terminal ingredients of the MPC for one parameter value θ (paper
// section 2.1; docs/nlp.md, "Terminal ingredients"): the linearization at
// the target, the local controller u = u_s − Kx, the terminal cost
// Vf = ½xᵀPx and the level a of the terminal set Xf = {x : Vf(x) ≤ a}.
struct TerminalIngredients {
  Eigen::VectorXd steady_input;  // u_s(θ), F(target, u_s, θ) = 0
  Eigen::MatrixXd a, b;          // ∂F/∂x, ∂F/∂u at (target, u_s)
  Eigen::MatrixXd k;             // terminal gain
  Eigen::MatrixXd p;             // Lyapunov matrix: A_Kᵀ P + P A_K + 2(Q + KᵀRK) = 0
  Eigen::VectorXcd closed_loop_poles;  // eigenvalues of A − BK
  double level = 0.0;            // a, as used
  double max_level = 0.0;        // a_max: largest a with Xf ⊂ X and u_s − K·Xf ⊂ U

  // a > a_max: K·Xf leaves the input box and the paper's stability argument
  // does not hold (the problem stays solvable).
  bool level_exceeds_max() const { return level > max_level; }
};

// u_s(θ): the model's closed form if it has one, else Gauss–Newton on the AD
// Jacobian from u = 0. Throws std::invalid_argument when no steady input
// reaches the target (residual not ~0).
Eigen::VectorXd find_steady_input(const Model& model, const Eigen::VectorXd& theta);

// The largest level a such that {½xᵀPx ≤ a} lies in every halfspace cᵀx ≤ b
// of the state box and of u_s − Kx ∈ U: min over halfspaces of b²/(2cᵀP⁻¹c).
// Zero when the target or u_s already sits on or outside a bound.
double max_terminal_level(const Eigen::MatrixXd& p, const Eigen::MatrixXd& k, const Eigen::VectorXd& steady_input,
                          const MpcProblem& problem);

// Everything above for one θ. Throws std::invalid_argument when the design
// fails (no steady input, pole placement impossible, unstable closed loop).
TerminalIngredients design_terminal(const Model& model, const Eigen::VectorXd& theta, const MpcProblem& problem);

}  // namespace hps::mpc
