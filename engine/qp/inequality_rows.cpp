#include "hps/qp/inequality_rows.hpp"

namespace hps::qp::detail {

InequalityRows::InequalityRows(int num_variables, int num_general)
    : num_general_(num_general),
      lower_(static_cast<std::size_t>(num_variables)),
      upper_(static_cast<std::size_t>(num_variables)) {}

void InequalityRows::build(const QpProblem& problem, double infinity) {
  num_general_ = problem.num_inequalities();
  num_lower_ = num_upper_ = 0;
  for (int i = 0; i < problem.num_variables(); ++i) {
    if (problem.lower[i] > -infinity) lower_[static_cast<std::size_t>(num_lower_++)] = i;
    if (problem.upper[i] < infinity) upper_[static_cast<std::size_t>(num_upper_++)] = i;
  }
}

void InequalityRows::multiply(const QpProblem& problem, const Eigen::VectorXd& x,
                              Eigen::VectorXd& out) const {
  if (num_general_ > 0) out.head(num_general_).noalias() = problem.C * x;
  const int lo = lower_offset(), up = upper_offset();
  for (int k = 0; k < num_lower_; ++k) out[lo + k] = -x[lower_variable(k)];
  for (int k = 0; k < num_upper_; ++k) out[up + k] = x[upper_variable(k)];
}

void InequalityRows::multiply_transpose_add(const QpProblem& problem, const Eigen::VectorXd& w,
                                            Eigen::VectorXd& out) const {
  if (num_general_ > 0) out.noalias() += problem.C.transpose() * w.head(num_general_);
  const int lo = lower_offset(), up = upper_offset();
  for (int k = 0; k < num_lower_; ++k) out[lower_variable(k)] -= w[lo + k];
  for (int k = 0; k < num_upper_; ++k) out[upper_variable(k)] += w[up + k];
}

void InequalityRows::right_hand_side(const QpProblem& problem, Eigen::VectorXd& out) const {
  if (num_general_ > 0) out.head(num_general_) = problem.d;
  const int lo = lower_offset(), up = upper_offset();
  for (int k = 0; k < num_lower_; ++k) out[lo + k] = -problem.lower[lower_variable(k)];
  for (int k = 0; k < num_upper_; ++k) out[up + k] = problem.upper[upper_variable(k)];
}

}  // namespace hps::qp::detail
