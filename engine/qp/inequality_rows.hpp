#pragma once
// All one-sided constraints of a QP stacked as G z ≤ h (internal to the solver).

#include "hps/qp/qp_problem.hpp"

#include <Eigen/Core>

#include <vector>

namespace hps::qp::detail {

/// Rows, in this order: the m_i general rows C z ≤ d; one row −z_i ≤ −l_i
/// per finite lower bound; one row z_i ≤ u_i per finite upper bound. So
/// G = [C; −E_L; E_U] and h = [d; −l_L; u_U]. Bounds never become matrix
/// rows: products with G gather and scatter.
class InequalityRows {
 public:
  InequalityRows() = default;
  /// Reserves for n variables and m_i general rows.
  InequalityRows(int num_variables, int num_general);

  /// Finds the finite bounds of the problem (no allocation).
  void build(const QpProblem& problem, double infinity);

  int size() const { return num_general_ + num_lower_ + num_upper_; }
  int capacity() const { return num_general_ + 2 * static_cast<int>(lower_.size()); }
  int num_general() const { return num_general_; }
  int num_lower() const { return num_lower_; }
  int num_upper() const { return num_upper_; }
  int lower_offset() const { return num_general_; }
  int upper_offset() const { return num_general_ + num_lower_; }
  /// Variable of the k-th lower (upper) bound row.
  int lower_variable(int k) const { return lower_[static_cast<std::size_t>(k)]; }
  int upper_variable(int k) const { return upper_[static_cast<std::size_t>(k)]; }

  /// out(0:size) = G x.
  void multiply(const QpProblem& problem, const Eigen::VectorXd& x, Eigen::VectorXd& out) const;
  /// out += Gᵀ w(0:size).
  void multiply_transpose_add(const QpProblem& problem, const Eigen::VectorXd& w,
                              Eigen::VectorXd& out) const;
  /// out(0:size) = h.
  void right_hand_side(const QpProblem& problem, Eigen::VectorXd& out) const;

 private:
  int num_general_ = 0;
  int num_lower_ = 0;
  int num_upper_ = 0;
  std::vector<int> lower_;  // capacity n, first num_lower_ used
  std::vector<int> upper_;
};

}  // namespace hps::qp::detail
