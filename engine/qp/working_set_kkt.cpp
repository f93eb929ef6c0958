#include "hps/qp/working_set_kkt.hpp"

#include "hps/qp/block_kernels.hpp"

#include <algorithm>

namespace hps::qp::detail {

namespace {

// A pivot of S below this fraction of its diagonal entry means the row is
// (up to rounding) a combination of the rows before it: a singular working
// set, not merely an ill-conditioned one (those keep ~1e-8 and more).
constexpr double kDependentRow = 1e-12;

}  // namespace

WorkingSetKkt::WorkingSetKkt(const QpDimensions& dims)
    : n_(dims.num_variables),
      me_(dims.num_equalities),
      mi_(dims.num_inequalities),
      schur_(dims.num_equalities + dims.num_inequalities, dims.num_variables) {
  // Without a hint H is one dense block (the kernels' run-time size path).
  std::vector<int> sizes = dims.block_sizes;
  if (sizes.empty() && n_ > 0) sizes.push_back(n_);
  int max_block = 0, offset = 0;
  for (const int size : sizes) {
    block_offsets_.push_back(offset);
    block_sizes_.push_back(size);
    offset += size;
    max_block = std::max(max_block, size);
  }
  blocks_.setZero(n_, max_block);
  t_.setZero(n_);
}

void WorkingSetKkt::multiply_hessian(const QpProblem& problem, const Eigen::VectorXd& x,
                                     Eigen::VectorXd& out) const {
  const Eigen::Index ld = problem.H.outerStride();
  for (std::size_t k = 0; k < block_sizes_.size(); ++k) {
    const int o = block_offsets_[k], s = block_sizes_[k];
    kernels::block_multiply(problem.H.data() + o + o * ld, ld, s, x.data() + o, out.data() + o);
  }
}

bool WorkingSetKkt::factor(const QpProblem& problem, const Eigen::VectorXi& fixed,
                           const Eigen::VectorXi& row_active) {
  for (std::size_t k = 0; k < block_sizes_.size(); ++k) {
    const int o = block_offsets_[k], s = block_sizes_[k];
    auto block = blocks_.block(o, 0, s, s);
    block = problem.H.block(o, o, s, s);
    for (int i = 0; i < s; ++i) {
      if (fixed(o + i) == 0) continue;
      block.row(i).setZero();
      block.col(i).setZero();
      block(i, i) = 1.0;
    }
    if (!kernels::cholesky_in_place(&blocks_(o, 0), blocks_.outerStride(), s)) return false;
  }
  const int m = me_ + mi_;
  if (m == 0) return true;
  Eigen::MatrixXd& W = schur_.w();
  if (me_ > 0) W.topRows(me_) = problem.A;
  for (int j = 0; j < mi_; ++j) {
    if (row_active(j))
      W.row(me_ + j) = problem.C.row(j);
    else
      W.row(me_ + j).setZero();
  }
  for (int i = 0; i < n_; ++i)
    if (fixed(i) != 0) W.col(i).setZero();
  // W = M̃ L⁻ᵀ.
  schur_.divide_by_block_factor(blocks_, block_offsets_, block_sizes_);
  schur_.form();
  for (int j = 0; j < mi_; ++j)
    if (!row_active(j)) schur_.diagonal_shift()(me_ + j) = 1.0;
  return schur_.factor() && schur_.smallest_pivot_ratio() > kDependentRow;
}

double WorkingSetKkt::solve(const Eigen::VectorXd& rx, const Eigen::VectorXd& rv, Eigen::VectorXd& x,
                            Eigen::VectorXd& v) {
  const int m = me_ + mi_;
  t_ = rx;
  for (std::size_t k = 0; k < block_sizes_.size(); ++k) {
    const int o = block_offsets_[k], s = block_sizes_[k];
    kernels::forward_substitute(&blocks_(o, 0), blocks_.outerStride(), s, &t_[o]);
  }
  const double norm2 = t_.squaredNorm();
  if (m > 0) {
    v = rv;
    schur_.eliminate(t_, v);
  }
  for (std::size_t k = 0; k < block_sizes_.size(); ++k) {
    const int o = block_offsets_[k], s = block_sizes_[k];
    kernels::back_substitute(&blocks_(o, 0), blocks_.outerStride(), s, &t_[o]);
  }
  x = t_;
  return norm2;
}

}  // namespace hps::qp::detail
