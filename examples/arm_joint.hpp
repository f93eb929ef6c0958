#pragma once

#include <cmath>

#include <hps/mpc/model.hpp>

// A plant of the user's own, outside hps: one joint of a robot arm, a rigid
// link of mass M and length l swinging in the vertical plane, with a point
// payload m at its tip, driven by a torque motor against viscous friction b.
// The MPC lifts it from hanging (φ = 0) to 45°. The payload and the friction
// are uncertain; the holding torque at 45° depends on the payload.
//   φ̇ = ω
//   ω̇ = (τ − b ω − g l (M/2 + m) sin φ) / ((M/3 + m) l²)
// examples/arm_joint_equations.toml is the same plant as equations.
struct ArmJoint {
  static constexpr int nx = 2, nu = 1, ntheta = 2;
  static constexpr double link_mass = 1.0;  // M, kg
  static constexpr double length = 0.5;     // l, m
  static constexpr double gravity = 9.81;   // g, m/s^2
  static constexpr double target_angle = 0.7853981633974483;  // π/4 rad

  hps::mpc::ModelInfo info() const {
    return {
        .name = "arm_joint",
        .description = "robot arm joint with uncertain payload and friction (hps example)",
        .time_unit = "s",
        .state_names = {"phi", "omega"},
        .state_units = {"rad", "rad/s"},
        .input_names = {"tau"},
        .input_units = {"N m"},
        .parameter_names = {"m", "b"},
        .parameter_units = {"kg", "N m s/rad"},
        .nominal_parameters = Eigen::Vector2d(0.5, 0.1),
        .target_state = Eigen::Vector2d(target_angle, 0.0),
        .state_lower = Eigen::Vector2d(-4.0, -20.0),
        .state_upper = Eigen::Vector2d(4.0, 20.0),
        .input_lower = Eigen::VectorXd::Constant(1, -8.0),
        .input_upper = Eigen::VectorXd::Constant(1, 8.0),
    };
  }

  template <class S>
  hps::mpc::Vec<S, 2> dynamics(const hps::mpc::Vec<S, 2>& x, const hps::mpc::Vec<S, 1>& u,
                               const hps::mpc::Vec<S, 2>& theta) const {
    using std::sin;
    const S payload = theta(0);
    const S friction = theta(1);
    const S inertia = (link_mass / 3.0 + payload) * (length * length);
    const S gravity_torque = gravity * length * (link_mass / 2.0 + payload) * sin(x(0));
    hps::mpc::Vec<S, 2> f;
    f(0) = x(1);
    f(1) = (u(0) - friction * x(1) - gravity_torque) / inertia;
    return f;
  }

  // The torque that holds the link at the target: it carries the payload.
  Eigen::Matrix<double, 1, 1> steady_input(const Eigen::Vector2d& theta) const {
    return Eigen::Matrix<double, 1, 1>::Constant(gravity * length * (link_mass / 2.0 + theta(0)) * std::sin(target_angle));
  }
};
