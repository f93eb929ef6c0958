#pragma once
// The Newton (KKT) system of the interior-point method, factored either by
// exploiting the block-diagonal H (Schur complement) or densely (internal).

#include "hps/qp/block_cholesky.hpp"
#include "hps/qp/inequality_rows.hpp"
#include "hps/qp/qp_problem.hpp"
#include "hps/qp/schur_complement.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace hps::qp::detail {

/// Solves
///
///   [ H  Aᵀ  Gᵀ ] [x]   [rx]
///   [ A  0   0  ] [y] = [ry]        D > 0 diagonal (slack / multiplier),
///   [ G  0  −D  ] [w]   [rw]        G = [C; −E_L; E_U] (InequalityRows).
///
/// The bound rows are eliminated first (they only add Σ = D⁻¹ to the
/// diagonal of H), leaving K = H + Σ and the rows M = [A; C]. Then either
///   * block path: K is block diagonal; with K = L Lᵀ per block and
///     W = M L⁻ᵀ, the Schur complement S = W Wᵀ + diag(δ, D_C) is an
///     (m_e+m_i)² Cholesky — O(n·m²) instead of O((n+m)³);
///   * dense path: the quasi-definite [K + ρI, Mᵀ; M, −diag(δ, D_C)] of
///     size n + m_e + m_i is factored by LDLᵀ, and its inertia checked.
/// Both factor the regularized matrix (ρ on K, δ on the equality rows) and
/// refine iteratively against the exact one, so redundant equalities and a
/// singular H cost accuracy only where the problem itself is ambiguous.
///
/// All storage is sized in the constructor; factor() and solve() do not
/// allocate.
class KktSystem {
 public:
  KktSystem() = default;
  explicit KktSystem(const QpDimensions& dims);

  /// Factors for the slack ratios D(0:rows.size()). The problem and rows
  /// must stay alive and unchanged until the last solve(). False when the
  /// regularized K is not numerically positive definite.
  bool factor(const QpProblem& problem, const InequalityRows& rows, const Eigen::VectorXd& D,
              bool use_blocks, double rho, double delta);

  /// Solves the exact system (vectors x, y, w sized at least n, m_e, rows.size()).
  /// Returns the number of refinement steps taken.
  int solve(const Eigen::VectorXd& rx, const Eigen::VectorXd& ry, const Eigen::VectorXd& rw,
            Eigen::VectorXd& x, Eigen::VectorXd& y, Eigen::VectorXd& w, int max_refinement);

  /// out = H x, reading only the diagonal blocks when use_blocks.
  void multiply_hessian(const QpProblem& problem, bool use_blocks, const Eigen::VectorXd& x,
                        Eigen::VectorXd& out) const;

 private:
  void solve_regularized(const Eigen::VectorXd& rx, const Eigen::VectorXd& ry,
                         const Eigen::VectorXd& rw, Eigen::VectorXd& x, Eigen::VectorXd& y,
                         Eigen::VectorXd& w);
  // e = rhs − K sol; returns ‖e‖∞.
  double residual(const Eigen::VectorXd& rx, const Eigen::VectorXd& ry, const Eigen::VectorXd& rw,
                  const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& w);

  int n_ = 0, me_ = 0, mi_ = 0;
  bool has_blocks_ = false;  // the dimensions carry a block hint

  const QpProblem* problem_ = nullptr;
  const InequalityRows* rows_ = nullptr;
  bool use_blocks_ = false;

  Eigen::VectorXd D_;      // copy of the slack ratios
  Eigen::VectorXd D_inverse_;
  Eigen::VectorXd sigma_;  // n: Σ + ρ
  // Block path.
  BlockCholesky blocks_;    // H's blocks + Σ + ρ
  SchurComplement schur_;   // W: m × n, M L⁻ᵀ, i.e. (L⁻¹Mᵀ)ᵀ
  Eigen::VectorXd t_, v_;
  // Dense path.
  Eigen::MatrixXd dense_;  // (n+m) × (n+m)
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  Eigen::VectorXd rhs_dense_, sol_dense_;
  // Refinement.
  Eigen::VectorXd ex_, ey_, ew_, cx_, cy_, cw_, px_, pw_, hx_;
  double refinement_tolerance_ = 1e-9;

 public:
  /// Relative residual below which solve() stops refining.
  void set_refinement_tolerance(double tolerance) { refinement_tolerance_ = tolerance; }
};

}  // namespace hps::qp::detail
