#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hps::uq::reliability {

enum class RiskMethod { MonteCarlo, Subset, Importance, Auto };
const char* risk_method_name(RiskMethod method);  // "mc", "subset", "importance", "auto"
// Throws std::invalid_argument for another name.
RiskMethod parse_risk_method(const std::string& name);

// One evaluated point where the event happened.
struct EventHit {
  Eigen::VectorXd z;      // standard-normal coordinates
  Eigen::VectorXd theta;  // the model's parameters there
  double time = 0.0;      // the instant of the worst margin
  double margin = 0.0;    // > 0
};

// One conditional level of a subset simulation.
struct SubsetLevel {
  double threshold = 0.0;    // b_j: the level's samples have g > b_j (−∞ for level 0)
  double probability = 0.0;  // P(g > b_{j+1} | g > b_j), or P(g > 0 | g > b_j) at the last
  double gamma = 0.0;        // Au & Beck's chain-correlation factor γ_j (0 for the iid level 0)
  double acceptance = 0.0;   // share of the chains' candidates accepted (NaN for level 0)
  // The proposal's spread at the level's end: component-wise Metropolis's
  // spread, or adaptive conditional sampling's λ (NaN for level 0).
  double proposal_scale = 0.0;
  std::int64_t runs = 0;     // closed loops evaluated at this level
  // From the chains' family tree (subset_genealogy.hpp): δ_j with the
  // correlation of a chain's states and of sibling chains, and the
  // correlation with level j − 1's estimate (0 for level 0).
  double genealogy_cov = 0.0;
  double correlation_with_previous = 0.0;
  // Delayed acceptance (NaN otherwise, and for level 0): the screen's μ and s
  // (delayed_acceptance.hpp), and the share of the chains' candidates that
  // passed it to a closed loop.
  double screen_offset = 0.0, screen_spread = 0.0, screen_pass = 0.0;
};

// What an estimator says about P(event), and what it cost.
struct RiskEstimate {
  RiskMethod method = RiskMethod::MonteCarlo;
  double probability = 0.0;
  double lower = 0.0, upper = 1.0;  // the interval at `confidence`
  double confidence = 0.95;
  double cov = 0.0;  // the estimator's coefficient of variation (∞ with no hit)
  // Subset simulation: Au & Beck's CoV with the levels taken as uncorrelated,
  // √Σ_j δ_j², and their bound for fully correlated levels, Σ_j δ_j; cov,
  // which its interval comes from, lies between (subset_simulation.hpp).
  double cov_uncorrelated = 0.0, cov_correlated = 0.0;
  // Subset simulation: the CoV the chains' family tree shows (subset_genealogy.hpp),
  // a diagnostic; on the CSTR the estimates spread more than it says (BENCHMARKS.md).
  double cov_genealogy = 0.0;
  std::int64_t runs = 0;   // closed loops (limit-state evaluations) used, surrogate fit included
  std::int64_t hits = 0;   // of those, where the event happened
  std::int64_t failed_runs = 0;
  // False when a run budget or level limit stopped subset simulation before
  // any point of its last level hit: the estimate 0 says nothing then.
  bool complete = true;
  // Monte Carlo with no hit: the zero-failure bound (also the interval's upper end).
  bool zero_failure = false;
  std::vector<SubsetLevel> levels;  // subset simulation only
  // The surrogate's own estimate and the runs of its fit (importance sampling, auto).
  double surrogate_probability = -1.0;  // < 0: none
  std::int64_t surrogate_runs = 0;
  // Importance sampling: the Pareto shape k̂ of the hits' largest weights
  // (pareto_tail.hpp); at 0.7 or more the CoV and the interval are not to be
  // trusted. NaN for the other methods and below 25 hits.
  double pareto_k = std::numeric_limits<double>::quiet_NaN();
  // auto: the method chosen and the loops each was predicted to need.
  std::string choice;
  // Subset simulation whose N was not given (RiskOptions::samples_per_level
  // 0): the N it chose and why; 0 and empty when N was given.
  std::int64_t level_runs = 0;
  std::string level_runs_choice;
  std::vector<EventHit> hit_samples;  // the first max_recorded_hits
  std::string interval_kind;          // "clopper-pearson", "zero-failure", "lognormal"
};

}  // namespace hps::uq::reliability
