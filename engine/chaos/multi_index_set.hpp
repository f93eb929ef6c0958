#pragma once

// Sets of multi-indices α ∈ ℕ^d that select the terms Φ_α = Π_i Φ_{α_i}(ξ_i)
// of a polynomial chaos. Indices are stored as the rows of an integer matrix
// in graded order: by total degree |α|, and within one degree in reverse
// lexicographic order (the first coordinate falls fastest), so that row 0 is
// the constant term and, in 2-D, the order reads
//   (0,0) (1,0) (0,1) (2,0) (1,1) (0,2) ...

#include <Eigen/Core>
#include <vector>

namespace hps::chaos {

class MultiIndexSet {
 public:
  using IndexMatrix = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // |α| ≤ p; size (d + p)! / (d! p!).
  static MultiIndexSet total_degree(int dim, int p);
  // α_i ≤ max_degree[i] for every i; size Π (max_degree[i] + 1).
  static MultiIndexSet tensor(const std::vector<int>& max_degree_per_dim);
  // Hyperbolic cross: (Σ_i α_i^q)^{1/q} ≤ p with 0 < q ≤ 1 (q = 1 is the
  // total-degree set; smaller q drops high-order interactions first).
  static MultiIndexSet hyperbolic(int dim, int p, double q);
  // Any set of distinct non-negative multi-indices (one per row), put into
  // the graded order above (the adaptive sparse grid builds its own sets).
  static MultiIndexSet from_indices(const std::vector<std::vector<int>>& indices);
  // Whether every α − e_i (α_i > 0) of every α is in the set too.
  bool downward_closed() const;

  int size() const { return static_cast<int>(indices_.rows()); }
  int dim() const { return static_cast<int>(indices_.cols()); }
  const IndexMatrix& indices() const { return indices_; }
  // α_i of the k-th multi-index.
  int operator()(int k, int i) const { return indices_(k, i); }
  // |α| of the k-th multi-index.
  int total_degree_of(int k) const { return indices_.row(k).sum(); }
  // max_k α_i over the set (the highest univariate degree dimension i needs).
  int max_degree(int i) const;
  // max_k |α| over the set.
  int max_total_degree() const;

 private:
  explicit MultiIndexSet(IndexMatrix indices) : indices_(std::move(indices)) {}
  IndexMatrix indices_;
};

}  // namespace hps::chaos
