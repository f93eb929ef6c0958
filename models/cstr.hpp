#pragma once

#include <cmath>

#include "hps/mpc/model.hpp"

namespace hps::models {

// Irreversible exothermic A → B in a continuous stirred tank reactor (the
// paper's Example 1, Mhaskar / El-Farra / Christofides parameter set; see
// docs/scenarios.md, "Scenario 1: CSTR (paper Example 1)"). Time unit:
// minutes. States (CA, T); inputs u1 = CA0 − CA0s (kmol/m³) and u2 = Q, the
// heat input in kJ/s (hence the factor 60 in the minute-based energy
// balance). Uncertain parameters θ = (k0, ΔH).
struct Cstr {
  static constexpr int nx = 2, nu = 2, ntheta = 2;

  double flow = 0.1;                 // F, m³/min
  double volume = 0.1;               // V, m³
  double gas_constant = 8.314;       // R, kJ/(kmol·K)
  double feed_concentration = 1.0;   // CA0s, kmol/m³
  double feed_temperature = 310.0;   // TA0, K
  double activation_energy = 8.314e4;  // E, kJ/kmol
  double heat_capacity = 0.239;      // cp, kJ/(kg·K)
  double density = 1000.0;           // ρ, kg/m³
  // The unstable (middle) steady state at u = 0 and nominal θ.
  double target_concentration = 0.5733662365;  // CA_s, kmol/m³
  double target_temperature = 395.3267526968;  // T_s, K

  mpc::ModelInfo info() const {
    return {
        .name = "cstr",
        .description = "CSTR, irreversible exothermic A -> B (paper Example 1)",
        .time_unit = "min",
        .state_names = {"CA", "T"},
        .state_units = {"kmol/m^3", "K"},
        .input_names = {"u1", "u2"},
        .input_units = {"kmol/m^3", "kJ/s"},
        .parameter_names = {"k0", "dH"},
        .parameter_units = {"1/min", "kJ/kmol"},
        .nominal_parameters = Eigen::Vector2d(7.2e10, -4.78e4),
        .target_state = Eigen::Vector2d(target_concentration, target_temperature),
        .state_lower = Eigen::Vector2d(-1.0, -100.0),
        .state_upper = Eigen::Vector2d(1.0, 100.0),
        .input_lower = Eigen::Vector2d(-1.0, -92.0),
        .input_upper = Eigen::Vector2d(1.0, 92.0),
    };
  }

  template <class S>
  mpc::Vec<S, 2> dynamics(const mpc::Vec<S, 2>& x, const mpc::Vec<S, 2>& u, const mpc::Vec<S, 2>& theta) const {
    using std::exp;
    const S& ca = x(0);
    const S& t = x(1);
    const S& k0 = theta(0);
    const S& dh = theta(1);
    const double dilution = flow / volume;
    const S rate = k0 * exp(-activation_energy / (gas_constant * t)) * ca;
    mpc::Vec<S, 2> f;
    f(0) = dilution * (feed_concentration + u(0) - ca) - rate;
    f(1) = dilution * (feed_temperature - t) - dh / (density * heat_capacity) * rate +
           60.0 / (density * heat_capacity * volume) * u(1);
    return f;
  }

  // The model is input-affine with a constant, invertible input matrix, so
  // u_s(θ) = −B⁻¹ F(target, 0, θ) exactly.
  Eigen::Vector2d steady_input(const Eigen::Vector2d& theta) const {
    const Eigen::Vector2d drift = dynamics<double>(Eigen::Vector2d(target_concentration, target_temperature),
                                                   Eigen::Vector2d::Zero(), theta);
    const Eigen::Vector2d input_gain(flow / volume, 60.0 / (density * heat_capacity * volume));
    return -drift.cwiseQuotient(input_gain);
  }
};

}  // namespace hps::models
