#include "engine/mpc/sqp_convexification.hpp"

#include <algorithm>
#include <stdexcept>

namespace hps::mpc {

BlockConvexification::Workspace::Workspace(int n)
    : size(n),
      block(n, n),
      shifted(n, n),
      scaled_vectors(n, n),
      cholesky(n),
      eigen(n),
      clipped(n) {}

BlockConvexification::BlockConvexification(const std::vector<int>& block_sizes) : block_sizes_(block_sizes) {
  for (const int size : block_sizes_) {
    if (size <= 0) throw std::invalid_argument("BlockConvexification: block sizes must be positive");
    const bool known = std::any_of(workspaces_.begin(), workspaces_.end(), [&](const auto& w) { return w.size == size; });
    if (!known) workspaces_.emplace_back(size);
  }
}

BlockConvexification::Workspace& BlockConvexification::workspace(int size) {
  for (auto& w : workspaces_) {
    if (w.size == size) return w;
  }
  throw std::logic_error("BlockConvexification: unknown block size");
}

int BlockConvexification::project(Eigen::Ref<Eigen::MatrixXd> hessian, double relative_floor) {
  int changed = 0;
  int offset = 0;
  for (const int size : block_sizes_) {
    Workspace& w = workspace(size);
    auto target = hessian.block(offset, offset, size, size);
    offset += size;
    w.block = target;
    // max|λ| ≤ ‖B‖_F: a cheap bound that makes the floor scale-free.
    const double floor = relative_floor * w.block.norm();
    w.shifted = w.block;
    w.shifted.diagonal().array() -= floor;
    w.cholesky.compute(w.shifted);
    if (w.cholesky.info() == Eigen::Success) continue;
    w.eigen.compute(w.block);
    const double largest = w.eigen.eigenvalues().cwiseAbs().maxCoeff();
    w.clipped = w.eigen.eigenvalues().cwiseMax(relative_floor * largest);
    if (!(largest > 0.0)) w.clipped.setConstant(relative_floor);  // a zero block: make it strictly convex
    w.scaled_vectors.noalias() = w.eigen.eigenvectors() * w.clipped.asDiagonal();
    target.noalias() = w.scaled_vectors * w.eigen.eigenvectors().transpose();
    // Exactly symmetric, as the QP expects.
    for (int i = 0; i < size; ++i) {
      for (int j = i + 1; j < size; ++j) target(j, i) = target(i, j);
    }
    ++changed;
  }
  return changed;
}

}  // namespace hps::mpc
