#include "hps/uq/reliability/batch_spread.hpp"

#include <stdexcept>

namespace hps::uq::reliability {

std::pair<Eigen::Index, Eigen::Index> batch_share(Eigen::Index n, int index, int count) {
  const Eigen::Index q = n / count, r = n % count;
  const auto at = [&](int i) { return q * i + r * i / count; };
  return {at(index), at(index + 1)};
}

LimitStateValues SpreadLimitState::evaluate(const Eigen::MatrixXd& z) {
  const auto [first, end] = batch_share(z.cols(), spread_.index(), spread_.count());
  const Eigen::MatrixXd share = z.middleCols(first, end - first);
  LimitStateValues mine;
  if (share.cols() > 0) {
    mine = inner_.evaluate(share);
  } else {
    mine.g.resize(0);
    mine.time.resize(0);
  }
  LimitStateValues all = spread_.gather(mine);
  if (all.g.size() != z.cols() || all.time.size() != z.cols()) {
    throw std::runtime_error("the processes' shares of a batch of closed loops do not add up to the batch");
  }
  return all;
}

}  // namespace hps::uq::reliability
