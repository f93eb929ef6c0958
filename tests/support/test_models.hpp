#pragma once

// Small models for tests: a linear plant whose closed forms are known, and
// models that fail on purpose.

#include <cmath>
#include <stdexcept>

#include "hps/mpc/model.hpp"

namespace hps::testing {

// ẋ = A(θ) x + B u with A = [[0, 1], [−θ, −0.5]], B = [0, 1]ᵀ: a damped
// oscillator with stiffness θ. Target 0, steady input 0.
struct LinearOscillator {
  static constexpr int nx = 2, nu = 1, ntheta = 1;
  mpc::ModelInfo info() const {
    return {.name = "linear_oscillator",
            .description = "linear damped oscillator",
            .time_unit = "s",
            .state_names = {"p", "v"},
            .state_units = {"m", "m/s"},
            .input_names = {"f"},
            .input_units = {"N"},
            .parameter_names = {"stiffness"},
            .parameter_units = {"N/m"},
            .nominal_parameters = Eigen::VectorXd::Constant(1, 1.0),
            .target_state = Eigen::Vector2d::Zero(),
            .state_lower = Eigen::Vector2d(-10.0, -10.0),
            .state_upper = Eigen::Vector2d(10.0, 10.0),
            .input_lower = Eigen::VectorXd::Constant(1, -10.0),
            .input_upper = Eigen::VectorXd::Constant(1, 10.0)};
  }
  template <class S>
  mpc::Vec<S, 2> dynamics(const mpc::Vec<S, 2>& x, const mpc::Vec<S, 1>& u, const mpc::Vec<S, 1>& theta) const {
    mpc::Vec<S, 2> f;
    f(0) = x(1);
    f(1) = -theta(0) * x(0) - 0.5 * x(1) + u(0);
    return f;
  }
};

// The CSTR equations without the closed-form steady input, so that the
// Newton path of find_steady_input is exercised.
template <class Base>
struct WithoutClosedFormSteadyInput {
  static constexpr int nx = Base::nx, nu = Base::nu, ntheta = Base::ntheta;
  Base base;
  mpc::ModelInfo info() const { return base.info(); }
  template <class S>
  mpc::Vec<S, nx> dynamics(const mpc::Vec<S, nx>& x, const mpc::Vec<S, nu>& u, const mpc::Vec<S, ntheta>& th) const {
    return base.template dynamics<S>(x, u, th);
  }
};

// A plant whose right-hand side throws (or returns NaN) when θ exceeds a
// threshold: failure injection for the closed loop and the UQ engine.
template <class Base>
struct FailingAbove {
  static constexpr int nx = Base::nx, nu = Base::nu, ntheta = Base::ntheta;
  Base base;
  int parameter = 0;
  double threshold = 0.0;
  bool throw_instead_of_nan = true;
  mpc::ModelInfo info() const { return base.info(); }
  template <class S>
  mpc::Vec<S, nx> dynamics(const mpc::Vec<S, nx>& x, const mpc::Vec<S, nu>& u, const mpc::Vec<S, ntheta>& th) const {
    mpc::Vec<S, nx> f = base.template dynamics<S>(x, u, th);
    if (value_of(th(parameter)) > threshold) {
      if (throw_instead_of_nan) throw std::runtime_error("injected model failure");
      f(0) = S(std::nan(""));
    }
    return f;
  }
  static double value_of(double v) { return v; }
  template <class T>
  static double value_of(const T& v) { return value_of(v.value()); }
};

// ẋ = A x + u + e θ, A = [[0, 1], [−2, −1]], e = (1, 0.5): the steady input
// u_s(θ) = −eθ absorbs θ entirely, so in deviation coordinates every θ sees
// the same MPC problem. The closed loop is then exactly linear in θ: x(t)
// does not depend on θ and u(t) = u(t; θ̄) − e(θ − θ̄).
struct ShiftedLinear {
  static constexpr int nx = 2, nu = 2, ntheta = 1;
  static Eigen::Vector2d disturbance() { return {1.0, 0.5}; }
  mpc::ModelInfo info() const {
    return {.name = "shifted_linear",
            .description = "linear plant with an additive parametric offset",
            .time_unit = "s",
            .state_names = {"p", "v"},
            .state_units = {"m", "m/s"},
            .input_names = {"f1", "f2"},
            .input_units = {"N", "N"},
            .parameter_names = {"offset"},
            .parameter_units = {"N"},
            .nominal_parameters = Eigen::VectorXd::Constant(1, 0.0),
            .target_state = Eigen::Vector2d::Zero(),
            .state_lower = Eigen::Vector2d(-10.0, -10.0),
            .state_upper = Eigen::Vector2d(10.0, 10.0),
            .input_lower = Eigen::Vector2d(-10.0, -10.0),
            .input_upper = Eigen::Vector2d(10.0, 10.0)};
  }
  template <class S>
  mpc::Vec<S, 2> dynamics(const mpc::Vec<S, 2>& x, const mpc::Vec<S, 2>& u, const mpc::Vec<S, 1>& theta) const {
    mpc::Vec<S, 2> f;
    f(0) = x(1) + u(0) + 1.0 * theta(0);
    f(1) = -2.0 * x(0) - x(1) + u(1) + 0.5 * theta(0);
    return f;
  }
};

}  // namespace hps::testing
