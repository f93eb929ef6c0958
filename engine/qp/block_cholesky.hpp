#pragma once
// The Cholesky factors of H's diagonal blocks, shared by the KKT systems of
// both QP solvers (internal).

#include "hps/qp/block_kernels.hpp"

#include <Eigen/Core>

#include <vector>

namespace hps::qp::detail {

/// L_k L_kᵀ = block k of H (after the caller's change to it), block by
/// block: block k's factor is the lower triangle of factors()'s rows
/// offsets()[k] … and first sizes()[k] columns, and the reciprocals of its
/// diagonal are inverse_diagonal()'s entries offsets()[k] …. Sizes are
/// fixed by the constructor; nothing allocates afterwards.
class BlockCholesky {
 public:
  BlockCholesky() = default;
  /// The block sizes sum to n; none: H is one dense block.
  BlockCholesky(int n, const std::vector<int>& sizes);

  const std::vector<int>& offsets() const { return offsets_; }
  const std::vector<int>& sizes() const { return sizes_; }
  const Eigen::MatrixXd& factors() const { return factors_; }
  const Eigen::VectorXd& inverse_diagonal() const { return inverse_diagonal_; }

  /// Copies each diagonal block of H, lets prepare(offset, block) change
  /// the copy (an Eigen block of it, sizes × sizes), and factors it. False
  /// as soon as a block is not numerically positive definite.
  template <class Prepare>
  bool factor(const Eigen::MatrixXd& H, Prepare&& prepare) {
    for (std::size_t k = 0; k < sizes_.size(); ++k)
      if (!factor_block(k, H, prepare)) return false;
    return true;
  }

  /// factor() for block k alone.
  template <class Prepare>
  bool factor_block(std::size_t k, const Eigen::MatrixXd& H, Prepare&& prepare) {
    const Eigen::Index ld = factors_.outerStride(), ldh = H.outerStride();
    const int o = offsets_[k], s = sizes_[k];
    // A plain copy: Eigen's dynamic-size block assignment costs several
    // times its arithmetic at 4 × 4.
    for (int j = 0; j < s; ++j)
      for (int i = 0; i < s; ++i) factors_.data()[o + i + j * ld] = H.data()[o + i + (o + j) * ldh];
    auto block = factors_.block(o, 0, s, s);
    prepare(o, block);
    return kernels::cholesky_in_place(&factors_(o, 0), factors_.outerStride(), s, &inverse_diagonal_[o]);
  }

  /// x ← L⁻¹ x.
  void forward_substitute(Eigen::VectorXd& x) const;
  /// x ← L⁻ᵀ x.
  void back_substitute(Eigen::VectorXd& x) const;
  /// out = H x, reading H's diagonal blocks only.
  void multiply(const Eigen::MatrixXd& H, const Eigen::VectorXd& x, Eigen::VectorXd& out) const;

 private:
  std::vector<int> offsets_, sizes_;
  Eigen::MatrixXd factors_;           // n × largest block
  Eigen::VectorXd inverse_diagonal_;  // n: 1 / L_ii
};

}  // namespace hps::qp::detail
