#pragma once

// One run of each batch of closed loops for every event: the estimators of
// several events (Monte Carlo draws the same points for each) ask their own
// limit state for a batch, event after event; the first to ask for a batch
// runs it for all events, the others get their values from that run, bit for
// bit what a run of their own would give. It is also where closed loops are
// counted for a progress report, and where a caller's request to stop is
// asked before each batch: a batch given back from a journal or left to
// another shard never gets here.

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "hps/uq/reliability/limit_state.hpp"
#include "hps/uq/study/run_observer.hpp"

namespace hps::uq::reliability {

class SharedBatch {
 public:
  // `observer` (may be null) is told after every batch run: RunProgress with
  // the closed loops run so far, `expected` (raised to what ran when more
  // did), the failed ones and the seconds since construction; `finish` tells
  // it the end. Neither is owned; both must outlive this. With `may_stop`,
  // observer->stop_requested() is asked before each batch is run, and true
  // throws StudyStopped instead of running it: the batches before it are
  // complete (in every event's journal), the estimate is not. Without it
  // (processes that wait for each other's share of a batch) it is not asked.
  SharedBatch(EventLimitStates& loops, RunObserver* observer, std::int64_t expected, bool may_stop = true);
  ~SharedBatch();
  SharedBatch(const SharedBatch&) = delete;
  SharedBatch& operator=(const SharedBatch&) = delete;

  // Event i's limit state (0 ≤ i < loops.events()); lives as long as this.
  LimitState& event(int i);
  // observer->on_finish with the closed loops run.
  void finish();
  std::int64_t runs() const { return progress_.done; }

 private:
  class View;
  LimitStateValues values(int event, const Eigen::MatrixXd& z);

  EventLimitStates& loops_;
  RunObserver* observer_;
  bool may_stop_;
  std::vector<std::unique_ptr<View>> views_;
  Eigen::MatrixXd z_;  // the last batch run, and every event's values there
  std::vector<LimitStateValues> values_;
  bool holds_batch_ = false;
  RunProgress progress_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hps::uq::reliability
