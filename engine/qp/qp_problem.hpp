#pragma once
// The convex QP subproblem of the SQP, as plain data.

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace hps::qp {

/// A bound at or beyond ±QpOptions::infinity (default 1e20) is absent;
/// ±infinity() is the natural way to say so.
constexpr double infinity() { return std::numeric_limits<double>::infinity(); }

/// Sizes of a QP and the optional block-diagonal structure of H.
struct QpDimensions {
  int num_variables = 0;     ///< n
  int num_equalities = 0;    ///< m_e, rows of A
  int num_inequalities = 0;  ///< m_i, rows of C
  /// Empty: H is a general dense matrix. Otherwise the sizes of the
  /// diagonal blocks of H, in order, summing to n (one block per
  /// collocation node in the MPC).
  std::vector<int> block_sizes;
  /// 0: A is a general dense matrix. r > 0 (with block_sizes): A's m_e rows
  /// are one block of r rows per block of H, and A couples the blocks
  /// through one matrix D only: off the diagonal blocks, block (k, j) of A
  /// is D_kj times the first r columns of the identity (zero when block j
  /// has fewer than r variables); the diagonal blocks are general. The LGL
  /// transcription's defect Jacobian has this form (r = nx, D the
  /// differentiation matrix); the active-set solver forms its Schur
  /// complement from it when there are many blocks.
  int row_block_size = 0;

  friend bool operator==(const QpDimensions&, const QpDimensions&) = default;
};

/// minimize    ½ zᵀ H z + gᵀ z
/// subject to  A z = b,  C z ≤ d,  lower ≤ z ≤ upper.
///
/// H must be symmetric positive semidefinite and positive definite on the
/// null space of the active constraints (the SQP convexifies it). Bounds may
/// be ±infinity() and lower = upper is allowed. All matrices are dense and
/// owned, so a caller that solves many QPs of one shape keeps one QpProblem
/// and overwrites its entries (no allocation).
struct QpProblem {
  Eigen::MatrixXd H;  ///< n × n, full symmetric matrix
  Eigen::VectorXd g;  ///< n
  Eigen::MatrixXd A;  ///< m_e × n
  Eigen::VectorXd b;  ///< m_e
  Eigen::MatrixXd C;  ///< m_i × n
  Eigen::VectorXd d;  ///< m_i
  Eigen::VectorXd lower;  ///< n, entries may be -infinity()
  Eigen::VectorXd upper;  ///< n, entries may be +infinity()
  /// Optional hint, see QpDimensions::block_sizes. When given, only the
  /// diagonal blocks of H are read by the structured solver path; entries
  /// outside them must be zero (checked when QpOptions::validate_input).
  std::vector<int> block_sizes;
  /// Optional hint, see QpDimensions::row_block_size (checked by validate()).
  int row_block_size = 0;

  QpProblem() = default;
  /// All data zero, no bounds.
  explicit QpProblem(const QpDimensions& dims);

  int num_variables() const { return static_cast<int>(g.size()); }
  int num_equalities() const { return static_cast<int>(b.size()); }
  int num_inequalities() const { return static_cast<int>(d.size()); }
  QpDimensions dimensions() const;

  /// ½ zᵀ H z + gᵀ z.
  double objective(const Eigen::VectorXd& z) const;
};

/// nullptr when the sizes of all members agree with each other and the
/// block sizes (if any) are positive and sum to n; else why not.
const char* check_dimensions(const QpProblem& problem);

/// nullptr when the problem is well formed for the solver: consistent sizes,
/// finite H, g, A, b, C, d, no NaN bounds, H symmetric (to 1e-12 relative)
/// and, with a block hint, zero outside the blocks; with a row block size,
/// A of that form. Else why not. O(n²).
const char* validate(const QpProblem& problem);

/// True when every entry of H outside the diagonal blocks has magnitude
/// ≤ tolerance. Blocks must sum to H's size (false otherwise).
bool is_block_diagonal(const Eigen::MatrixXd& H, const std::vector<int>& block_sizes,
                       double tolerance = 0.0);

/// True when A has the form QpDimensions::row_block_size describes, exactly:
/// rows in blocks of r beside the blocks of block_sizes, and off the
/// diagonal blocks only the entries D_kj [I_r 0], equal within each block.
bool is_row_coupled(const Eigen::MatrixXd& A, const std::vector<int>& block_sizes, int row_block_size);

}  // namespace hps::qp
