#include "engine/mpc/linear_control.hpp"

#include <algorithm>
#include <complex>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

namespace hps::mpc {

Eigen::MatrixXd place_poles(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXd& poles) {
  const Eigen::Index n = a.rows(), m = b.cols();
  if (a.cols() != n || b.rows() != n || poles.size() != n) {
    throw std::invalid_argument("place_poles: A must be n x n, B n x m, and one pole per state");
  }
  if (m == n) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(b);
    if (!lu.isInvertible()) throw std::invalid_argument("place_poles: the square input matrix B is singular");
    return lu.solve(a - Eigen::MatrixXd(poles.asDiagonal()));
  }
  if (m != 1) {
    throw std::invalid_argument("place_poles: pole placement needs one input (Ackermann) or a square invertible B; "
                                "use the LQR terminal gain for this model");
  }
  // Ackermann: K = e_nᵀ C⁻¹ φ(A), C the controllability matrix, φ the desired
  // characteristic polynomial.
  Eigen::MatrixXd controllability(n, n);
  controllability.col(0) = b;
  for (Eigen::Index i = 1; i < n; ++i) controllability.col(i) = a * controllability.col(i - 1);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(controllability);
  if (!lu.isInvertible()) throw std::invalid_argument("place_poles: (A, B) is not controllable");
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i) phi = phi * (a - poles(i) * Eigen::MatrixXd::Identity(n, n));
  const Eigen::RowVectorXd last = Eigen::RowVectorXd::Unit(n, n - 1);
  return last * lu.solve(phi);
}

Eigen::MatrixXd lqr_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                         const Eigen::MatrixXd& r) {
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXd r_inv_bt = r.llt().solve(b.transpose());
  Eigen::MatrixXd hamiltonian(2 * n, 2 * n);
  hamiltonian << a, -b * r_inv_bt, -q, -a.transpose();
  Eigen::ComplexEigenSolver<Eigen::MatrixXd> solver(hamiltonian);
  if (solver.info() != Eigen::Success) throw std::invalid_argument("lqr_gain: eigen-decomposition failed");
  std::vector<Eigen::Index> stable;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (solver.eigenvalues()(i).real() < 0.0) stable.push_back(i);
  }
  if (static_cast<Eigen::Index>(stable.size()) != n) {
    throw std::invalid_argument("lqr_gain: no stabilizing Riccati solution ((A, B) not stabilizable?)");
  }
  Eigen::MatrixXcd basis(2 * n, n);
  for (Eigen::Index j = 0; j < n; ++j) basis.col(j) = solver.eigenvectors().col(stable[j]);
  const Eigen::MatrixXcd top = basis.topRows(n);
  Eigen::MatrixXd x = (top.transpose().partialPivLu().solve(basis.bottomRows(n).transpose())).transpose().real();
  x = 0.5 * (x + x.transpose());
  return r_inv_bt * x;
}

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& w) {
  const Eigen::Index n = a.rows();
  Eigen::EigenSolver<Eigen::MatrixXd> eig(a, false);
  if ((eig.eigenvalues().real().array() >= 0.0).any()) {
    throw std::invalid_argument("solve_lyapunov: A is not Hurwitz (the terminal controller does not stabilize)");
  }
  // vec(AᵀP + PA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P), column-major vec.
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd kron(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      kron.block(i * n, j * n, n, n) = identity(i, j) * a.transpose() + a(j, i) * identity;
    }
  }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(w.data(), n * n);
  const Eigen::VectorXd vec_p = kron.fullPivLu().solve(rhs);
  Eigen::MatrixXd p = Eigen::Map<const Eigen::MatrixXd>(vec_p.data(), n, n);
  return 0.5 * (p + p.transpose());
}

}  // namespace hps::mpc
