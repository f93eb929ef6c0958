#include "hps/uq/reliability/event_loops.hpp"

#include <algorithm>
#include <stdexcept>

namespace hps::uq::reliability {

EventLoops::EventLoops(const Scenario& scenario, std::vector<Event> events, const EventLoopsOptions& o)
    : loops_(scenario, std::move(events), o.threads) {
  const auto n = static_cast<std::size_t>(loops_.events());
  if (!o.journals.empty() && o.journals.size() != n) {
    throw std::invalid_argument("EventLoops: one journal per event, or none");
  }
  const auto journal = [&](std::size_t i) { return o.journals.empty() ? nullptr : o.journals[i]; };
  if (o.shard) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!journal(i)) throw std::invalid_argument("EventLoops: a shard needs a journal per event for its closed loops");
    }
  }
  EventLimitStates* shared = &loops_;
  if (o.spread) shared = &spread_.emplace(loops_, *o.spread);
  // Processes that share a batch wait for each other's share: one of them
  // may not stop alone.
  const bool may_stop = o.observer && !o.spread;
  batch_.emplace(*shared, o.observer, o.expected_runs, may_stop);
  if (may_stop) loops_.stop_when([observer = o.observer] { return observer->stop_requested(); });
  for (std::size_t i = 0; i < n; ++i) {
    LimitState& view = batch_->event(static_cast<int>(i));
    if (o.shard) {
      wrappers_.push_back(std::make_unique<ShardLimitState>(view, *o.shard, *journal(i)));
    } else if (journal(i)) {
      // Every event is asked for a batch in event order: the last one's
      // journal completes the batch.
      wrappers_.push_back(std::make_unique<JournaledLimitState>(
          view, *journal(i), i + 1 == n ? o.on_batch : std::function<void(const RiskJournal&)>()));
    } else {
      limit_states_.push_back(&view);
      continue;
    }
    limit_states_.push_back(wrappers_.back().get());
  }
}

EventLoops::~EventLoops() = default;

std::int64_t expected_runs(std::int64_t runs, std::int64_t batch, const std::optional<RiskShard>& shard,
                           const RiskJournal* journal) {
  if (shard) {
    std::int64_t own = 0;
    for (std::int64_t b = 0; b * batch < runs; ++b) {
      if (b % shard->count == shard->index) own += std::min(batch, runs - b * batch);
    }
    return own;
  }
  return std::max<std::int64_t>(0, runs - (journal ? journal->runs() : 0));
}

}  // namespace hps::uq::reliability
