#pragma once

#include <cstdint>
#include <string>

#include "hps/uq/reliability/subset_simulation.hpp"

namespace hps::uq::reliability {

// The share a of a conditional level's candidates assumed to cost a closed
// loop before any level has run: every one for plain chains; for screened
// ones the surrogate rejects about half of them on the CSTR's events (0.35–0.5
// measured, 0.77 with a poorer surrogate; BENCHMARKS.md).
double prior_pass_share(SubsetChains chains);

// m = ⌈ln p / ln p0⌉, at least 1 and at most max_levels: the levels 0 … m − 1
// subset simulation runs for P = p, the last one with p0 N or more points
// beyond 0.
int predicted_subset_levels(double probability, double p0, int max_levels);

// The closed loops of m levels of N points, N + ⌈(m − 1)(1 − p0) a N⌉.
std::int64_t predicted_subset_runs(std::int64_t per_level, int levels, double p0, double pass_share);

// N chosen from a budget of closed loops.
struct LevelSizeChoice {
  std::int64_t samples_per_level = 0;  // a multiple of 1/p0; below 10/p0 when the budget is too small
  int levels = 0;                      // the m it was sized for
  double pass_share = 1.0;             // the a it was sized with
  std::string reason;                  // why, in words (risk.json, the printout)
};

// The largest N, a multiple of 1/p0, with which m levels start within
// `budget` closed loops as estimate_subset decides it: level 1 when N +
// (1 − p0) N fit (nothing is known of the screen yet), each later level when
// the loops so far and (1 − p0) N min(1, 1.2 a) fit; with a the prior pass
// share the last level's start asks N (1 + (1 − p0)(a (m − 2) + min(1, 1.2 a))).
// m follows from `probability` (an estimate of P, the surrogate's); without
// one (≤ 0 or NaN) N is 1000 — the common choice, deeper events reached by
// as many more levels as the budget holds — lowered so that three levels
// (P down to about p0³) fit a smaller budget.
LevelSizeChoice subset_level_size_for_budget(std::int64_t budget, double probability, SubsetChains chains, double p0,
                                             int max_levels);

// The smallest budget whose level size from the budget is `smallest_level`
// or more, as far as it is known before any closed loop runs: plain chains
// have no estimate of P, so three levels must fit; screened chains learn m
// from the surrogate, so only the level itself is known to be needed.
std::int64_t smallest_budget_for_level_size(std::int64_t smallest_level, SubsetChains chains, double p0);

}  // namespace hps::uq::reliability
