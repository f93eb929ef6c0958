#pragma once

#include <cstdint>
#include <map>

#include "hps/uq/reduce/block_tree.hpp"

namespace hps::uq {

// Blocks that arrive in any order (from other processes, or from threads
// that ran later blocks first) into the fixed merge tree in block order:
// a block is held until every block before it is in, then pushed. It holds
// only the blocks finished after the oldest one still running: with blocks
// handed out in order that is about the blocks in flight (ranks × a few);
// one block far slower than the rest holds back those finished meanwhile
// (a block's state is that of one tree node: 23 KB for the CSTR).
class BlockOrder {
 public:
  BlockOrder() = default;
  explicit BlockOrder(std::int64_t block_count) : block_count_(block_count) {}

  // Adds block `block`; throws std::invalid_argument for a block outside
  // [0, block_count) or one already given (naming it).
  void add(std::int64_t block, BlockState&& state);

  std::int64_t block_count() const { return block_count_; }
  std::int64_t blocks_in() const { return in_; }
  std::int64_t samples_in() const { return samples_; }
  std::size_t held() const { return held_.size(); }
  bool complete() const { return tree_.next_block() == block_count_; }

  // The tree of every block; throws std::invalid_argument naming the first
  // missing block when one is.
  BlockTree take_tree() &&;

 private:
  std::int64_t block_count_ = 0;
  std::int64_t in_ = 0, samples_ = 0;
  std::map<std::int64_t, BlockState> held_;
  BlockTree tree_;
};

}  // namespace hps::uq
