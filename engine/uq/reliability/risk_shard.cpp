#include "hps/uq/reliability/risk_shard.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace hps::uq::reliability {

LimitStateValues ShardLimitState::evaluate(const Eigen::MatrixXd& z) {
  const long long batch = batches_++;
  if (batch % shard_.count == shard_.index) {
    LimitStateValues v = inner_.evaluate(z);
    own_.batches.push_back({z, v});
    return v;
  }
  LimitStateValues none;
  none.g = Eigen::VectorXd::Constant(z.cols(), -std::numeric_limits<double>::infinity());
  none.time = Eigen::VectorXd::Constant(z.cols(), std::numeric_limits<double>::quiet_NaN());
  return none;
}

RiskJournal interleave_shard_journals(const std::vector<const RiskJournal*>& shards) {
  const auto k = static_cast<long long>(shards.size());
  if (k < 1) throw std::invalid_argument("no shards to merge");
  long long total = 0;
  for (const RiskJournal* s : shards) total += static_cast<long long>(s->batches.size());
  for (long long i = 0; i < k; ++i) {
    // Batches b < total with b mod K = i.
    const long long expected = total > i ? (total - i + k - 1) / k : 0;
    const auto has = static_cast<long long>(shards[static_cast<std::size_t>(i)]->batches.size());
    if (has != expected) {
      throw std::invalid_argument("shard " + std::to_string(i) + " of " + std::to_string(k) + " holds " +
                                  std::to_string(has) + " batches of closed loops, but " + std::to_string(expected) +
                                  " in an estimate of " + std::to_string(total) + " batches cut " + std::to_string(k) +
                                  " ways (a shard of another estimate, or one that did not finish)");
    }
  }
  RiskJournal whole;
  whole.batches.reserve(static_cast<std::size_t>(total));
  for (long long b = 0; b < total; ++b) {
    whole.batches.push_back(shards[static_cast<std::size_t>(b % k)]->batches[static_cast<std::size_t>(b / k)]);
  }
  return whole;
}

}  // namespace hps::uq::reliability
