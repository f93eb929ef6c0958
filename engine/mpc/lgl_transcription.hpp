#pragma once

#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "hps/mpc/model.hpp"
#include "hps/mpc/mpc_problem.hpp"
#include "hps/mpc/terminal.hpp"

namespace hps::mpc {

// How far a point is from satisfying the NLP's constraints, in the NLP's own
// (scaled) units.
struct ConstraintViolation {
  double defect = 0.0;    // max |defect row|
  double bound = 0.0;     // max distance outside a variable bound
  double terminal = 0.0;  // max(0, terminal row)
  double max() const { return std::max({defect, bound, terminal}); }
};

// The Legendre–Gauss–Lobatto transcription of the MPC problem at one sample
// instant (docs/nlp.md): X_0 = x(t) is substituted; the decision variables
// are X_1..X_{N-1} and U_0..U_{N-1}, scaled by the characteristic sizes and
// laid out node by node, z = [U_0 | X_1 U_1 | ... | X_{N-1} U_{N-1}], so that
// the Lagrangian Hessian is block diagonal. Defects at every node,
// Σ_j D_kj X_j − h F(X_k, U_k, θ) = 0, rows divided by the state scales; cost
// Vf(X_{N-1}) + h Σ w_k ½(X_kᵀQX_k + ũ_kᵀRũ_k), ũ = U − u_s(θ); terminal row
// γ(Vf(X_{N-1}) − a)/a ≤ 0. States are in deviation coordinates.
//
// Evaluations share one cache of the model's values and Jacobians at the
// nodes, keyed by z: SLSQP asks for the cost, the defects and the terminal row
// at the same point one after the other. Nothing allocates after construction.
class LglTranscription {
 public:
  LglTranscription(std::shared_ptr<const Model> model, const MpcProblem& problem);

  const Model& model() const { return *model_; }
  const MpcProblem& problem() const { return problem_; }
  int nodes() const { return nodes_; }
  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int variable_count() const { return variable_count_; }
  int defect_count() const { return nodes_ * nx_; }
  const Eigen::VectorXd& tau() const { return tau_; }
  const Eigen::VectorXd& quadrature_weights() const { return weights_; }
  const Eigen::MatrixXd& differentiation() const { return d_; }
  double half_horizon() const { return h_; }

  // Per sample: θ and the terminal ingredients designed for it.
  void set_parameters(const Eigen::VectorXd& theta, const TerminalIngredients& terminal);
  // Per solve: the measured state x(t) = X_0 (deviation coordinates).
  void set_initial_state(const Eigen::VectorXd& x0);
  const Eigen::VectorXd& initial_state() const { return x0_; }
  const Eigen::VectorXd& parameters() const { return theta_; }
  const TerminalIngredients& terminal() const { return terminal_; }

  // Offsets of X_k (k ≥ 1) and U_k in z.
  int state_offset(int k) const { return nu_ + (k - 1) * (nx_ + nu_); }
  int input_offset(int k) const { return k == 0 ? 0 : nu_ + (k - 1) * (nx_ + nu_) + nx_; }

  // Scaled bounds of z.
  const Eigen::VectorXd& lower_bounds() const { return lower_; }
  const Eigen::VectorXd& upper_bounds() const { return upper_; }

  // Physical node values (states nx × N with column 0 = X_0, inputs nu × N)
  // to and from z.
  void unpack(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::MatrixXd> states,
              Eigen::Ref<Eigen::MatrixXd> inputs) const;
  void pack(const Eigen::Ref<const Eigen::MatrixXd>& states, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
            Eigen::Ref<Eigen::VectorXd> z) const;

  // The NLP functions. Gradients and Jacobians are w.r.t. scaled z; `jacobian`
  // is defect_count × variable_count.
  double cost(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::VectorXd* gradient);
  void defects(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> values,
               Eigen::MatrixXd* jacobian);
  double terminal_constraint(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::VectorXd* gradient);
  // As defects(z, values, &jacobian) for a jacobian that already holds the
  // constant part, the differentiation matrix's entries (an earlier result,
  // or constant_defect_jacobian()): only the model's blocks are rewritten.
  // True if every entry written is finite (the constant part always is).
  bool update_defects(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> values,
                      Eigen::MatrixXd& jacobian);
  const Eigen::MatrixXd& constant_defect_jacobian() const { return constant_jacobian_; }

  // The Lagrangian Hessian is block diagonal, one block per node: block 0 is
  // U_0 (nu × nu; X_0 is not a variable), block k ≥ 1 is (X_k, U_k).
  int block_offset(int k) const { return k == 0 ? 0 : state_offset(k); }
  int block_size(int k) const { return k == 0 ? nu_ : nx_ + nu_; }
  std::vector<int> block_sizes() const;

  // ∇²_z L of L = J + yᵀc + μ·t (y = defect_multipliers, one per defect row;
  // μ = terminal_multiplier; bounds are linear and do not enter), in scaled z,
  // as a full variable_count² matrix that is zero outside the node blocks.
  // Per block: h w_k diag(S_x Q S_x, S_u R S_u), (1 + μγ/a)·S_x P S_x at the
  // last node, and −h S ∇²(Σ_i (y_ki/s_x,i) F_i) S from the model's nested
  // AutoDiff. Exact (no convexification: that is the solver's business).
  void lagrangian_hessian(const Eigen::Ref<const Eigen::VectorXd>& z,
                          const Eigen::Ref<const Eigen::VectorXd>& defect_multipliers, double terminal_multiplier,
                          Eigen::Ref<Eigen::MatrixXd> hessian);

  // The mean diagonal entry of the cost's (constant) Hessian in scaled z: a
  // natural unit for the cost, so a quasi-Newton solver starting from the
  // identity starts at the right curvature.
  double cost_curvature() const;

  ConstraintViolation violation(const Eigen::Ref<const Eigen::VectorXd>& z);

  // Terminal cost Vf(x) = ½xᵀPx for a deviation state.
  double terminal_cost(const Eigen::Ref<const Eigen::VectorXd>& x) const { return 0.5 * x.dot(terminal_.p * x); }

 private:
  void evaluate_nodes(const Eigen::Ref<const Eigen::VectorXd>& z);
  // The model's blocks of the defect Jacobian at the evaluated nodes, into a
  // matrix holding the constant part; true if all are finite.
  bool write_model_blocks(Eigen::MatrixXd& jacobian) const;

  std::shared_ptr<const Model> model_;
  MpcProblem problem_;
  int nodes_, nx_, nu_, variable_count_;
  Eigen::VectorXd tau_, weights_;
  Eigen::MatrixXd d_;
  double h_;
  Eigen::VectorXd variable_scale_;  // per entry of z
  Eigen::VectorXd lower_, upper_;

  Eigen::VectorXd theta_;
  TerminalIngredients terminal_;
  Eigen::VectorXd x0_;

  // Node cache: X (nx × N, col 0 = x0), U (nu × N), F (nx × N), Jacobians.
  bool cache_valid_ = false;
  Eigen::VectorXd cached_z_;
  Eigen::MatrixXd states_, inputs_, f_;
  std::vector<Eigen::MatrixXd> fx_, fu_;
  Eigen::MatrixXd state_derivatives_;  // X Dᵀ: column k is Σ_j D_kj X_j
  Eigen::VectorXd absolute_state_;
  // Scratch, so that evaluations do not allocate.
  Eigen::VectorXd x_work_, qx_work_, u_work_, ru_work_, defect_work_;
  // Lagrangian Hessian: S_x Q S_x, S_u R S_u, S_x P S_x (per θ), the outer
  // product s sᵀ of the node scales (x, u), and scratch.
  Eigen::MatrixXd scaled_q_, scaled_r_, scaled_p_, node_scale_outer_, model_hessian_;
  Eigen::VectorXd hessian_weights_;
  // Defect Jacobian: its constant part (the D entries) and the factors
  // h s_x,j/s_x,i and h s_u,j/s_x,i by which F's Jacobians enter it.
  Eigen::MatrixXd constant_jacobian_, state_jacobian_scale_, input_jacobian_scale_;
};

}  // namespace hps::mpc
