#pragma once

#include <Eigen/Dense>

namespace hps::mpc {

// Gain K such that A − BK has the given real eigenvalues. One input: Ackermann's
// formula. Square invertible B: K = B⁻¹(A − diag(poles)). Otherwise, or when
// (A, B) is not controllable, throws std::invalid_argument.
Eigen::MatrixXd place_poles(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXd& poles);

// The LQR gain K = R⁻¹BᵀX, X the stabilizing solution of the continuous
// algebraic Riccati equation AᵀX + XA − XBR⁻¹BᵀX + Q = 0, from the stable
// invariant subspace of the Hamiltonian matrix (by its matrix sign
// function). Throws when there is none.
Eigen::MatrixXd lqr_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                         const Eigen::MatrixXd& r);

// P solving the continuous Lyapunov equation AᵀP + PA + W = 0 for a stable A
// and a positive definite W (Kronecker form up to n = 4, Bartels–Stewart on
// the complex Schur form above). Throws when A is not Hurwitz.
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& w);

}  // namespace hps::mpc
