#include "hps/mpc/plant.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

#include <boost/math/tools/minima.hpp>
#include <boost/ref.hpp>

// Plant::advance_watching: the plant's own steps, observed for the extremum
// of one state between the sample instants (plant_watch.hpp).

namespace hps::mpc {

namespace odeint = boost::numeric::odeint;

WatchedExtremum Plant::advance_watching(Eigen::Ref<Eigen::VectorXd> x, const Eigen::Ref<const Eigen::VectorXd>& u,
                                        const Eigen::Ref<const Eigen::VectorXd>& theta, double dt, double t_start,
                                        double t_end, const PlantWatch& watch) {
  if (watch.state < 0 || watch.state >= x.size()) throw std::invalid_argument("Plant: the watched state is not a state");
  const Eigen::VectorXd& target = model_->info().target_state;
  const auto rhs = [&](const State& s, State& dsdt, double /*t*/) {
    absolute_ = target + Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
    model_->dynamics(absolute_, u, theta, rate_);
    Eigen::Map<Eigen::VectorXd>(dsdt.data(), static_cast<Eigen::Index>(dsdt.size())) = rate_;
  };
  const auto n = static_cast<std::size_t>(x.size());
  previous_.resize(n);
  previous_rate_.resize(n);
  current_rate_.resize(n);
  interpolated_.resize(n);
  const auto i = static_cast<std::size_t>(watch.state);
  const double sign = watch.maximum ? 1.0 : -1.0;
  const double lo = std::max(watch.from, t_start), hi = std::min(watch.to, t_end);
  // Loop time of integrator time τ ∈ [0, dt]; the last point is the interval's end.
  const auto loop_time = [&](double tau) {
    return dt - tau <= 64.0 * std::numeric_limits<double>::epsilon() * dt ? t_end : t_start + tau;
  };
  WatchedExtremum best;
  double best_signed = -std::numeric_limits<double>::infinity();
  const auto consider = [&](double value, double t) {
    if (sign * value > best_signed) {
      best_signed = sign * value;
      best = {value, t};
    }
  };
  double previous_tau = 0.0;
  bool first = true;
  // The step from previous_tau to tau (its stages still in the stepper):
  // the interpolant at integrator time s, for the watched state.
  const auto interpolant = [&](const State& s_now, double tau, double s) {
    stepper_.stepper().calc_state(s, interpolated_, previous_, previous_rate_, previous_tau, s_now, current_rate_, tau);
    return interpolated_[i];
  };
  const auto observe = [&](const State& s, double tau) {
    if (watch.interpolate) rhs(s, current_rate_, tau);
    const double t = loop_time(tau);
    if (!first && watch.interpolate) {
      const double t_prev = loop_time(previous_tau);
      const double a = std::max(lo, t_prev), b = std::min(hi, t);
      if (a <= b) {
        const auto at = [&](double loop_t) { return interpolant(s, tau, previous_tau + (loop_t - t_prev)); };
        // A window edge inside the step: the interpolant there counts.
        const double va = a > t_prev ? at(a) : previous_[i];
        const double vb = b < t ? at(b) : s[i];
        if (a > t_prev) consider(va, a);
        if (b < t) consider(vb, b);
        const double mid = 0.5 * (a + b);
        const bool turns = sign * previous_rate_[i] > 0.0 && sign * current_rate_[i] < 0.0;
        if (b > a && (turns || sign * at(mid) > std::max(sign * va, sign * vb))) {
          std::uintmax_t iterations = 60;
          const auto [where, value] = boost::math::tools::brent_find_minima(
              [&](double loop_t) { return -sign * at(loop_t); }, a, b, 26, iterations);
          consider(-sign * value, where);
        }
      }
    }
    if (t >= lo && t <= hi) consider(s[i], t);
    previous_ = s;
    std::swap(previous_rate_, current_rate_);
    previous_tau = tau;
    first = false;
  };
  Eigen::Map<Eigen::VectorXd>(state_.data(), x.size()) = x;
  stepper_.reset();
  // The same call as advance's, with an observer: the same accepted steps.
  odeint::integrate_adaptive(boost::ref(stepper_), rhs, state_, 0.0, dt, dt / 20.0, boost::ref(observe));
  x = Eigen::Map<const Eigen::VectorXd>(state_.data(), x.size());
  if (!x.allFinite()) throw std::runtime_error("the plant state is no longer finite");
  return best;
}

}  // namespace hps::mpc
