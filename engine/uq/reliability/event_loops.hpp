#pragma once

// The closed loops of one estimate as its estimator sees them, for one event
// or for several events answered by the same loops (closed_loop_groups):
// each batch run once for all the events (shared_batch.hpp), shared among
// processes (batch_spread.hpp), given back from each event's journal
// (risk_journal.hpp) or cut to a shard (risk_shard.hpp), the closed loops run
// told to an observer, which may ask them to stop: before each batch and
// before each loop of a batch (RunObserver::stop_requested; not with
// `spread`) — then the estimator's limit state throws StudyStopped, every
// journal holding the batches that ran whole and none of the batch cut off.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "hps/uq/reliability/batch_spread.hpp"
#include "hps/uq/reliability/closed_loop_limit_state.hpp"
#include "hps/uq/reliability/risk_journal.hpp"
#include "hps/uq/reliability/risk_shard.hpp"
#include "hps/uq/reliability/shared_batch.hpp"

namespace hps::uq::reliability {

struct EventLoopsOptions {
  int threads = 1;
  BatchSpread* spread = nullptr;       // several processes, or null
  std::optional<RiskShard> shard;      // then every event needs a journal (its own batches go there)
  // One per event (null entries: no journal), or empty: none.
  std::vector<RiskJournal*> journals;
  // Called after each batch that ran, once every event's journal has it
  // (the last event's journal is passed).
  std::function<void(const RiskJournal&)> on_batch;
  RunObserver* observer = nullptr;
  std::int64_t expected_runs = 0;  // for the observer's total
};

class EventLoops {
 public:
  EventLoops(const Scenario& scenario, std::vector<Event> events, const EventLoopsOptions& options);
  ~EventLoops();
  EventLoops(const EventLoops&) = delete;
  EventLoops& operator=(const EventLoops&) = delete;

  // Event i's limit state, for its estimator.
  LimitState& event(std::size_t i) { return *limit_states_[i]; }
  std::vector<LimitState*> events() { return limit_states_; }
  // Tells the observer the end (SharedBatch::finish).
  void finish() { batch_->finish(); }

 private:
  ClosedLoopEvents loops_;
  std::optional<SpreadEventLimitStates> spread_;
  std::optional<SharedBatch> batch_;
  std::vector<std::unique_ptr<LimitState>> wrappers_;
  std::vector<LimitState*> limit_states_;
};

// The closed loops an estimate of `runs` points in batches of `batch` is
// expected to run: its shard's batches (b mod K = i) with a shard, else those
// that `journal` (may be null) does not hold.
std::int64_t expected_runs(std::int64_t runs, std::int64_t batch, const std::optional<RiskShard>& shard,
                           const RiskJournal* journal);

}  // namespace hps::uq::reliability
