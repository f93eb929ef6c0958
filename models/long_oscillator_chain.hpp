#pragma once

#include "hps/models/chain_oscillator.hpp"
#include "hps/mpc/model.hpp"

namespace hps::models {

// Ten Van der Pol oscillators in a chain, neighbours coupled by springs, each
// driven by its own input (nx = 20, nu = 10): the plant of
// models/oscillator_chain.hpp at twice its length, with five parameters
// shared by the whole chain — the stiffness a, damping b and input gain g of
// every oscillator, the coupling c of every spring and the nonlinearity mu
// (the rates in chain_oscillator.hpp).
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
    name_chain_oscillators(i, oscillators);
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
    for (int k = 0; k < oscillators; ++k) chain_oscillator_rates(k, oscillators, x, u(k), a, b, g, c, c, mu, f);
    return f;
  }

  Eigen::Matrix<double, nu, 1> steady_input(const Eigen::Matrix<double, ntheta, 1>&) const {
    return Eigen::Matrix<double, nu, 1>::Zero();
  }
};

}  // namespace hps::models
