#include "hps/uq/reduce/block_tree.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace hps::uq {

void BlockTree::push(BlockNode node) {
  if (node.first != next_ || node.level < 0 || node.level > 62 || node.first % node.span() != 0) {
    throw std::invalid_argument("BlockTree::push: a node at level " + std::to_string(node.level) + " from block " +
                                std::to_string(node.first) + " does not continue a tree that ends at block " +
                                std::to_string(next_));
  }
  next_ = node.first + node.span();
  nodes_.push_back(std::move(node));
  // Merge the two last nodes while they are the two children of one node.
  while (nodes_.size() >= 2) {
    BlockNode& left = nodes_[nodes_.size() - 2];
    BlockNode& right = nodes_.back();
    if (left.level != right.level || (left.first >> left.level) % 2 != 0) break;
    left.state.merge(std::move(right.state));
    ++left.level;
    nodes_.pop_back();
  }
}

BlockState BlockTree::fold() && {
  if (nodes_.empty()) throw std::logic_error("BlockTree::fold: no blocks");
  if (nodes_.front().first != 0) throw std::logic_error("BlockTree::fold: the tree does not start at block 0");
  BlockState root = std::move(nodes_.back().state);
  for (std::size_t i = nodes_.size() - 1; i-- > 0;) {
    BlockState left = std::move(nodes_[i].state);
    left.merge(std::move(root));
    root = std::move(left);
  }
  nodes_.clear();
  return root;
}

}  // namespace hps::uq
