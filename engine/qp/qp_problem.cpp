#include "hps/qp/qp_problem.hpp"

#include <algorithm>
#include <cmath>

namespace hps::qp {

QpProblem::QpProblem(const QpDimensions& dims)
    : H(Eigen::MatrixXd::Zero(dims.num_variables, dims.num_variables)),
      g(Eigen::VectorXd::Zero(dims.num_variables)),
      A(Eigen::MatrixXd::Zero(dims.num_equalities, dims.num_variables)),
      b(Eigen::VectorXd::Zero(dims.num_equalities)),
      C(Eigen::MatrixXd::Zero(dims.num_inequalities, dims.num_variables)),
      d(Eigen::VectorXd::Zero(dims.num_inequalities)),
      lower(Eigen::VectorXd::Constant(dims.num_variables, -infinity())),
      upper(Eigen::VectorXd::Constant(dims.num_variables, infinity())),
      block_sizes(dims.block_sizes),
      row_block_size(dims.row_block_size) {}

QpDimensions QpProblem::dimensions() const {
  return {num_variables(), num_equalities(), num_inequalities(), block_sizes, row_block_size};
}

double QpProblem::objective(const Eigen::VectorXd& z) const {
  return 0.5 * z.dot(H * z) + g.dot(z);
}

const char* check_dimensions(const QpProblem& p) {
  const Eigen::Index n = p.g.size();
  if (n == 0) return "the problem has no variables";
  if (p.H.rows() != n || p.H.cols() != n) return "H is not n x n";
  if (p.A.cols() != n || p.A.rows() != p.b.size()) return "A is not m_e x n with b of size m_e";
  if (p.C.cols() != n || p.C.rows() != p.d.size()) return "C is not m_i x n with d of size m_i";
  if (p.lower.size() != n || p.upper.size() != n) return "the bounds are not of size n";
  if (!p.block_sizes.empty()) {
    Eigen::Index sum = 0;
    for (const int size : p.block_sizes) {
      if (size <= 0) return "a block size is not positive";
      sum += size;
    }
    if (sum != n) return "the block sizes do not sum to n";
  }
  if (p.row_block_size < 0) return "the row block size is negative";
  if (p.row_block_size > 0 &&
      (p.block_sizes.empty() || p.A.rows() != p.row_block_size * static_cast<Eigen::Index>(p.block_sizes.size())))
    return "a row block size needs block sizes and m_e = row block size x the number of blocks";
  return nullptr;
}

bool is_block_diagonal(const Eigen::MatrixXd& H, const std::vector<int>& block_sizes,
                       double tolerance) {
  Eigen::Index sum = 0;
  for (const int size : block_sizes) sum += size;
  if (sum != H.rows() || H.rows() != H.cols()) return false;
  Eigen::Index offset = 0;
  for (const int size : block_sizes) {
    // Columns of this block: rows above and below the block must vanish.
    for (Eigen::Index j = offset; j < offset + size; ++j) {
      for (Eigen::Index i = 0; i < H.rows(); ++i) {
        if ((i < offset || i >= offset + size) && !(std::abs(H(i, j)) <= tolerance)) return false;
      }
    }
    offset += size;
  }
  return true;
}

bool is_row_coupled(const Eigen::MatrixXd& A, const std::vector<int>& block_sizes, int r) {
  const Eigen::Index blocks = static_cast<Eigen::Index>(block_sizes.size());
  if (r <= 0 || A.rows() != r * blocks) return false;
  Eigen::Index offset = 0;
  for (Eigen::Index j = 0; j < blocks; ++j) {
    const int size = block_sizes[j];
    for (Eigen::Index k = 0; k < blocks; ++k) {
      if (k == j) continue;
      const double d = size >= r ? A(k * r, offset) : 0.0;
      for (int c = 0; c < size; ++c)
        for (int i = 0; i < r; ++i)
          if (!(A(k * r + i, offset + c) == (c == i ? d : 0.0))) return false;
    }
    offset += size;
  }
  return offset == A.cols();
}

const char* validate(const QpProblem& p) {
  if (const char* why = check_dimensions(p)) return why;
  if (!p.H.allFinite() || !p.g.allFinite()) return "H or g has a non-finite entry";
  if (!p.A.allFinite() || !p.b.allFinite()) return "A or b has a non-finite entry";
  if (!p.C.allFinite() || !p.d.allFinite()) return "C or d has a non-finite entry";
  if (p.lower.hasNaN() || p.upper.hasNaN()) return "a bound is NaN";
  const double scale = std::max(1.0, p.H.cwiseAbs().maxCoeff());
  if ((p.H - p.H.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) return "H is not symmetric";
  if (!p.block_sizes.empty() && !is_block_diagonal(p.H, p.block_sizes))
    return "H has nonzero entries outside the declared diagonal blocks";
  if (p.row_block_size > 0 && !is_row_coupled(p.A, p.block_sizes, p.row_block_size))
    return "A is not D x [I 0] off its diagonal blocks (the declared row block size)";
  return nullptr;
}

}  // namespace hps::qp
