#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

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
  // Asked before each sample is started, from the thread that hands out the
  // samples (which may run beside the other calls): true stops the study
  // cooperatively (a caller that was interrupted, e.g. Ctrl-C in Python).
  // The samples under way are finished, the checkpoint is written (when
  // RunOptions::checkpoint names one) and the run throws StudyStopped; a
  // resume continues to the same bits as an uninterrupted run. Studies that
  // run outside the block runner (gPC on Leja points, split at kinks) and
  // distributed runs (whose other processes wait for this one's blocks) do
  // not ask. The risk estimates (reliability/risk_study.hpp) ask before each
  // batch of closed loops and before each loop of a batch, one call at a
  // time but from their workers' threads: true finishes the loops under way,
  // drops the batch they belong to and throws StudyStopped, the journal
  // holding the batches before it.
  virtual bool stop_requested() { return false; }
};

// Thrown by a run or a risk estimate whose observer asked it to stop.
class StudyStopped : public std::runtime_error {
 public:
  explicit StudyStopped(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace hps::uq
