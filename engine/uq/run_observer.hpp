#pragma once

#include <cstdint>

namespace hps::uq {

// Where a study stands after a sample has been reduced.
struct RunProgress {
  std::int64_t done = 0;       // samples reduced so far
  std::int64_t total = 0;      // samples of the study
  std::int64_t failed = 0;     // of those done
  double elapsed_seconds = 0;  // wall time since the samples started
};

// Told how a study advances, so that a caller can report progress: the
// library itself prints nothing. The calls come from one thread at a time
// (the serial reducer), on_sample in sample-index order with done = 1, 2, ...,
// total (a resumed run starts after the samples its checkpoint holds; a shard
// counts its own samples), then on_finish once; they should return quickly
// (the reducer waits) and not throw.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_sample(const RunProgress&) {}
  virtual void on_finish(const RunProgress&) {}
  // After a checkpoint has been written (and synced): `blocks_done` of the
  // study's blocks are in it.
  virtual void on_checkpoint(std::int64_t /*blocks_done*/, std::int64_t /*blocks*/) {}
};

}  // namespace hps::uq
