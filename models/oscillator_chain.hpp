#pragma once

#include <string>

#include "hps/models/chain_oscillator.hpp"
#include "hps/mpc/model.hpp"

namespace hps::models {

// Five Van der Pol oscillators in a chain, neighbours coupled by springs,
// each driven by its own input (nx = 10, nu = 5), with 20 parameters: each
// oscillator's stiffness a_k, damping b_k and input gain g_k, the four
// couplings c_k between neighbours and the common nonlinearity mu (the
// rates in chain_oscillator.hpp).
// The origin is an unstable equilibrium at u = 0 for every θ. Time unit: s.
struct OscillatorChain {
  static constexpr int oscillators = 5;
  static constexpr int nx = 2 * oscillators, nu = oscillators, ntheta = 4 * oscillators;

  mpc::ModelInfo info() const {
    mpc::ModelInfo i;
    i.name = "oscillator_chain";
    i.description = "5 coupled Van der Pol oscillators with 20 parameters (stiffness, damping, gain, coupling, mu)";
    i.time_unit = "s";
    name_chain_oscillators(i, oscillators);
    for (const char* family : {"a", "b", "g"}) {
      for (int k = 0; k < oscillators; ++k) i.parameter_names.push_back(family + std::to_string(k));
    }
    for (int k = 0; k + 1 < oscillators; ++k) i.parameter_names.push_back("c" + std::to_string(k));
    i.parameter_names.push_back("mu");
    i.parameter_units.assign(ntheta, "-");
    i.nominal_parameters = Eigen::VectorXd::Ones(ntheta);
    i.nominal_parameters.segment(3 * oscillators, oscillators - 1).setConstant(0.5);
    i.target_state = Eigen::VectorXd::Zero(nx);
    i.state_lower = Eigen::VectorXd::Constant(nx, -100.0);
    i.state_upper = Eigen::VectorXd::Constant(nx, 100.0);
    i.input_lower = Eigen::VectorXd::Constant(nu, -100.0);
    i.input_upper = Eigen::VectorXd::Constant(nu, 100.0);
    return i;
  }

  template <class S>
  mpc::Vec<S, nx> dynamics(const mpc::Vec<S, nx>& x, const mpc::Vec<S, nu>& u, const mpc::Vec<S, ntheta>& theta) const {
    constexpr int m = oscillators;
    const S mu = theta(4 * m - 1);
    mpc::Vec<S, nx> f;
    const S unused(0.0);  // the missing neighbour's spring at either end
    for (int k = 0; k < m; ++k) {
      const S& c_left = k > 0 ? theta(3 * m + k - 1) : unused;
      const S& c_right = k + 1 < m ? theta(3 * m + k) : unused;
      chain_oscillator_rates(k, m, x, u(k), theta(k), theta(m + k), theta(2 * m + k), c_left, c_right, mu, f);
    }
    return f;
  }

  Eigen::Matrix<double, nu, 1> steady_input(const Eigen::Matrix<double, ntheta, 1>&) const {
    return Eigen::Matrix<double, nu, 1>::Zero();
  }
};

}  // namespace hps::models
