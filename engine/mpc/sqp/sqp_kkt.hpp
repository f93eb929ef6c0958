#pragma once

#include <Eigen/Dense>

#include "hps/mpc/lgl_transcription.hpp"
#include "hps/mpc/nlp_multipliers.hpp"

namespace hps::mpc {

// The LGL NLP's functions and first derivatives at one point z (scaled), as
// the SQP needs them: built once per worker, evaluate() allocates nothing.
struct NlpPoint {
  Eigen::VectorXd z;
  double cost = 0.0;
  Eigen::VectorXd gradient;   // ∇J
  Eigen::VectorXd defects;    // c
  Eigen::MatrixXd jacobian;   // ∇c, defect_count × variable_count
  bool jacobian_finite = true;
  double terminal = 0.0;      // t = γ(Vf − a)/a
  Eigen::VectorXd terminal_gradient;

  explicit NlpPoint(const LglTranscription& nlp);
  // Evaluates everything at `at` (which may alias `z`).
  void evaluate(LglTranscription& nlp, const Eigen::Ref<const Eigen::VectorXd>& at);
  bool all_finite() const;
  // ‖c‖₁ + max(0, t): the constraint part of the ℓ1 merit function (bounds
  // are kept by every iterate).
  double l1_violation() const;
};

// First-order optimality of a primal-dual point of the NLP, in scaled units,
// with NlpMultipliers' sign convention.
struct KktResiduals {
  // ‖∇J + ∇cᵀy + μ∇t − ν_l + ν_u‖∞ / max(1, ‖∇J‖∞).
  double stationarity = 0.0;
  // max(‖c‖∞, max(0, t), largest bound violation).
  double feasibility = 0.0;
  // max over one-sided rows of |multiplier × slack| (slack of t: −t), and of
  // the negative part of any multiplier (a wrong sign is not complementary).
  double complementarity = 0.0;
};

// Allocates nothing when `work` is sized variable_count.
KktResiduals kkt_residuals(const NlpPoint& point, const NlpMultipliers& multipliers, const Eigen::VectorXd& lower,
                           const Eigen::VectorXd& upper, Eigen::VectorXd& work);

}  // namespace hps::mpc
