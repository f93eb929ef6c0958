#pragma once

#include <functional>

#include <Eigen/Dense>

#include "hps/mpc/model.hpp"

namespace hps::mpc {

// Gauss–Newton on g(z) = 0 with the Jacobian J from `system` (minimum-norm
// steps by a complete orthogonal decomposition, so J may be rectangular or
// rank-deficient). Stops when |g| <= tolerance, when g is no longer finite,
// when a step is negligible, or after 50 iterations; returns the last z, and
// the caller judges the residual. Shared by the steady input u_s(θ)
// (find_steady_input) and the steady state of an equation model's target.
using NewtonSystem = std::function<void(const Eigen::VectorXd& z, Eigen::VectorXd& g, Eigen::MatrixXd& jacobian)>;
Eigen::VectorXd newton_root(const NewtonSystem& system, Eigen::VectorXd z, double tolerance);

// The steady state x with F(x, input, θ) = 0, by Newton from `start`.
// Throws std::invalid_argument naming the residual when it does not converge.
Eigen::VectorXd find_steady_state(const Model& model, const Eigen::VectorXd& input, const Eigen::VectorXd& theta,
                                  const Eigen::VectorXd& start);

}  // namespace hps::mpc
