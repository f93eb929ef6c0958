#pragma once

#include <concepts>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace hps::mpc {

template <class S, int n>
using Vec = Eigen::Matrix<S, n, 1>;

// What a model says about itself: names and units for reports, the nominal
// parameters, the target (the state the controller steers to, in absolute
// coordinates) and default bounds. States are bounded in deviation coordinates
// x - target; inputs in absolute terms (docs/nlp.md, "Coordinates and
// bounds").
struct ModelInfo {
  std::string name;
  std::string description;
  std::string time_unit;
  std::vector<std::string> state_names, state_units;
  std::vector<std::string> input_names, input_units;
  std::vector<std::string> parameter_names, parameter_units;
  Eigen::VectorXd nominal_parameters;
  Eigen::VectorXd target_state;
  Eigen::VectorXd state_lower, state_upper;
  Eigen::VectorXd input_lower, input_upper;

  int nx() const { return static_cast<int>(state_names.size()); }
  int nu() const { return static_cast<int>(input_names.size()); }
  int ntheta() const { return static_cast<int>(parameter_names.size()); }
  // Index of a parameter by name, or -1.
  int parameter_index(const std::string& parameter) const;
};

// A model definition: plain data plus one templated right-hand side, written
// once for every scalar type so that Jacobians (Eigen's AutoDiff) and
// Hessians (SecondOrderScalar) come from automatic differentiation.
template <class M>
concept ModelDefinition = requires(const M& m, const Vec<double, M::nx>& x, const Vec<double, M::nu>& u,
                                   const Vec<double, M::ntheta>& theta) {
  { M::nx } -> std::convertible_to<int>;
  { M::nu } -> std::convertible_to<int>;
  { M::ntheta } -> std::convertible_to<int>;
  { m.info() } -> std::convertible_to<ModelInfo>;
  { m.template dynamics<double>(x, u, theta) } -> std::convertible_to<Vec<double, M::nx>>;
};

// A definition may give its steady input u_s(θ) (F(target, u_s, θ) = 0) in
// closed form; otherwise hps finds it by Newton on the AD Jacobian.
template <class M>
concept HasClosedFormSteadyInput = requires(const M& m, const Vec<double, M::ntheta>& theta) {
  { m.steady_input(theta) } -> std::convertible_to<Vec<double, M::nu>>;
};

// The run-time face of a model, as the MPC, the plant and the UQ engine use it.
// Coordinates are absolute here; the transcription adds the target itself.
class Model {
 public:
  virtual ~Model() = default;

  virtual const ModelInfo& info() const = 0;
  int nx() const { return info().nx(); }
  int nu() const { return info().nu(); }
  int ntheta() const { return info().ntheta(); }

  // f = F(x, u, θ).
  virtual void dynamics(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f) const = 0;

  // f = F and its Jacobians fx = ∂F/∂x (nx × nx), fu = ∂F/∂u (nx × nu).
  virtual void linearize(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                         const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f,
                         Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const = 0;

  // hessian = ∇²_(x,u) (μᵀF), (nx+nu) × (nx+nu), variables ordered (x, u).
  virtual void weighted_hessian(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                                const Eigen::Ref<const Eigen::VectorXd>& theta,
                                const Eigen::Ref<const Eigen::VectorXd>& mu,
                                Eigen::Ref<Eigen::MatrixXd> hessian) const = 0;

  // The steady input in closed form, if the definition provides one.
  virtual std::optional<Eigen::VectorXd> closed_form_steady_input(const Eigen::Ref<const Eigen::VectorXd>& theta) const = 0;
};

}  // namespace hps::mpc
