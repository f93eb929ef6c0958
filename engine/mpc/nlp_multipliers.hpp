#pragma once

#include <cmath>

#include <Eigen/Core>

namespace hps::mpc {

// Lagrange multipliers of the LGL NLP, in the transcription's layout, with
// the sign convention of the QP solver (engine/qp/qp_solution.hpp):
//
//   ∇J + ∇cᵀ·defects + terminal·∇t − bound_lower + bound_upper = 0,
//
// defects free (one per defect row c, node by node), terminal ≥ 0 for the
// row t ≤ 0, bound_lower/bound_upper ≥ 0 per entry of z. All in the NLP's
// scaled units. The controller keeps one set per solve: the guess going in
// (the previous step's, shifted in time; zero on a cold start) and the
// solution coming out. Backends that do not compute multipliers (SLSQP)
// return zero.
struct NlpMultipliers {
  Eigen::VectorXd defects;
  double terminal = 0.0;
  Eigen::VectorXd bound_lower, bound_upper;

  NlpMultipliers() = default;
  NlpMultipliers(int defect_count, int variable_count) { resize(defect_count, variable_count); }

  // Sizes every member and sets it to zero.
  void resize(int defect_count, int variable_count) {
    defects.setZero(defect_count);
    bound_lower.setZero(variable_count);
    bound_upper.setZero(variable_count);
    terminal = 0.0;
  }
  void set_zero() {
    defects.setZero();
    bound_lower.setZero();
    bound_upper.setZero();
    terminal = 0.0;
  }
  bool all_finite() const {
    return defects.allFinite() && bound_lower.allFinite() && bound_upper.allFinite() && std::isfinite(terminal);
  }
};

}  // namespace hps::mpc
