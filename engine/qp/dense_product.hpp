#pragma once
// y = A x for the QP's small dense matrices (internal).

#include <Eigen/Core>

namespace hps::qp::detail {

/// y = A x for a column-major A, each entry summed in ascending column
/// order, by register tiles of rows in the CPU's widest vector unit (SIMD
/// clones): the same bits on every CPU. Eigen's product runs at SSE2 width,
/// and at the QP's sizes its packing and dispatch cost more than the
/// arithmetic.
void multiply(const Eigen::MatrixXd& a, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> y);

}  // namespace hps::qp::detail
