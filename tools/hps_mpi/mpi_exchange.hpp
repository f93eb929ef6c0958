#pragma once

#include <mpi.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "hps/uq/distribution/block_exchange.hpp"
#include "hps/uq/distribution/block_order.hpp"
#include "hps/uq/distribution/study_state.hpp"

namespace hps::mpi {

// uq::BlockExchange over MPI ranks. Rank 0 hands out block indices on
// request, first come first served (a slow region of θ keeps one rank busy
// while the others take the blocks after it), computes blocks itself, and
// folds every block, its own and those sent to it, into the fixed tree in
// block order (uq::BlockOrder). A block travels as the bytes of the state
// file format (uq::encode_state of a one-block StudyState: versioned,
// CRC-checked, every length checked on arrival), and rank 0 checks it is of
// its own study. The messages (tags below) are:
//   worker → 0  kAsk   (empty)            0 → worker  kGive  (int64 block, -1: none left)
//   worker → 0  kBlock (state file bytes)
// Rank 0 serves them on a thread of its own that polls (MPI_Iprobe, then a
// short sleep), so that waiting costs no core: Open MPI's blocking calls
// spin. Needs MPI_THREAD_SERIALIZED: on rank 0 that thread alone calls MPI
// while a study runs; on a worker the flow graph's threads call it one at a
// time (under mpi_).
class MpiExchange : public uq::BlockExchange {
 public:
  // `open` is set from here until finish() has done its part, so that an
  // error in between (when other ranks would wait for this one) ends all.
  MpiExchange(MPI_Comm comm, bool& open);
  ~MpiExchange() override;
  MpiExchange(const MpiExchange&) = delete;
  MpiExchange& operator=(const MpiExchange&) = delete;

  void start(const uq::StudyState& study) override;
  std::int64_t next_block() override;
  void block_done(std::int64_t block, uq::BlockState&& state) override;
  std::int64_t samples_elsewhere() const override;
  std::optional<uq::BlockTree> finish() override;


 private:
  void serve();                                    // rank 0's thread
  void receive_block(int source, int bytes);       // rank 0, under mutex_
  std::int64_t take_block();                       // rank 0, under mutex_
  void wait(MPI_Request& request);                 // workers: polls, under mpi_
  int rank_ = 0, ranks_ = 1;
  MPI_Comm comm_;
  bool& open_;
  uq::StudyState study_;  // no blocks: the header of every block sent

  // Rank 0.
  mutable std::mutex mutex_;  // the fields below
  uq::BlockOrder order_;
  std::int64_t next_ = 0, local_samples_ = 0;
  // What the messages cost (logged at info by finish(); BENCHMARKS.md):
  // rank 0 the blocks received and the time to receive, check and fold
  // them; workers the blocks sent, the time to encode and send them, and
  // the requests and the time they waited for an answer.
  std::int64_t blocks_ = 0, bytes_ = 0, requests_ = 0;
  double block_seconds_ = 0.0, request_seconds_ = 0.0;
  std::exception_ptr error_;
  std::thread server_;
  std::atomic<bool> stop_{false};

  // Workers: MPI calls from the flow graph's threads, one at a time.
  std::mutex mpi_;
  bool none_left_ = false;
};

}  // namespace hps::mpi
