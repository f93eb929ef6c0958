#pragma once

// The covariance of a subset simulation's level estimates as the family
// tree of its chains shows it.
//
// Level j's estimate is a mean of indicators, p̂_j = (1/N) Σ_i I(g_i > b_{j+1}),
// and log P̂ ≈ log P + Σ_j (p̂_j − p_j)/p_j. Each chain of level j starts at
// a point of level j − 1, which lies in one of that level's chains (at
// level 0: is one of its independent points), the chain's parent. With a
// chain's deviation d_c = Σ_{i in c} (I_i − p̂_j)/(N p̂_j) and a family the
// chains of one parent, level j's δ_j² = Σ_families (Σ_c d_c)² counts the
// correlation of a chain's states (Au & Beck's γ_j) and that of sibling
// chains (started at states of one chain, often the very same point), and
// Σ_parents d_parent · Σ_children d_c is the covariance of levels j − 1 and
// j (a chain deep in the region has many children, and they may hit more
// often). Levels further apart are taken as correlated by the product of the
// successive correlations between them. Nothing is assumed: every number
// comes from the simulation's own indicators and its seeds' parents.

#include <cstdint>
#include <vector>

namespace hps::uq::reliability {

class SubsetGenealogy {
 public:
  // Level 0: `points` independent points.
  explicit SubsetGenealogy(std::int64_t points);

  // The current level's indicators I(g > b_{j+1}), point after point (a
  // chain's states in a row), and its estimate p̂_j > 0.
  void add_level(const std::vector<char>& hit, double p);
  // The next level's chains, `length` states each, start at these points of
  // the current level (indices into the `hit` of the last add_level).
  void start_chains(const std::vector<std::int64_t>& seed_points, std::int64_t length);

  // √(Σ_i Σ_j ρ_ij δ_i δ_j) over the levels added, ρ_ii = 1 and ρ_ij the
  // product of the successive correlations from level i to level j.
  double cov() const;
  // δ_j per level added; the correlation of each level with the one before,
  // clipped to [0, 1], from level 1 on.
  const std::vector<double>& level_covs() const { return level_covs_; }
  const std::vector<double>& successive_correlations() const { return successive_; }

 private:
  std::int64_t points_;
  std::int64_t chain_length_ = 1;             // states per chain of the current level (level 0: 1)
  std::vector<std::int64_t> parent_;          // per chain of the current level: its parent's index
  std::vector<double> parent_deviation_;      // per chain of the level before: d_c
  std::vector<double> current_deviation_;     // per chain of the current level: d_c
  std::vector<double> level_covs_, successive_;
};

}  // namespace hps::uq::reliability
