#pragma once
// The working-set Schur complement from the coupling structure of the
// equality rows, A = D ⊗ [I_r 0] + block diagonal (internal to the
// active-set solver).

#include "hps/qp/block_cholesky.hpp"
#include "hps/qp/qp_problem.hpp"

#include <Eigen/Core>

#include <vector>

namespace hps::qp::detail {

/// For equality rows of the form QpDimensions::row_block_size describes
/// (row block k beside H's block k; off the diagonal, block (k, j) of A is
/// D_kj [I_r 0]), the rows of W = M̃ L⁻ᵀ (M̃: the working set's rows with
/// the fixed columns zeroed, L: H's block factor) are, in block (k, j),
///
///   W_kj = D_kj X_j + δ_kj Y_j,   X_j = Ẽ_j L_j⁻ᵀ,  Y_j = Ã_jj L_j⁻ᵀ,
///
/// with Ẽ_j = [I_r 0] and Ã_jj = A's diagonal block, each with the fixed
/// columns zeroed (D_kk is taken as 0: the diagonal block holds it). So
/// S = W Wᵀ has the r × r blocks
///
///   S_kl = Σ_j D_kj D_lj P_j + D_kl Q_l + D_lk Q_kᵀ + δ_kl R_k,
///   P_j = X_j X_jᵀ,  Q_j = X_j Y_jᵀ,  R_j = Y_j Y_jᵀ,
///
/// where entry (a, b) of the sum is the weighted Gram matrix D diag(P(a, b)) Dᵀ:
/// r(r + 1)/2 Gram matrices of the N × N coupling, ~r²N³/4 multiply-adds
/// against (N r)² (N b)/2 for the dense S = W Wᵀ (b: variables per block).
/// The general rows (C) are dense rows of W as on the dense route. W itself
/// is never formed: the products with it use X, Y and D (~N² r against
/// N² r b). Its sums run in another order than the dense route's, so S
/// agrees with it to rounding, not bit for bit.
///
/// Sizes are fixed by the constructor; nothing allocates afterwards.
class CoupledSchur {
 public:
  CoupledSchur() = default;
  /// dims.row_block_size > 0, with block sizes (check_dimensions holds).
  explicit CoupledSchur(const QpDimensions& dims);

  /// S's lower triangle ((m_e + m_i) square; an inactive C row gives a zero
  /// row) into s, for the working set (fixed(i) != 0: variable i fixed;
  /// row_active(j) != 0: C row j active) and the factor of K̃'s blocks.
  void form(const QpProblem& problem, const BlockCholesky& factor, const Eigen::VectorXi& fixed,
            const Eigen::VectorXi& row_active, Eigen::MatrixXd& s);

  /// Block j's X_j, Y_j and C rows of W again, after block j of the factor
  /// changed (a variable of it fixed or freed; S is then updated by the
  /// caller).
  void refresh_block(int j, const QpProblem& problem, const BlockCholesky& factor, const Eigen::VectorXi& fixed,
                     const Eigen::VectorXi& row_active);
  /// out = W_j q for block j's columns of W (q: size of block j).
  void block_product(int j, const double* q, Eigen::VectorXd& out) const;

  /// out = A z (m_e entries) and out += Aᵀ y from D (of the last form())
  /// and A's diagonal blocks: ~N² r + n r multiply-adds against m_e n.
  void multiply_equalities(const QpProblem& problem, const Eigen::VectorXd& z, double* out);
  void add_transposed_equalities(const QpProblem& problem, const double* y, Eigen::VectorXd& out);

  /// out = W t (m_e + m_i entries), with the W of the last form().
  void multiply(const Eigen::VectorXd& t, double* out);
  /// t ← t − Wᵀ v.
  void subtract_transposed(const double* v, Eigen::VectorXd& t);

 private:
  int n_ = 0, me_ = 0, mi_ = 0, r_ = 0, nodes_ = 0;
  std::vector<int> offsets_, sizes_;
  std::vector<char> coupled_;  // block j has at least r variables: D's column j applies
  Eigen::MatrixXd d_, dt_;     // N × N: D (zero diagonal) and Dᵀ
  Eigen::MatrixXd x_, y_;      // r × n: X_j and Y_j in block j's columns
  Eigen::MatrixXd wc_;         // m_i × n: the C rows of W
  Eigen::MatrixXd p_, q_, rr_;    // N × r²: P_j(a, b), Q_j(a, b), R_j(a, b) in row j, column a r + b
  Eigen::MatrixXd weighted_;   // N × N: D diag(P(a, b))
  Eigen::MatrixXd gram_;       // N × (N r(r + 1)/2): the lower Gram matrices, pair by pair
  Eigen::MatrixXd node_;       // N × r: per block and row of the block (the products' scratch)
  Eigen::MatrixXd coupled_part_;  // N × r
  Eigen::VectorXd column_, node_column_;  // N
};

}  // namespace hps::qp::detail
