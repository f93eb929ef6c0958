#pragma once

#include <cmath>

#include "hps/mpc/model.hpp"

namespace hps::models {

// An inverted pendulum on a cart: the cart–pole benchmark of Barto, Sutton &
// Anderson (1983), "Neuronlike adaptive elements that can solve difficult
// learning control problems", IEEE Trans. SMC 13(5), with its numbers (cart
// 1.0 kg, pole 0.1 kg, pole half-length 0.5 m, g = 9.8 m/s², cart friction
// 0.0005, pole friction 0.000002, force magnitude 10 N, track ±2.4 m, failure
// beyond ±12°), and the equations of motion with friction as corrected by
// R. V. Florian (2007), "Correct equations for the dynamics of the cart-pole
// system" (Center for Cognitive and Neural Studies, Romania): the cart's
// Coulomb friction is μ_c times the normal force N_c of the track, not μ_c
// alone. Time unit: s. See docs/scenarios.md, "Scenario 3: cart–pole".
//
// hps's two readings, both because the SQP needs smooth dynamics:
//  - Florian's sgn(N_c ẋ) is taken with N_c > 0 (the cart presses on its
//    track, true for any state this MPC visits: N_c ≈ 10.8 N near upright),
//    so it is sgn(ẋ);
//  - sgn(ẋ) is smoothed to tanh(ẋ/ε) with ε = 0.01 m/s: Coulomb friction
//    above 1 cm/s, viscous (μ_c N_c/ε, ≈ 0.54 N·s/m nominal) below.
//
// States (cart position x, cart velocity ẋ, pole angle φ from upright,
// positive in the +x direction, angular velocity φ̇); input the force F on the
// cart (N). θ = (m_p, μ_c, m_c, l, μ_p): the first two are the study's
// uncertain ones, the others selectable in a scenario file.
struct CartPole {
  static constexpr int nx = 4, nu = 1, ntheta = 5;

  double gravity = 9.8;               // g, m/s² (Barto et al.)
  double friction_smoothing = 0.01;   // ε of tanh(ẋ/ε), m/s (hps's choice)

  mpc::ModelInfo info() const {
    return {
        .name = "cart_pole",
        .description = "Cart-pole (Barto, Sutton & Anderson 1983; friction as corrected by Florian 2007)",
        .time_unit = "s",
        .state_names = {"x", "v", "phi", "omega"},
        .state_units = {"m", "m/s", "rad", "rad/s"},
        .input_names = {"F"},
        .input_units = {"N"},
        .parameter_names = {"mp", "muc", "mc", "l", "mup"},
        .parameter_units = {"kg", "-", "kg", "m", "N m s"},
        // Barto et al.: pole mass 0.1 kg, cart friction 0.0005, cart mass
        // 1.0 kg, pole half-length 0.5 m, pole friction 0.000002.
        .nominal_parameters = (Eigen::VectorXd(5) << 0.1, 0.0005, 1.0, 0.5, 0.000002).finished(),
        .target_state = Eigen::Vector4d::Zero(),  // upright, cart at the track's centre, at rest
        // Barto et al.'s failure limits: track ±2.4 m, pole ±12° (0.2094 rad);
        // the velocities are not limited there, ±10 is far outside what a
        // 10 N push reaches.
        .state_lower = Eigen::Vector4d(-2.4, -10.0, -0.20943951023931953, -10.0),
        .state_upper = Eigen::Vector4d(2.4, 10.0, 0.20943951023931953, 10.0),
        .input_lower = Eigen::VectorXd::Constant(1, -10.0),  // Barto et al.'s ±10 N
        .input_upper = Eigen::VectorXd::Constant(1, 10.0),
    };
  }

  template <class S>
  mpc::Vec<S, 4> dynamics(const mpc::Vec<S, 4>& x, const mpc::Vec<S, 1>& u, const mpc::Vec<S, 5>& theta) const {
    using std::cos;
    using std::sin;
    using std::tanh;
    const S& v = x(1);
    const S& phi = x(2);
    const S& omega = x(3);
    const S& force = u(0);
    const S& mp = theta(0);
    const S& muc = theta(1);
    const S& mc = theta(2);
    const S& l = theta(3);
    const S& mup = theta(4);
    const S total = mc + mp;
    const S s = sin(phi);
    const S c = cos(phi);
    const S direction = tanh(v / friction_smoothing);  // smooth sgn(ẋ)
    // Florian (2007), cart friction μ_c N_c sgn(ẋ): angular acceleration first,
    // then the normal force, then the cart's acceleration.
    const S alpha = (gravity * s +
                     c * ((-force - mp * l * omega * omega * (s + muc * direction * c)) / total +
                          muc * gravity * direction) -
                     mup * omega / (mp * l)) /
                    (l * (4.0 / 3.0 - mp * c / total * (c - muc * direction)));
    const S normal = total * gravity - mp * l * (alpha * s + omega * omega * c);
    mpc::Vec<S, 4> f;
    f(0) = v;
    f(1) = (force + mp * l * (omega * omega * s - alpha * c) - muc * normal * direction) / total;
    f(2) = omega;
    f(3) = alpha;
    return f;
  }

  // The upright cart at rest is an equilibrium at F = 0 for every θ.
  Eigen::Matrix<double, 1, 1> steady_input(const Eigen::Matrix<double, 5, 1>&) const {
    return Eigen::Matrix<double, 1, 1>::Zero();
  }
};

}  // namespace hps::models
