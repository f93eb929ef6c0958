#include "hps/uq/distribution/block_order.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace hps::uq {

void BlockOrder::add(std::int64_t block, BlockState&& state) {
  if (block < 0 || block >= block_count_) {
    throw std::invalid_argument("block " + std::to_string(block) + " is not a block of this study (it has " +
                                std::to_string(block_count_) + ")");
  }
  if (block < tree_.next_block() || held_.count(block) != 0) {
    throw std::invalid_argument("block " + std::to_string(block) + " arrived twice");
  }
  ++in_;
  samples_ += state.samples;
  held_.emplace(block, std::move(state));
  // Push the run of consecutive blocks that now starts at the tree's end.
  for (auto it = held_.begin(); it != held_.end() && it->first == tree_.next_block(); it = held_.erase(it)) {
    tree_.push({0, it->first, std::move(it->second)});
  }
}

BlockTree BlockOrder::take_tree() && {
  if (!complete()) {
    throw std::invalid_argument("block " + std::to_string(tree_.next_block()) + " of " + std::to_string(block_count_) +
                                " never arrived");
  }
  return std::move(tree_);
}

}  // namespace hps::uq
