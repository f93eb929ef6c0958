#pragma once

#include <optional>
#include <vector>

#include "hps/expression/expression.hpp"
#include "hps/expression/expression_program.hpp"
#include "hps/mpc/model.hpp"

namespace hps::mpc {

// A plant written as equations rather than compiled: ẋ = F(x, u, θ) as
// expressions (engine/expression/expression.hpp) over the symbols
//   [0, nx)                 states
//   [nx, nx + nu)           inputs
//   [nx + nu, nx + nu + nθ) parameters
//   nx + nu + nθ + k        intermediate k (it may use the symbols before it)
// Value, Jacobians and the weighted Hessian come from one interpreter run in
// double, FirstOrder<nx + nu> or SecondOrderScalar<nx + nu>
// (engine/expression/expression_program.hpp): the same arithmetic as AutoDiffModel,
// in the order the equations write it, with no derivative written by hand.
// At most kMaxEquationVariables states + inputs.
struct EquationSystem {
  ModelInfo info;
  std::vector<expr::Expression> intermediates;  // none may be a bare number or symbol
  std::vector<expr::Expression> equations;      // one per state: dx_i/dt
  // u_s(θ) in closed form, one per input, over parameters and intermediates
  // that do not involve inputs (states stand for the target); empty: Newton
  // (find_steady_input).
  std::vector<expr::Expression> steady_inputs;
};

class EquationModel final : public Model {
 public:
  // Throws std::invalid_argument when the sizes disagree or exceed the limits.
  explicit EquationModel(EquationSystem system);

  const ModelInfo& info() const override { return info_; }

  void dynamics(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f) const override;
  void linearize(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                 const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f,
                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const override;
  void weighted_hessian(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& mu,
                        Eigen::Ref<Eigen::MatrixXd> hessian) const override;
  std::optional<Eigen::VectorXd> closed_form_steady_input(
      const Eigen::Ref<const Eigen::VectorXd>& theta) const override;

  // The model with another target (e.g. one found by find_steady_state).
  EquationModel with_target(const Eigen::VectorXd& target) const;

 private:
  template <int Capacity>
  void dynamics_in(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                   const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f) const;
  template <int Capacity>
  void linearize_in(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                    const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f,
                    Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const;
  template <int Capacity>
  void hessian_in(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                  const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& mu,
                  Eigen::Ref<Eigen::MatrixXd> hessian) const;

  EquationSystem system_;
  ModelInfo info_;
  expr::ExpressionProgram dynamics_program_;
  std::optional<expr::ExpressionProgram> steady_program_;
};

}  // namespace hps::mpc
