#pragma once

#include <cstdint>
#include <optional>

#include "hps/uq/reduce/block_tree.hpp"
#include "hps/uq/distribution/study_state.hpp"

namespace hps::uq {

// Where a study spread over several processes (MPI ranks) gets its blocks
// and sends them: a source of block indices and a sink for reduced blocks.
// The engine knows nothing of how the processes talk; the program supplies
// an implementation (tools/hps_mpi/ for Open MPI) and run_distributed
// (run.hpp) calls it. Blocks come in any order, each to one process; a
// block's state is the same bits whichever process reduces it, and the one
// process that finishes the study folds them into the fixed tree in block
// order (BlockOrder, block_order.hpp), so the result is that of one run.
class BlockExchange {
 public:
  virtual ~BlockExchange() = default;

  // Once, before anything else, with the study's state before any block
  // (identity, options, dimensions, block count): what a block sent
  // elsewhere is wrapped in (a StudyState of one block, study_state.hpp)
  // and what the receiver checks it against.
  virtual void start(const StudyState& study) = 0;
  // The next block for this process to run, or -1 when none is left (and
  // from then on). Called from one thread at a time.
  virtual std::int64_t next_block() = 0;
  // A block this process has reduced, whole; it may be called while another
  // thread is in next_block().
  virtual void block_done(std::int64_t block, BlockState&& state) = 0;
  // Samples reduced elsewhere and already here (progress reports only).
  virtual std::int64_t samples_elsewhere() const { return 0; }
  // After this process's last block: on the process that finishes the
  // study, the merge tree of every block (started at block 0); on the
  // others nothing. Throws when a block is missing or cannot be used.
  virtual std::optional<BlockTree> finish() = 0;
};

}  // namespace hps::uq
