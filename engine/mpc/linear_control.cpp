#include "hps/mpc/linear_control.hpp"

#include <algorithm>
#include <cmath>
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
  // The matrix sign function by the scaled Newton iteration Z ← (cZ + (cZ)⁻¹)/2
  // (Roberts 1971): real arithmetic and LU only, robust for the small systems
  // here. The stable invariant subspace [I; X] is the kernel of sign(H) + I.
  Eigen::MatrixXd z = hamiltonian;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(z);
    const double det = std::abs(lu.determinant());
    if (!(det > 0.0) || !std::isfinite(det)) {
      throw std::invalid_argument("lqr_gain: the Hamiltonian has eigenvalues on the imaginary axis "
                                  "((A, B) not stabilizable or (A, Q) not detectable?)");
    }
    const double c = std::pow(det, -1.0 / static_cast<double>(2 * n));
    const Eigen::MatrixXd next = 0.5 * (c * z + lu.inverse() / c);
    const double change = (next - z).norm();
    z = next;
    if (change <= 1e-13 * z.norm()) break;
  }
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + Eigen::MatrixXd::Identity(n, n);
  rhs << z.topLeftCorner(n, n) + Eigen::MatrixXd::Identity(n, n), z.bottomLeftCorner(n, n);
  Eigen::MatrixXd x = lhs.colPivHouseholderQr().solve(-rhs);
  x = 0.5 * (x + x.transpose());
  const Eigen::MatrixXd residual = a.transpose() * x + x * a - x * b * r_inv_bt * x + q;
  if (!x.allFinite() || residual.norm() > 1e-8 * (q.norm() + x.norm() * (1.0 + a.norm()))) {
    throw std::invalid_argument("lqr_gain: no stabilizing Riccati solution ((A, B) not stabilizable?)");
  }
  return r_inv_bt * x;
}

namespace {

// The Kronecker form vec(AᵀP + PA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P): n² unknowns,
// O(n⁶) work.
bool lyapunov_by_kronecker(const Eigen::MatrixXd& a, const Eigen::MatrixXd& w, Eigen::MatrixXd& p) {
  const Eigen::Index n = a.rows();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd kron(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      kron.block(i * n, j * n, n, n) = identity(i, j) * a.transpose() + a(j, i) * identity;
    }
  }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(w.data(), n * n);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(kron);
  if (!lu.isInvertible()) return false;
  const Eigen::VectorXd vec_p = lu.solve(rhs);
  p = Eigen::Map<const Eigen::MatrixXd>(vec_p.data(), n, n);
  return true;
}

// Bartels–Stewart on the complex Schur form A = U T Uᴴ: with Y = Uᴴ P U the
// equation becomes Tᴴ Y + Y T = −Uᴴ W U, solved entry by entry in O(n³)
// because Tᴴ is lower and T upper triangular. False when some
// conj(λ_i) + λ_j is zero (no unique solution).
bool lyapunov_by_schur(const Eigen::MatrixXd& a, const Eigen::MatrixXd& w, Eigen::MatrixXd& p) {
  const Eigen::Index n = a.rows();
  const Eigen::ComplexSchur<Eigen::MatrixXd> schur(a);
  if (schur.info() != Eigen::Success) return false;
  const Eigen::MatrixXcd& t = schur.matrixT();
  const Eigen::MatrixXcd& u = schur.matrixU();
  Eigen::MatrixXcd y = -(u.adjoint() * w * u);
  const double scale = t.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      std::complex<double> rest = y(i, j);
      for (Eigen::Index k = 0; k < i; ++k) rest -= std::conj(t(k, i)) * y(k, j);
      for (Eigen::Index k = 0; k < j; ++k) rest -= y(i, k) * t(k, j);
      const std::complex<double> pivot = std::conj(t(i, i)) + t(j, j);
      if (!(std::abs(pivot) > 1e-14 * scale)) return false;
      y(i, j) = rest / pivot;
    }
  }
  p = (u * y * u.adjoint()).real();
  return p.allFinite();
}

}  // namespace

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& w) {
  const Eigen::Index n = a.rows();
  // Up to n = 4 the Kronecker system (at most 16 unknowns) costs no more
  // than the Schur form, and it is what the terminal sets of the paper's
  // two-state plants were computed with: their results keep their bits.
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, n);
  const bool solved = n <= 4 ? lyapunov_by_kronecker(a, w, p) : lyapunov_by_schur(a, w, p);
  if (solved) p = 0.5 * (p + p.transpose());
  // For a positive definite W, A is Hurwitz exactly when the solution is
  // positive definite (Lyapunov's theorem), so no eigenvalues are needed.
  if (!solved || Eigen::LLT<Eigen::MatrixXd>(p).info() != Eigen::Success) {
    throw std::invalid_argument("solve_lyapunov: A is not Hurwitz (the terminal controller does not stabilize)");
  }
  return p;
}

}  // namespace hps::mpc
