#include "hps/mpc/sqp/sqp_convexification.hpp"

#include "hps/qp/block_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hps::mpc {
namespace {

template <class Workspaces>
auto* find_size(Workspaces& workspaces, int size) {
  for (auto& w : workspaces) {
    if (w.size == size) return &w;
  }
  return static_cast<typename Workspaces::value_type*>(nullptr);
}

}  // namespace

template <class Matrix>
BlockConvexification::Workspace<Matrix>::Workspace(int n)
    : size(n), block(n, n), shifted(n, n), scaled_vectors(n, n), eigen(n), clipped(n), inverse_pivots(n) {}

template <class Matrix>
bool BlockConvexification::Workspace<Matrix>::project(Eigen::Ref<Eigen::MatrixXd> target, double relative_floor) {
  // Plain loops and the QP's block Cholesky (unrolled for small blocks):
  // at these sizes Eigen's dynamic-size copy, norm and LLT cost more in
  // dispatch than in arithmetic, and this test runs on every block of every QP.
  const Eigen::Index ld = shifted.outerStride();
  double* a = shifted.data();
  double squared_norm = 0.0;
  for (int j = 0; j < size; ++j) {
    for (int i = 0; i < size; ++i) {
      const double v = target(i, j);
      a[i + j * ld] = v;
      squared_norm += v * v;
    }
  }
  const double shift = relative_floor * std::sqrt(squared_norm);
  for (int i = 0; i < size; ++i) a[i + i * ld] -= shift;
  if (qp::detail::kernels::cholesky_in_place(a, ld, size, inverse_pivots.data())) return false;
  block = target;
  eigen.compute(block);
  const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
  // A zero block gets the floor of a unit one: strictly convex all the same.
  const double floor = relative_floor * (largest > 0.0 ? largest : 1.0);
  clipped = eigen.eigenvalues().cwiseMax(floor);
  scaled_vectors.noalias() = eigen.eigenvectors() * clipped.asDiagonal();
  block.noalias() = scaled_vectors * eigen.eigenvectors().transpose();
  // Exactly symmetric, as the QP expects.
  for (int i = 0; i < size; ++i) {
    for (int j = i + 1; j < size; ++j) block(j, i) = block(i, j);
  }
  target = block;
  return true;
}

BlockConvexification::BlockConvexification(const std::vector<int>& block_sizes) : block_sizes_(block_sizes) {
  // Room for every workspace up front, so that none is ever moved: Eigen's
  // SelfAdjointEigenSolver(n) leaves its `info` member unset, and moving it
  // reads that indeterminate value (UndefinedBehaviorSanitizer stops there).
  inline_workspaces_.reserve(block_sizes_.size());
  heap_workspaces_.reserve(block_sizes_.size());
  for (const int size : block_sizes_) {
    if (size <= 0) throw std::invalid_argument("BlockConvexification: block sizes must be positive");
    if (size <= kInlineSize) {
      if (!find_size(inline_workspaces_, size)) inline_workspaces_.emplace_back(size);
    } else if (!find_size(heap_workspaces_, size)) {
      heap_workspaces_.emplace_back(size);
    }
  }
}

int BlockConvexification::project(Eigen::Ref<Eigen::MatrixXd> hessian, double relative_floor) {
  int changed = 0, offset = 0;
  for (const int size : block_sizes_) {
    auto target = hessian.block(offset, offset, size, size);
    offset += size;
    const bool projected = size <= kInlineSize ? find_size(inline_workspaces_, size)->project(target, relative_floor)
                                               : find_size(heap_workspaces_, size)->project(target, relative_floor);
    changed += projected;
  }
  return changed;
}

}  // namespace hps::mpc
