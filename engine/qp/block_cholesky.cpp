#include "hps/qp/block_cholesky.hpp"

#include <algorithm>

namespace hps::qp::detail {

BlockCholesky::BlockCholesky(int n, const std::vector<int>& sizes) : sizes_(sizes) {
  if (sizes_.empty() && n > 0) sizes_.push_back(n);
  int largest = 0, offset = 0;
  for (const int size : sizes_) {
    offsets_.push_back(offset);
    offset += size;
    largest = std::max(largest, size);
  }
  factors_.setZero(n, largest);
  inverse_diagonal_.setZero(n);
}

void BlockCholesky::forward_substitute(Eigen::VectorXd& x) const {
  for (std::size_t k = 0; k < sizes_.size(); ++k) {
    const int o = offsets_[k];
    kernels::forward_substitute(&factors_(o, 0), factors_.outerStride(), &inverse_diagonal_[o], sizes_[k], &x[o]);
  }
}

void BlockCholesky::back_substitute(Eigen::VectorXd& x) const {
  for (std::size_t k = 0; k < sizes_.size(); ++k) {
    const int o = offsets_[k];
    kernels::back_substitute(&factors_(o, 0), factors_.outerStride(), &inverse_diagonal_[o], sizes_[k], &x[o]);
  }
}

void BlockCholesky::multiply(const Eigen::MatrixXd& H, const Eigen::VectorXd& x, Eigen::VectorXd& out) const {
  const Eigen::Index ld = H.outerStride();
  for (std::size_t k = 0; k < sizes_.size(); ++k) {
    const int o = offsets_[k];
    kernels::block_multiply(H.data() + o + o * ld, ld, sizes_[k], x.data() + o, out.data() + o);
  }
}

}  // namespace hps::qp::detail
