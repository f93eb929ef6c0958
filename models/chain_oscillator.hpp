#pragma once

#include <string>

#include "hps/mpc/model.hpp"

namespace hps::models {

// What the chain plants (oscillator_chain.hpp, long_oscillator_chain.hpp)
// share: the names of m oscillators' states and inputs, and the rates of one
// oscillator k of the chain, coupled by springs to its neighbours:
//   ẋ_k = b v_k,
//   v̇_k = −a x_k + c_left (x_{k−1} − x_k) + c_right (x_{k+1} − x_k) + g u_k + mu (1 − a² x_k²) b v_k,
// a spring only where the neighbour exists.

inline void name_chain_oscillators(mpc::ModelInfo& info, int oscillators) {
  for (int k = 0; k < oscillators; ++k) {
    const std::string n = std::to_string(k);
    info.state_names.insert(info.state_names.end(), {"x" + n, "v" + n});
    info.state_units.insert(info.state_units.end(), {"-", "-"});
    info.input_names.push_back("u" + n);
    info.input_units.push_back("-");
  }
}

template <class S, int nx>
void chain_oscillator_rates(int k, int oscillators, const mpc::Vec<S, nx>& x, const S& u, const S& a, const S& b,
                            const S& g, const S& c_left, const S& c_right, const S& mu, mpc::Vec<S, nx>& f) {
  const S position = x(2 * k), velocity = x(2 * k + 1);
  S spring = S(0.0);
  if (k > 0) spring += c_left * (x(2 * k - 2) - position);
  if (k + 1 < oscillators) spring += c_right * (x(2 * k + 2) - position);
  f(2 * k) = b * velocity;
  f(2 * k + 1) = -a * position + spring + g * u + mu * (1.0 - a * a * position * position) * b * velocity;
}

}  // namespace hps::models
