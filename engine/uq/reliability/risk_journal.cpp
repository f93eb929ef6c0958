#include "hps/uq/reliability/risk_journal.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

namespace hps::uq::reliability {

std::int64_t RiskJournal::runs() const {
  std::int64_t n = 0;
  for (const JournalBatch& b : batches) n += b.z.cols();
  return n;
}

JournaledLimitState::JournaledLimitState(LimitState& inner, RiskJournal& journal,
                                         std::function<void(const RiskJournal&)> on_batch)
    : inner_(inner), journal_(journal), on_batch_(std::move(on_batch)) {}

LimitStateValues JournaledLimitState::evaluate(const Eigen::MatrixXd& z) {
  if (replayed_ < journal_.batches.size()) {
    const JournalBatch& b = journal_.batches[replayed_];
    // Bits, not values: the same estimate asks for the very same doubles.
    if (b.z.rows() != z.rows() || b.z.cols() != z.cols() ||
        (z.size() > 0 && std::memcmp(b.z.data(), z.data(), sizeof(double) * static_cast<std::size_t>(z.size())) != 0)) {
      throw std::runtime_error("the checkpoint's batch " + std::to_string(replayed_ + 1) +
                               " was run at other points: it is of another estimate");
    }
    ++replayed_;
    return b.values;
  }
  JournalBatch b{z, inner_.evaluate(z)};
  journal_.batches.push_back(b);
  replayed_ = journal_.batches.size();
  if (on_batch_) on_batch_(journal_);
  return b.values;
}

}  // namespace hps::uq::reliability
