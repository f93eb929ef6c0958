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
      schur_(dims.num_equalities + dims.num_inequalities) {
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
  const int m = me_ + mi_;
  blocks_.setZero(n_, max_block);
  W_.setZero(m, n_);
  S_.setZero(m, m);
  t_.setZero(n_);
  diagonal_.setZero(m);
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
  if (me_ > 0) W_.topRows(me_) = problem.A;
  for (int j = 0; j < mi_; ++j) {
    if (row_active(j))
      W_.row(me_ + j) = problem.C.row(j);
    else
      W_.row(me_ + j).setZero();
  }
  for (int i = 0; i < n_; ++i)
    if (fixed(i) != 0) W_.col(i).setZero();
  // W = M̃ L⁻ᵀ, column by column within each block (as KktSystem does).
  for (std::size_t k = 0; k < block_sizes_.size(); ++k) {
    const int o = block_offsets_[k], s = block_sizes_[k];
    kernels::right_solve_transposed(&blocks_(o, 0), blocks_.outerStride(), s, W_.col(o).data(), W_.outerStride(),
                                    W_.rows());
  }
  S_.setZero();
  S_.selfadjointView<Eigen::Lower>().rankUpdate(W_);
  for (int j = 0; j < mi_; ++j)
    if (!row_active(j)) S_(me_ + j, me_ + j) = 1.0;
  diagonal_ = S_.diagonal();  // kept for the dependence test below
  schur_.compute(S_);
  if (schur_.info() != Eigen::Success) return false;
  const auto& L = schur_.matrixLLT();
  for (int r = 0; r < m; ++r) {
    const double pivot = L(r, r) * L(r, r);
    if (!(diagonal_(r) > 0.0) || !(pivot > kDependentRow * diagonal_(r))) return false;
  }
  return true;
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
    v.noalias() = W_ * t_;
    v -= rv;
    schur_.solveInPlace(v);
    t_.noalias() -= W_.transpose() * v;
  }
  for (std::size_t k = 0; k < block_sizes_.size(); ++k) {
    const int o = block_offsets_[k], s = block_sizes_[k];
    kernels::back_substitute(&blocks_(o, 0), blocks_.outerStride(), s, &t_[o]);
  }
  x = t_;
  return norm2;
}

}  // namespace hps::qp::detail
