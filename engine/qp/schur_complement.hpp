#pragma once
// The Schur complement S = W Wᵀ of the range-space KKT solves, and its
// Cholesky factor (internal to the QP solvers).

#include "hps/qp/block_cholesky.hpp"

#include <Eigen/Core>

namespace hps::qp::detail {

/// The KKT systems of both QP solvers eliminate x block by block and are
/// left with S = W Wᵀ (+ a diagonal), W = M L⁻ᵀ (m × n), dense and of the
/// size of the constraint count (~20 for the paper's scenarios). At that
/// size Eigen's blocked rank update and LLT cost more in packing and
/// dispatch than in arithmetic, so S and its factor are plain loops here
/// (register tiles of up to eight rows, as many doubles a register as the
/// CPU holds: SSE2, AVX2 or AVX-512 clones), ordered so that no sum is
/// reordered and nothing is fused: every entry sees its operations in one
/// fixed order on every machine. The products with W stay Eigen's: a
/// hand-written one gained nothing there.
///
/// Sizes are fixed by the constructor; nothing allocates afterwards.
class SchurComplement {
 public:
  SchurComplement() = default;
  SchurComplement(int rows, int columns);

  /// W (rows × columns, column-major), filled by the caller before form().
  Eigen::MatrixXd& w() { return w_; }

  /// W ← W L⁻ᵀ for the block-diagonal factor L of H's blocks, by register
  /// tiles of rows as S (each entry's operations in the order of
  /// kernels::right_solve_transposed).
  void divide_by_block_factor(const BlockCholesky& factor);

  /// S = W Wᵀ (lower triangle); sets diagonal_shift() to zero.
  void form();
  /// Added to S's diagonal by factor() (regularization, inactive rows).
  Eigen::VectorXd& diagonal_shift() { return shift_; }

  /// S = L Lᵀ in place. False when a pivot is not positive; otherwise
  /// smallest_pivot_ratio() is min_r L_rr² / S_rr (a row that is, up to
  /// rounding, a combination of the rows before it has a ratio near 0).
  bool factor();
  double smallest_pivot_ratio() const { return smallest_pivot_ratio_; }

  /// S after form(), L after factor() (the lower triangle; above it, junk).
  const Eigen::MatrixXd& lower() const { return s_; }

  /// On entry v holds r; on exit v = S⁻¹(W t − r), and t ← t − Wᵀ v.
  void eliminate(Eigen::VectorXd& t, Eigen::VectorXd& v);

  /// For a caller that forms S its own way instead of form() (from A's
  /// structure: CoupledSchur): S's storage, m × m, whose lower triangle it
  /// writes before factor(). Sets diagonal_shift() to zero.
  Eigen::MatrixXd& formed_elsewhere();
  /// x ← S⁻¹ x with the factor (m entries).
  void solve_in_place(double* x) const;

  /// The factor of S + sign · u uᵀ (sign ±1) from the factor of S, in
  /// O(m²), u destroyed. False when a pivot of the result is not positive,
  /// or below the fraction min_ratio of its diagonal entry (as
  /// smallest_pivot_ratio()): the factor is then junk, factor anew.
  bool rank_one_update(Eigen::VectorXd& u, double sign, double min_ratio);

 private:
  int m_ = 0, n_ = 0;
  Eigen::MatrixXd w_;         // m × n
  Eigen::MatrixXd s_;         // m × m: S, then L (lower triangles)
  Eigen::VectorXd shift_;     // m
  Eigen::VectorXd diagonal_;  // m: S's diagonal before factoring
  Eigen::VectorXd product_;   // m: W t
  Eigen::VectorXd inverse_pivot_;  // m: 1 / L_rr
  double smallest_pivot_ratio_ = 0.0;
};

}  // namespace hps::qp::detail
