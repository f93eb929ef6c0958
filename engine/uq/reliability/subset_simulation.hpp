#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hps/invalid_setting.hpp"
#include "hps/uq/reliability/limit_state.hpp"
#include "hps/uq/reliability/risk_estimate.hpp"
#include "hps/uq/reliability/subset_proposal.hpp"

namespace hps::uq::reliability {

// What a conditional level's candidate costs: Plain — its closed loop;
// DelayedAcceptance — first a screen on the surrogate, and a closed loop
// only for the candidates that pass it (delayed_acceptance.hpp).
enum class SubsetChains { Plain, DelayedAcceptance };
const char* subset_chains_name(SubsetChains chains);  // "plain", "delayed-acceptance"
// Throws std::invalid_argument for another name.
SubsetChains parse_subset_chains(const std::string& name);

struct SubsetOptions {
  // N: points per level, a multiple of 1/p0 (p0 N chains of 1/p0 states).
  std::int64_t samples_per_level = 1000;
  double p0 = 0.1;  // the conditional probability of each intermediate level; 1/p0 an integer
  // How the chains move (subset_proposal.hpp).
  SubsetProposal proposal = SubsetProposal::AdaptiveConditional;
  double proposal_spread = 1.0;  // component-wise Metropolis's spread
  int max_levels = 12;             // ends at p0^max_levels at the least
  std::int64_t max_runs = 100000;  // a level that would pass it is not started
  double confidence = 0.95;
  std::uint64_t seed = 1;
  std::int64_t max_recorded_hits = 1000;
  // ρ̄, the correlation assumed between the estimates of two successive
  // levels, for the CoV of the interval: levels i and j correlate by
  // ρ̄^{|i−j|} (each level's chains start at the points of the one before),
  // δ² = Σ_i Σ_j ρ̄^{|i−j|} δ_i δ_j; 0 gives Au & Beck's √Σ δ_j², 1 their Σ δ_j.
  double level_correlation = 0.4;
  SubsetChains chains = SubsetChains::Plain;
  // Delayed acceptance's screen w = Φ((ĝ + μ − b)/s + k): s is the
  // surrogate's error near each level's threshold (fit_surrogate_screen)
  // times screen_spread_scale, k = screen_margin. A margin keeps w near 1 over
  // the whole true region, so that the screen rejects only candidates the
  // surrogate places clearly outside and the chains mix inside as plain ones
  // do (BENCHMARKS.md measures both factors).
  double screen_spread_scale = 1.0;
  double screen_margin = 3.0;
};

// Every problem of `options`, keyed "subset.<field>"; empty when usable.
std::vector<SettingProblem> validate(const SubsetOptions& options);

// Subset simulation (Au & Beck 2001): P = p0^m · P(g > 0 | g > b_m), with the
// thresholds b_j the (1 − p0) quantiles of each level's g and the
// conditional levels sampled by p0 N Markov chains started at the previous
// level's points beyond b_j. A chain's stream is a function of (seed, level,
// chain) and the chains' closed loops of one step are one batch, so the
// estimate does not depend on the thread count. Per level δ_j² = (1 − p_j)/
// (p_j N)(1 + γ_j), γ_j from the chains' indicator correlation. Au & Beck's
// CoV √Σ δ_j² (RiskEstimate::cov_uncorrelated) takes the levels as
// uncorrelated, which they are not (each level's chains start at the
// previous level's points): its intervals are too narrow; their bound Σ δ_j
// (cov_correlated) too wide (BENCHMARKS.md). RiskEstimate::cov takes
// successive levels as correlated by level_correlation, and the interval is
// the lognormal one of it (binomial_interval.hpp). RiskEstimate::cov_genealogy
// and each level's genealogy_cov and correlation_with_previous are what the
// chains' family tree measures instead (subset_genealogy.hpp): the correlation
// it finds between levels is far below level_correlation, which is set from
// the spread of repeated estimates (BENCHMARKS.md). The chains' λ (adaptive
// conditional sampling) is updated from each step's batch in chain order.
// When max_runs or max_levels stops it before p0 N points of a level hit,
// the last level's share of hits is the conditional estimate (with its
// larger CoV); with none, the estimate is 0 and incomplete.
//
// With chains = DelayedAcceptance, `surrogate` (a cheap limit state of the
// same dimension; required then, unused otherwise) screens every candidate of
// a conditional level before its closed loop (delayed_acceptance.hpp): the
// screen of level j + 1 is fitted to g − ĝ at level j's points, and its
// uniforms come from each chain's own stream, after the candidate's draws.
// Level 0 stays plain Monte Carlo. A screened level is started if it fits in
// max_runs with 1.2 times the share of candidates the level before passed (all
// of them at level 1); where the budget ends inside a level, its remaining
// candidates are not run and their chains stay where they are, so max_runs
// holds.
// Throws InvalidSetting listing validate(options).
RiskEstimate estimate_subset(LimitState& g, const SubsetOptions& options, LimitState* surrogate = nullptr);

}  // namespace hps::uq::reliability
