#pragma once

#include <cstdint>
#include <vector>

#include "hps/uq/reduce/block_state.hpp"

namespace hps::uq {

// A node of the merge tree: the reduction of blocks [first, first + 2^level),
// cut at the study's last block.
struct BlockNode {
  int level = 0;
  std::int64_t first = 0;
  BlockState state;

  std::int64_t span() const { return std::int64_t{1} << level; }
};

// The fixed merge tree over block indices: node (l, k) covers blocks
// [k·2^l, (k+1)·2^l), is the merge of its two children (or its left child
// alone where the right one lies past the last block), and the root covers
// the study. It depends on the block count alone, so whoever reduces which
// blocks — threads, a resumed run, shards, ranks — combining the same
// blocks gives the same bits.
//
// The tree is built left to right like a binary counter: it holds the
// maximal complete nodes of the blocks pushed so far (at most one per
// level, so memory is logarithmic in the block count), and push() merges
// siblings as soon as both are there. A shard's nodes, pushed in block
// order into another tree, continue it exactly.
class BlockTree {
 public:
  BlockTree() = default;
  explicit BlockTree(std::int64_t first_block) : next_(first_block) {}

  // Appends a node that starts at next_block(), aligned to its own span
  // (what a block at level 0, or another tree's nodes, always are); throws
  // std::invalid_argument otherwise.
  void push(BlockNode node);
  std::int64_t next_block() const { return next_; }
  const std::vector<BlockNode>& nodes() const { return nodes_; }
  std::vector<BlockNode> take_nodes() && { return std::move(nodes_); }

  // The root: the held nodes merged right to left (the cut nodes of the
  // tree's right edge). The tree must have been started at block 0.
  BlockState fold() &&;

 private:
  std::vector<BlockNode> nodes_;
  std::int64_t next_ = 0;
};

}  // namespace hps::uq
