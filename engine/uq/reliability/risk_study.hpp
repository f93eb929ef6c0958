#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "hps/invalid_setting.hpp"
#include "hps/uq/study/event.hpp"
#include "hps/uq/reliability/batch_spread.hpp"
#include "hps/uq/reliability/risk_estimate.hpp"
#include "hps/uq/reliability/risk_journal.hpp"
#include "hps/uq/reliability/risk_shard.hpp"
#include "hps/uq/reliability/subset_simulation.hpp"
#include "hps/uq/study/run_observer.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq::reliability {

struct RiskOptions {
  RiskMethod method = RiskMethod::Auto;
  // Closed loops at most (the surrogate's fit included): Monte Carlo and
  // importance sampling use exactly this many; subset simulation stops before
  // a level that would pass it; auto uses what its choice needs, up to it.
  std::int64_t max_runs = 10000;
  // Subset simulation's N, a multiple of 10; 0: from the budget
  // (subset_level_size_for_budget: m levels from the surrogate's P, the
  // screen's pass share a prior), RiskEstimate::level_runs saying which.
  std::int64_t samples_per_level = 0;
  // Subset simulation's chains (subset_simulation.hpp); delayed acceptance
  // fits the gPC surrogate first, like importance sampling, its closed loops
  // counted in max_runs; Plain needs no surrogate.
  SubsetChains subset_chains = SubsetChains::DelayedAcceptance;
  double screen_spread_scale = 1.0;  // SubsetOptions::screen_spread_scale
  double screen_margin = SubsetOptions{}.screen_margin;
  double target_cov = 0.1;                // what auto sizes its choice for
  double confidence = 0.95;
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all cores; the estimate does not depend on it
  std::int64_t max_recorded_hits = 1000;
  // Resuming (risk_journal.hpp): the closed loops of an interrupted estimate
  // of the same event with the same options, given back before any loop runs
  // (the surrogate's gPC study is run again: it does not depend on them);
  // the estimate appends every new batch and calls on_batch after it. Null:
  // no journal. Not owned; must outlive the call.
  RiskJournal* journal = nullptr;
  std::function<void(const RiskJournal&)> on_batch;
  // Several processes (MPI ranks) estimating together, each calling
  // estimate_risk with the same options: every batch of closed loops is
  // shared among them (batch_spread.hpp); the surrogate's gPC study runs
  // whole on each. Null: one process. Not owned.
  BatchSpread* spread = nullptr;
  // One shard of the estimate (risk_shard.hpp): only its batches of closed
  // loops run, each appended to `journal` (which must be given; no replay),
  // and the estimate returned is not the event's — merging the shards'
  // journals and replaying them is. Monte Carlo and importance sampling only.
  std::optional<RiskShard> shard;
  // Told how the estimate advances (null: nobody): the surrogate's gPC study
  // as a study's observer, then on_sample after every batch of closed loops
  // run — RunProgress::done the loops run so far, total those expected (the
  // budget; less what a journal gives back or other shards run; subset
  // simulation may stop before) — and on_finish at the end. Its
  // stop_requested() is asked as the gPC study asks it, then before each
  // batch and each closed loop of a batch (not with `spread`): true lets the
  // loops under way finish and throws StudyStopped, the journal holding the
  // batches that ran whole (on_batch called after each), so that a resume
  // from it has the bits of an uninterrupted estimate. Not owned.
  RunObserver* observer = nullptr;
};

// Every problem of `options`, keyed "risk.<field>"; empty when usable.
std::vector<SettingProblem> validate(const RiskOptions& options);
// Those and what makes the event or the scenario one estimate_risk cannot
// estimate, for a caller that must know before it creates anything.
std::vector<SettingProblem> validate(const Scenario& scenario, const Event& event, const RiskOptions& options);

// The event's probability on the scenario's closed loops by options.method.
// Importance sampling and auto first fit the gPC surrogate by the scenario's
// [study.gpc] settings (its closed loops count), find a Gaussian biasing
// density on the surrogate's failure region by cross-entropy, then weight
// true closed loops. auto: with the surrogate's estimate p̃ and the weight
// spread it predicts, the loops each method needs for target_cov are
//   Monte Carlo (1 − p̃)/(p̃ δ²);
//   subset c_m(1 − p0)(1 + γ̄)/(p0 δ²) per level over m = ⌈ln p̃/ln p0⌉ levels
//     (γ̄ = 2: a typical chain correlation; c_m = Σ_i Σ_j ρ̄^{|i−j|}, the
//     levels correlated as subset simulation's interval takes them; each
//     conditional level's loops times a, the share of candidates run: 1 for
//     plain chains, prior_pass_share for screened ones);
//   importance sampling unit_cov2/δ² (fit_biasing_density);
// it runs the cheapest (subset simulation when the surrogate sees no event),
// with at most the runs left under max_runs (subset simulation's N, when not
// given, the smaller of the target's and the budget's). Subset simulation
// with screened chains and N from the budget fits the biasing density too,
// for the surrogate's P. Throws one InvalidSetting listing validate(options)
// and an event or scenario it cannot estimate, and one keyed risk.max_runs
// when N from the budget comes out below 10/p0; StudyStopped when the
// observer asked to stop.
RiskEstimate estimate_risk(const Scenario& scenario, const Event& event, const RiskOptions& options);

// Monte Carlo (options.method must be MonteCarlo) of several events on one
// set of options.max_runs closed loops: every event is evaluated on each
// loop's trajectory. Each event's estimate has the bits estimate_risk gives
// it alone with the same options: the points are the same (a function of
// the seed), and so is each loop. A loop watches one state between instants
// at most, so events checked on the integration grid that watch differently
// get loops of their own (closed_loop_groups): one set of loops per group.
// `journals`: one per event (resuming, or a shard's), or empty; on_batch is
// called once per batch run, after every event's journal has it;
// options.journal must be null. The observer is told each group's loops,
// and may stop them as estimate_risk's (StudyStopped).
std::vector<RiskEstimate> estimate_monte_carlo_risks(const Scenario& scenario, const std::vector<const Event*>& events,
                                                     const RiskOptions& options,
                                                     const std::vector<RiskJournal*>& journals = {});

}  // namespace hps::uq::reliability
