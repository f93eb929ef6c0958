#include "hps/uq/reliability/batch_spread.hpp"

#include <stdexcept>

namespace hps::uq::reliability {

std::pair<Eigen::Index, Eigen::Index> batch_share(Eigen::Index n, int index, int count) {
  const Eigen::Index q = n / count, r = n % count;
  const auto at = [&](int i) { return q * i + r * i / count; };
  return {at(index), at(index + 1)};
}

std::vector<LimitStateValues> SpreadEventLimitStates::evaluate(const Eigen::MatrixXd& z) {
  const auto [first, end] = batch_share(z.cols(), spread_.index(), spread_.count());
  const Eigen::MatrixXd share = z.middleCols(first, end - first);
  std::vector<LimitStateValues> mine;
  if (share.cols() > 0) {
    mine = inner_.evaluate(share);
  } else {
    mine.resize(static_cast<std::size_t>(inner_.events()));
    for (LimitStateValues& v : mine) {
      v.g.resize(0);
      v.time.resize(0);
    }
  }
  std::vector<LimitStateValues> all;
  for (const LimitStateValues& v : mine) {
    all.push_back(spread_.gather(v));
    if (all.back().g.size() != z.cols() || all.back().time.size() != z.cols()) {
      throw std::runtime_error("the processes' shares of a batch of closed loops do not add up to the batch");
    }
  }
  return all;
}

}  // namespace hps::uq::reliability
