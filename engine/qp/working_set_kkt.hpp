#pragma once
// The equality-constrained QP of one working set, factored exactly
// (internal to the active-set solver).

#include "hps/qp/block_cholesky.hpp"
#include "hps/qp/coupled_schur.hpp"
#include "hps/qp/dense_product.hpp"
#include "hps/qp/qp_problem.hpp"
#include "hps/qp/schur_complement.hpp"

#include <Eigen/Core>

#include <vector>

namespace hps::qp::detail {

/// For a working set — some variables fixed (at a bound), some general rows
/// active — factors
///
///   [ K̃   M̃ᵀ ] [x]   [rx]      K̃ = H with the rows and columns of the fixed
///   [ M̃   0  ] [v] = [rv]      variables replaced by the identity,
///                               M̃ = [A; C] with the fixed columns zeroed
///                               and the inactive C rows replaced by 0 (their
///                               v is then −rv, i.e. 0 for rv = 0).
///
/// without regularization: K̃ = L Lᵀ per diagonal block of H (the problem's
/// block hint; without one, H is one dense block), W = M̃ L⁻ᵀ and the Schur
/// complement S = W Wᵀ (+1 on the inactive rows) by a dense Cholesky. A
/// fixed variable's x is rx there, so the caller solves for the free part
/// of a step with rx = 0 on the fixed variables. The factorization fails —
/// it never regularizes — when H is not positive definite on the free
/// variables or the active rows are (numerically) dependent on them: the
/// active-set method then has to choose another working set.
///
/// With a row block size (QpDimensions::row_block_size) and many blocks,
/// S is formed from A's coupling structure (CoupledSchur) instead of from
/// W, and W is never formed.
///
/// Sizes are fixed by the constructor (the inactive rows keep S's size);
/// factor() and solve() allocate nothing.
class WorkingSetKkt {
 public:
  WorkingSetKkt() = default;
  explicit WorkingSetKkt(const QpDimensions& dims);

  /// fixed(i) != 0: variable i is fixed; row_active(j) != 0: C row j active.
  /// False when the system is singular (see above). after_change: the
  /// problem is the one of the last successful factor() and the working
  /// set differs from it by one change; on the coupled route a variable
  /// fixed or freed then updates the factor of S (rank one) instead of
  /// forming it anew.
  bool factor(const QpProblem& problem, const Eigen::VectorXi& fixed, const Eigen::VectorXi& row_active,
              bool after_change = false);

  /// Solves for rx (n) and rv (m_e + m_i: equalities, then C rows) into x
  /// and v. Returns ‖L⁻¹ rx‖², i.e. rxᵀ K̃⁻¹ rx (the active-set method's
  /// yardstick for a direction that vanishes).
  double solve(const Eigen::VectorXd& rx, const Eigen::VectorXd& rv, Eigen::VectorXd& x, Eigen::VectorXd& v);

  /// out = A z (m_e), and out = Aᵀ y or out += Aᵀ y: dense on the dense
  /// route (detail::multiply, Eigen's product), from the coupling on the
  /// coupled route (after a factor() of the same problem).
  /// (Inline, so that the dense route's products are the expressions they
  /// were in the solver.)
  void multiply_equalities(const QpProblem& problem, const Eigen::VectorXd& z, Eigen::Ref<Eigen::VectorXd> out) {
    if (coupled_route_) coupled_.multiply_equalities(problem, z, out.data());
    else multiply(problem.A, z, out);
  }
  void transposed_equalities(const QpProblem& problem, const Eigen::VectorXd& y, Eigen::VectorXd& out, bool add) {
    if (coupled_route_) {
      if (!add) out.setZero();
      coupled_.add_transposed_equalities(problem, y.data(), out);
    } else if (add) {
      out.noalias() += problem.A.transpose() * y;
    } else {
      out.noalias() = problem.A.transpose() * y;
    }
  }

  /// out = H x on the diagonal blocks only (H is block diagonal by hint).
  void multiply_hessian(const QpProblem& problem, const Eigen::VectorXd& x, Eigen::VectorXd& out) const;

 private:
  int n_ = 0, me_ = 0, mi_ = 0;
  bool coupled_route_ = false;
  BlockCholesky blocks_;   // K̃'s blocks
  SchurComplement schur_;  // W: (m_e + m_i) × n on the dense route
  CoupledSchur coupled_;   // the coupled route's factors of W
  Eigen::VectorXd t_, product_;
  // The coupled route's updates: the working set of the factor at hand.
  bool update(const QpProblem& problem, int variable, const Eigen::VectorXi& fixed,
              const Eigen::VectorXi& row_active);
  bool factor_anew(const QpProblem& problem, const Eigen::VectorXi& fixed, const Eigen::VectorXi& row_active);
  bool factored_ = false;
  Eigen::VectorXi factored_fixed_, factored_rows_;
  std::vector<int> block_of_;      // variable → its block
  Eigen::VectorXd unit_, update_;  // L_j⁻¹ e_i; the update of S
};

}  // namespace hps::qp::detail
