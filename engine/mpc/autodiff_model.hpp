#pragma once

#include <memory>
#include <optional>
#include <utility>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "hps/mpc/model.hpp"
#include "hps/expression/second_order_scalar.hpp"

namespace hps::mpc {

// Wraps a ModelDefinition as a run-time Model. First derivatives come from
// Eigen's forward-mode AutoDiff over (x, u); second derivatives from forward
// mode to second order (SecondOrderScalar). No derivative of a model is
// written by hand anywhere.
template <ModelDefinition M>
class AutoDiffModel final : public Model {
 public:
  static constexpr int nx = M::nx, nu = M::nu, ntheta = M::ntheta, nz = M::nx + M::nu;

  explicit AutoDiffModel(M definition = M{}) : definition_(std::move(definition)), info_(definition_.info()) {}

  const M& definition() const { return definition_; }
  const ModelInfo& info() const override { return info_; }

  void dynamics(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f) const override {
    f = definition_.template dynamics<double>(Vec<double, nx>(x), Vec<double, nu>(u), Vec<double, ntheta>(theta));
  }

  void linearize(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                 const Eigen::Ref<const Eigen::VectorXd>& theta, Eigen::Ref<Eigen::VectorXd> f,
                 Eigen::Ref<Eigen::MatrixXd> fx, Eigen::Ref<Eigen::MatrixXd> fu) const override {
    using Derivatives = Eigen::Matrix<double, nz, 1>;
    using Ad = Eigen::AutoDiffScalar<Derivatives>;
    Vec<Ad, nx> xa;
    Vec<Ad, nu> ua;
    Vec<Ad, ntheta> ta;
    for (int i = 0; i < nx; ++i) xa(i) = Ad(x(i), Derivatives::Unit(i));
    for (int i = 0; i < nu; ++i) ua(i) = Ad(u(i), Derivatives::Unit(nx + i));
    for (int i = 0; i < ntheta; ++i) ta(i) = Ad(theta(i), Derivatives::Zero());
    const Vec<Ad, nx> fa = definition_.template dynamics<Ad>(xa, ua, ta);
    for (int i = 0; i < nx; ++i) {
      f(i) = fa(i).value();
      fx.row(i) = fa(i).derivatives().template head<nx>().transpose();
      fu.row(i) = fa(i).derivatives().template tail<nu>().transpose();
    }
  }

  void weighted_hessian(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                        const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& mu,
                        Eigen::Ref<Eigen::MatrixXd> hessian) const override {
    using Jet = expr::SecondOrderScalar<nz>;
    Vec<Jet, nx> xa;
    Vec<Jet, nu> ua;
    Vec<Jet, ntheta> ta;
    for (int i = 0; i < nx; ++i) xa(i) = Jet::variable(x(i), i);
    for (int i = 0; i < nu; ++i) ua(i) = Jet::variable(u(i), nx + i);
    for (int i = 0; i < ntheta; ++i) ta(i) = Jet(theta(i));
    const Vec<Jet, nx> fa = definition_.template dynamics<Jet>(xa, ua, ta);
    expr::write_weighted_hessian<nz>(nx, mu, [&](int k) { return &fa(k); }, hessian);
  }

  std::optional<Eigen::VectorXd> closed_form_steady_input(
      const Eigen::Ref<const Eigen::VectorXd>& theta) const override {
    if constexpr (HasClosedFormSteadyInput<M>) {
      return Eigen::VectorXd(definition_.steady_input(Vec<double, ntheta>(theta)));
    } else {
      return std::nullopt;
    }
  }

 private:
  M definition_;
  ModelInfo info_;
};

template <ModelDefinition M>
std::shared_ptr<const Model> make_model(M definition = M{}) {
  return std::make_shared<AutoDiffModel<M>>(std::move(definition));
}

}  // namespace hps::mpc
