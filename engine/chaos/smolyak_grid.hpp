#pragma once

// Smolyak sparse grids built from 1-D Gauss rules of each germ, by the
// combination technique:
//
//   A(k, d) = Σ_{k+1 ≤ |ℓ| ≤ k+d} (-1)^{k+d-|ℓ|} C(d-1, k+d-|ℓ|) Q_{ℓ_1} ⊗ … ⊗ Q_{ℓ_d},
//
// with 1-based 1-D levels ℓ_i ≥ 1 and the grid level k ≥ 0 (level 0 is the
// single node at the germs' Gauss 1-point node, i.e. their means). Nodes
// shared by several tensor grids are merged and their weights summed; for
// Gauss rules only the origin of symmetric germs is shared (every odd rule
// contains it, and gauss_rule() makes it exactly 0).
//
// Exactness: Q_ℓ is exact to degree 2ℓ - 1 under either growth rule, and
// then A(k, d) integrates every polynomial of total degree ≤ 2k + 1 exactly
// (the Smolyak sum telescopes per monomial as soon as Σ_i ⌊α_i / 2⌋ ≤ k).

#include <vector>

#include "hps/chaos/germ.hpp"
#include "hps/chaos/grid.hpp"

namespace hps::chaos {

enum class SmolyakGrowth {
  // Q_ℓ has ℓ points. Fewest nodes for a given total-degree exactness with
  // non-nested Gauss rules, so the default for collocation gPC.
  Linear,
  // Q_ℓ has 2^ℓ - 1 points (1, 3, 7, 15, ...), the convention of Burkardt's
  // sparse_grid_gl (kept for comparison with published node counts).
  Exponential,
};

struct SmolyakOptions {
  SmolyakGrowth growth = SmolyakGrowth::Linear;
};

// Points of the 1-D rule at 1-based level ℓ under a growth rule.
int smolyak_points(SmolyakGrowth growth, int level_1d);

// Node order is lexicographic in the germ coordinates (deterministic).
// Weights sum to 1 and may be negative. Tested for 2 ≤ d ≤ 10; d = 1 gives
// the (k + 1)-point Gauss rule (linear growth).
//
// Node counts with linear growth and symmetric germs (Hermite, Legendre),
// levels 0, 1, 2, ...:
//   d = 2:  1, 5, 13, 29, 53, 89, 137
//   d = 3:  1, 7, 25, 69, 165, 351, 681
//   d = 10: 1, 21, 221, 1581, 8761, 40405
// (germs without the shared origin, e.g. Laguerre, give a few more). With
// exponential growth they are Burkardt's sparse_grid_gl counts wherever his
// table has no node of zero weight (d ≥ 3, level ≤ 5; see the tests).
Grid smolyak_grid(const std::vector<Germ>& germs, int level, const SmolyakOptions& options = {});

}  // namespace hps::chaos
