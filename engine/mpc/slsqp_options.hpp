#pragma once

namespace hps::mpc {

// Settings of the SLSQP backend (engine/mpc/slsqp), taken from MpcOptions by
// slsqp_options(). They live beside MpcOptions for the same reason as
// SqpOptions: the controller builds every backend of its plan.
struct SlsqpOptions {
  double relative_cost_tolerance = 1e-12;  // NLopt ftol_rel
  double relative_step_tolerance = 0.0;    // NLopt xtol_rel; 0 disables it
  double constraint_tolerance = 3e-9;      // per scaled row; must be > 0
  double stall_step_tolerance = 1e-8;      // hps's own stopping test; 0 disables it
  int max_iterations = 500;                // evaluations (each with a gradient) per solve
};

}  // namespace hps::mpc
