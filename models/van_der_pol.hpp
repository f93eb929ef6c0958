#pragma once

#include "hps/mpc/model.hpp"

namespace hps::models {

// The paper's Example 2, a Van der Pol oscillator with uncertain stiffness A
// and damping B; with A = B = 0 it is the classic ẍ − (1 − x²)ẋ + x = u
// (hps restores the minus signs the paper's text lost: docs/scenarios.md,
// "Readings chosen"). Time unit: s.
struct VanDerPol {
  static constexpr int nx = 2, nu = 1, ntheta = 2;

  mpc::ModelInfo info() const {
    return {
        .name = "van_der_pol",
        .description = "Van der Pol-type oscillator with uncertain A, B (paper Example 2)",
        .time_unit = "s",
        .state_names = {"x1", "x2"},
        .state_units = {"-", "-"},
        .input_names = {"u"},
        .input_units = {"-"},
        .parameter_names = {"A", "B"},
        .parameter_units = {"-", "-"},
        .nominal_parameters = Eigen::Vector2d::Zero(),
        .target_state = Eigen::Vector2d::Zero(),
        .state_lower = Eigen::Vector2d(-100.0, -100.0),
        .state_upper = Eigen::Vector2d(100.0, 100.0),
        .input_lower = Eigen::VectorXd::Constant(1, -100.0),
        .input_upper = Eigen::VectorXd::Constant(1, 100.0),
    };
  }

  template <class S>
  mpc::Vec<S, 2> dynamics(const mpc::Vec<S, 2>& x, const mpc::Vec<S, 1>& u, const mpc::Vec<S, 2>& theta) const {
    const S stiffness = 1.0 + theta(0);
    const S damping = 1.0 + theta(1);
    const S position = stiffness * x(0);
    mpc::Vec<S, 2> f;
    f(0) = damping * x(1);
    f(1) = -position + u(0) + (1.0 - position * position) * damping * x(1);
    return f;
  }

  // The origin is an equilibrium for every θ at u = 0.
  Eigen::Matrix<double, 1, 1> steady_input(const Eigen::Vector2d&) const { return Eigen::Matrix<double, 1, 1>::Zero(); }
};

}  // namespace hps::models
