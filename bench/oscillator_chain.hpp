#pragma once

// A benchmark plant whose size is a parameter: m Van der Pol oscillators in a
// chain, neighbours coupled by springs, each driven by its own input, so that
// nx = 2 m and nu = m. With m = 1 and no coupling it is the paper's Van der
// Pol system (models/van_der_pol.hpp). θ = (A, B) perturbs every stiffness
// and every damping together, as A and B do there. The origin is an unstable
// equilibrium at u = 0 for every θ (the (1 − x²) ẋ term pumps energy in).

#include <string>

#include "hps/mpc/model.hpp"

namespace hps::bench {

template <int M>
struct OscillatorChain {
  static constexpr int nx = 2 * M, nu = M, ntheta = 2;
  static constexpr double coupling = 0.5;  // spring between neighbours

  mpc::ModelInfo info() const {
    mpc::ModelInfo i;
    i.name = "oscillator_chain_" + std::to_string(M);
    i.description = std::to_string(M) + " coupled Van der Pol oscillators (benchmark plant)";
    i.time_unit = "s";
    for (int k = 0; k < M; ++k) {
      i.state_names.push_back("x" + std::to_string(k));
      i.state_names.push_back("v" + std::to_string(k));
      i.state_units.insert(i.state_units.end(), {"-", "-"});
      i.input_names.push_back("u" + std::to_string(k));
      i.input_units.push_back("-");
    }
    i.parameter_names = {"A", "B"};
    i.parameter_units = {"-", "-"};
    i.nominal_parameters = Eigen::Vector2d::Zero();
    i.target_state = Eigen::VectorXd::Zero(nx);
    i.state_lower = Eigen::VectorXd::Constant(nx, -100.0);
    i.state_upper = Eigen::VectorXd::Constant(nx, 100.0);
    i.input_lower = Eigen::VectorXd::Constant(nu, -100.0);
    i.input_upper = Eigen::VectorXd::Constant(nu, 100.0);
    return i;
  }

  template <class S>
  mpc::Vec<S, nx> dynamics(const mpc::Vec<S, nx>& x, const mpc::Vec<S, nu>& u, const mpc::Vec<S, 2>& theta) const {
    const S stiffness = 1.0 + theta(0), damping = 1.0 + theta(1);
    mpc::Vec<S, nx> f;
    for (int k = 0; k < M; ++k) {
      const S position = stiffness * x(2 * k), velocity = x(2 * k + 1);
      S spring = S(0.0);
      if (k > 0) spring += coupling * (x(2 * k - 2) - x(2 * k));
      if (k + 1 < M) spring += coupling * (x(2 * k + 2) - x(2 * k));
      f(2 * k) = damping * velocity;
      f(2 * k + 1) = -position + spring + u(k) + (1.0 - position * position) * damping * velocity;
    }
    return f;
  }

  Eigen::Matrix<double, nu, 1> steady_input(const Eigen::Vector2d&) const { return Eigen::Matrix<double, nu, 1>::Zero(); }
};

}  // namespace hps::bench
