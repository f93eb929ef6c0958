#include "hps/mpc/plant.hpp"

#include <stdexcept>

#include <boost/ref.hpp>
#include <utility>

namespace hps::mpc {

namespace odeint = boost::numeric::odeint;

Plant::Plant(std::shared_ptr<const Model> model, double tolerance)
    : model_(std::move(model)),
      stepper_(odeint::make_controlled(tolerance, tolerance, Stepper())),
      state_(model_->nx()),
      absolute_(model_->nx()),
      rate_(model_->nx()) {}

void Plant::advance(Eigen::Ref<Eigen::VectorXd> x, const Eigen::Ref<const Eigen::VectorXd>& u,
                    const Eigen::Ref<const Eigen::VectorXd>& theta, double dt) {
  const Eigen::VectorXd& target = model_->info().target_state;
  const auto rhs = [&](const State& s, State& dsdt, double /*t*/) {
    absolute_ = target + Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
    model_->dynamics(absolute_, u, theta, rate_);
    Eigen::Map<Eigen::VectorXd>(dsdt.data(), static_cast<Eigen::Index>(dsdt.size())) = rate_;
  };
  Eigen::Map<Eigen::VectorXd>(state_.data(), x.size()) = x;
  // The FSAL stepper keeps the last derivative; the input has just changed,
  // so it must be recomputed (and results must not depend on history).
  stepper_.reset();
  // By reference: odeint's integrate functions take the stepper by value, and
  // a copy per interval would copy (allocate) its five state buffers.
  odeint::integrate_adaptive(boost::ref(stepper_), rhs, state_, 0.0, dt, dt / 20.0);
  x = Eigen::Map<const Eigen::VectorXd>(state_.data(), x.size());
  if (!x.allFinite()) throw std::runtime_error("the plant state is no longer finite");
}

}  // namespace hps::mpc
