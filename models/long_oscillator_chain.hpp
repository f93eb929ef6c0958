#pragma once

#include <string>

#include "hps/mpc/model.hpp"

namespace hps::models {

// Ten Van der Pol oscillators in a chain, neighbours coupled by springs, each
// driven by its own input (nx = 20, nu = 10): the plant of
// models/oscillator_chain.hpp at twice its length, with five parameters
// shared by the whole chain — the stiffness a, damping b and input gain g of
// every oscillator, the coupling c of every spring and the nonlinearity mu:
//   ẋ_k = b v_k,
//   v̇_k = −a x_k + Σ_neighbours c (x_j − x_k) + g u_k + mu (1 − a² x_k²) b v_k.
// (Per-oscillator parameters, 40 of them, would not fit: the exact Hessian
// runs the dynamics in SecondOrderScalar<30>, and Eigen refuses a fixed-size
// vector of 40 of those on the stack.) The origin is an unstable
// equilibrium at u = 0 for every θ. Time unit: s.
struct LongOscillatorChain {
  static constexpr int oscillators = 10;
  static constexpr int nx = 2 * oscillators, nu = oscillators, ntheta = 5;

  mpc::ModelInfo info() const {
    mpc::ModelInfo i;
    i.name = "oscillator_chain_10";
    i.description = "10 coupled Van der Pol oscillators, 5 shared parameters (stiffness, damping, gain, coupling, mu)";
    i.time_unit = "s";
    for (int k = 0; k < oscillators; ++k) {
      const std::string n = std::to_string(k);
      i.state_names.insert(i.state_names.end(), {"x" + n, "v" + n});
      i.state_units.insert(i.state_units.end(), {"-", "-"});
      i.input_names.push_back("u" + n);
      i.input_units.push_back("-");
    }
    i.parameter_names = {"a", "b", "g", "c", "mu"};
    i.parameter_units.assign(ntheta, "-");
    i.nominal_parameters = Eigen::VectorXd::Ones(ntheta);
    i.nominal_parameters(3) = 0.5;
    i.target_state = Eigen::VectorXd::Zero(nx);
    i.state_lower = Eigen::VectorXd::Constant(nx, -100.0);
    i.state_upper = Eigen::VectorXd::Constant(nx, 100.0);
    i.input_lower = Eigen::VectorXd::Constant(nu, -100.0);
    i.input_upper = Eigen::VectorXd::Constant(nu, 100.0);
    return i;
  }

  template <class S>
  mpc::Vec<S, nx> dynamics(const mpc::Vec<S, nx>& x, const mpc::Vec<S, nu>& u, const mpc::Vec<S, ntheta>& theta) const {
    const S a = theta(0), b = theta(1), g = theta(2), c = theta(3), mu = theta(4);
    mpc::Vec<S, nx> f;
    for (int k = 0; k < oscillators; ++k) {
      const S position = x(2 * k), velocity = x(2 * k + 1);
      S spring = S(0.0);
      if (k > 0) spring += c * (x(2 * k - 2) - position);
      if (k + 1 < oscillators) spring += c * (x(2 * k + 2) - position);
      f(2 * k) = b * velocity;
      f(2 * k + 1) = -a * position + spring + g * u(k) + mu * (1.0 - a * a * position * position) * b * velocity;
    }
    return f;
  }

  Eigen::Matrix<double, nu, 1> steady_input(const Eigen::Matrix<double, ntheta, 1>&) const {
    return Eigen::Matrix<double, nu, 1>::Zero();
  }
};

}  // namespace hps::models
