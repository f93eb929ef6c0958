#pragma once

#include <memory>
#include <vector>

#include <boost/numeric/odeint.hpp>
#include <Eigen/Dense>

#include "hps/mpc/model.hpp"
#include "hps/mpc/plant_watch.hpp"

namespace hps::mpc {

// The simulated plant: the model's ODE integrated accurately (Boost.Odeint's
// error-controlled Dormand–Prince 5(4)) over one sample interval with the
// input held constant (zero-order hold). One per worker; reuses its buffers.
class Plant {
 public:
  Plant(std::shared_ptr<const Model> model, double tolerance);

  // Advances the deviation state x from t to t + dt under the input u.
  // Throws std::runtime_error when the state stops being finite.
  // u and θ are views (a column of the loop's input history needs no copy).
  void advance(Eigen::Ref<Eigen::VectorXd> x, const Eigen::Ref<const Eigen::VectorXd>& u,
               const Eigen::Ref<const Eigen::VectorXd>& theta, double dt);

  // advance, also returning the watched state's extremum over the interval's
  // loop times [t_start, t_end] (≈ t_start + dt) inside [watch.from, watch.to],
  // taken at every accepted step of the integrator and, with
  // watch.interpolate, between them. The state reached is advance's, bit for
  // bit: the watch only observes the same steps. watch.state < nx.
  WatchedExtremum advance_watching(Eigen::Ref<Eigen::VectorXd> x, const Eigen::Ref<const Eigen::VectorXd>& u,
                                   const Eigen::Ref<const Eigen::VectorXd>& theta, double dt, double t_start,
                                   double t_end, const PlantWatch& watch);

 private:
  using State = std::vector<double>;
  using Stepper = boost::numeric::odeint::runge_kutta_dopri5<State>;
  using Controlled = boost::numeric::odeint::controlled_runge_kutta<Stepper>;

  std::shared_ptr<const Model> model_;
  Controlled stepper_;
  State state_;
  Eigen::VectorXd absolute_, rate_;
  // The watch's: the previous accepted point, its derivative and the current
  // point's, and an interpolated state.
  State previous_, previous_rate_, current_rate_, interpolated_;
};

}  // namespace hps::mpc
