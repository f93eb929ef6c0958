#include "hps/uq/study/validate_run_options.hpp"

#include <algorithm>
#include <cstdint>
#include <string>

#include "hps/chaos/quadrature.hpp"

namespace hps::uq {

namespace {

// A million closed loops a day is a large machine's pace: 10^12 samples is
// beyond any study, and keeps every count of samples and blocks far from
// overflowing.
constexpr std::int64_t kMaxSamples = 1000000000000;

// The largest Gauss rule per parameter: the weights of larger rules lose
// their accuracy in double precision (the Christoffel numbers at the outer
// Hermite nodes underflow), and a tensor grid beyond it is no study.
constexpr int kMaxGaussPoints = chaos::kMaxGaussRulePoints;

// The checks of the gPC settings that apply to `g.algorithm`; the early
// returns skip what that algorithm does not read.
void check_gpc(std::vector<SettingProblem>& problems, const RunOptions& options, int dimension) {
  const auto fail = [&problems](const std::string& key, const std::string& expectation) {
    problems.push_back({key, expectation});
  };
  const GpcOptions& g = options.gpc;
  if (!(g.tolerance >= 0.0 && g.tolerance < 1.0)) {
    fail("study.gpc.tolerance", "expected a relative tolerance in (0, 1), or 0 for the fixed grid");
  }
  if (g.max_runs < 1 || g.max_runs > 100000) {
    fail("study.gpc.max_runs", "expected a budget of closed loops in [1, 100000]");
  }
  if (g.algorithm == GpcAlgorithm::Adaptive && !(g.tolerance > 0.0)) {
    fail("study.gpc.tolerance", "expected a relative tolerance in (0, 1) for the adaptive grid");
  }
  const bool kinks_by_regression = g.algorithm == GpcAlgorithm::KinkSplit && dimension >= kKinkRegressionDimension;
  if (g.algorithm == GpcAlgorithm::Regression || g.algorithm == GpcAlgorithm::Automatic ||
      options.mc.control_variate || kinks_by_regression) {
    if (g.max_degree < 1 || g.max_degree > 20) {
      fail("study.gpc.max_degree", "expected a largest degree in [1, 20]");
    }
    if (!(g.q > 0.0 && g.q <= 1.0)) fail("study.gpc.q", "expected a hyperbolic-cross exponent in (0, 1]");
  }
  if (options.mc.stratified &&
      (!options.mc.control_variate || dimension < kKinkRegressionDimension ||
       options.mc.samples < minimum_slab_split_runs(dimension))) {
    fail("study.mc.stratified", "expected a control variate with at least " +
                                    std::to_string(kKinkRegressionDimension) + " parameters and " +
                                    std::to_string(minimum_slab_split_runs(dimension)) +
                                    " samples (an axial pilot and one stratum), as resolve_algorithm sets it");
  }
  if (options.mc.stratified && !(g.kink_reach > 0.0 && g.kink_reach <= 8.0)) {
    fail("study.gpc.kink_reach", "expected a reach in standard deviations in (0, 8] (the strata are cut within it)");
  }
  if (options.mc.stratified && options.mc.sampling != Sampling::Random) {
    fail("study.mc.sampling", "expected the default (random) for a stratified control variate: its strata are "
                              "designed by study.gpc.design");
  }
  if (options.mc.control_variate && options.mc.samples < 20) {
    fail("study.mc.samples", "expected at least 20 samples for a control variate (it is fitted to them)");
  }
  if (g.algorithm == GpcAlgorithm::Regression && g.max_runs < 10) {
    fail("study.gpc.max_runs", "expected at least 10 closed loops for a sparse regression");
  }
  if (kinks_by_regression && g.max_runs < minimum_slab_split_runs(dimension)) {
    fail("study.gpc.max_runs", "expected at least " + std::to_string(minimum_slab_split_runs(dimension)) +
                                   " closed loops for the split at kinks in " + std::to_string(dimension) +
                                   " parameters (an axial pilot of " + std::to_string(2 * dimension + 1) +
                                   ", then at least " + std::to_string(kMinimumSlabRuns) + " per slab)");
  }
  if (g.algorithm == GpcAlgorithm::Regression || g.algorithm == GpcAlgorithm::Automatic) return;
  if (g.algorithm == GpcAlgorithm::KinkSplit) {
    // With one or two parameters the pilot is a tensor design (4 corners at
    // most, or pilot_points^d); with more, the axial one of 2d + 1 runs.
    if (g.pilot == PilotKind::Gauss && (g.pilot_points < 2 || g.pilot_points > 10)) {
      fail("study.gpc.pilot_points", "expected 2 to 10 pilot points per parameter");
    }
    if (g.points_along < 1 || g.points_along > 200) {
      fail("study.gpc.points_along", "expected 1 to 200 points along the kinks");
    }
    if (g.points_across < 1 || g.points_across > 30) {
      fail("study.gpc.points_across", "expected 1 to 30 points across the kinks");
    }
    if (!(g.kink_reach > 0.0 && g.kink_reach <= 8.0)) {
      fail("study.gpc.kink_reach", "expected a reach in standard deviations in (0, 8]");
    }
    if (g.order < 0 || g.order > 60) fail("study.gpc.order", "expected an order in [0, 60]");
    return;
  }
  if (g.algorithm == GpcAlgorithm::Adaptive) return;  // no fixed grid to check
  if (g.rule == RuleKind::Leja) {
    // The expansion is the interpolant of the grid: no order to fit.
    if (g.grid == GridKind::Tensor) {
      if (g.points.size() != 1 && static_cast<int>(g.points.size()) != dimension) {
        fail("study.gpc.points", "expected one point count, or one per uncertain parameter (" +
                                     std::to_string(dimension) + ")");
      }
      for (const int p : g.points) {
        if (p < 1 || p > 100) fail("study.gpc.points", "expected 1 to 100 Leja points per parameter");
      }
    } else if (g.level < 0 || g.level > 99) {
      fail("study.gpc.level", "expected a Leja Smolyak level in [0, 99]");
    }
    return;
  }
  if (g.order < 0 || g.order > 60) fail("study.gpc.order", "expected an order in [0, 60]");
  if (g.basis == BasisKind::Hyperbolic && !(g.q > 0.0 && g.q <= 1.0)) {
    fail("study.gpc.q", "expected a hyperbolic-cross exponent in (0, 1]");
  }
  if (g.grid == GridKind::Tensor) {
    if (g.points.size() != 1 && static_cast<int>(g.points.size()) != dimension) {
      fail("study.gpc.points", "expected one point count, or one per uncertain parameter (" +
                                   std::to_string(dimension) + ")");
    }
    // Each bound once, at the count furthest past it.
    if (!g.points.empty()) {
      const auto [fewest, most] = std::minmax_element(g.points.begin(), g.points.end());
      if (*most > kMaxGaussPoints) {
        fail("study.gpc.points", "expected at most " + std::to_string(kMaxGaussPoints) +
                                     " Gauss points per parameter (larger rules lose their weights' "
                                     "accuracy), got " + std::to_string(*most));
      }
      if (*fewest < g.order + 1) {
        fail("study.gpc.points", "too few nodes for order " + std::to_string(g.order) + ": need at least " +
                                     std::to_string(g.order + 1) + " per parameter, got " +
                                     std::to_string(*fewest));
      }
    }
  } else {
    if (g.level < 0 || g.level > 20) fail("study.gpc.level", "expected a Smolyak level in [0, 20]");
    // Level k integrates total degree 2k + 1; the basis' squares reach twice
    // its largest total degree (order, or dimension · order for a tensor basis).
    const int needed = g.basis == BasisKind::Tensor ? dimension * g.order : g.order;
    if (g.level < needed) {
      fail("study.gpc.level", "too few nodes for order " + std::to_string(g.order) +
                                  ": this basis needs a Smolyak level of at least " +
                                  std::to_string(needed) + ", got " + std::to_string(g.level));
    }
  }
}

}  // namespace

std::vector<SettingProblem> validate(const RunOptions& options, int dimension) {
  std::vector<SettingProblem> problems;
  const auto fail = [&problems](const std::string& key, const std::string& expectation) {
    problems.push_back({key, expectation});
  };
  if (options.threads < 0) fail("threads", "expected a non-negative thread count (0: all cores)");
  if (options.max_in_flight < 0) fail("max_in_flight", "expected a non-negative count");
  if (options.block_samples < 1) fail("block_samples", "expected at least 1 sample per block");
  if (options.shard.count < 1 || options.shard.index < 0 || options.shard.index >= options.shard.count) {
    fail("shard", "expected shard i of K with 0 <= i < K");
  }
  if (options.block_samples > kMaxSamples) fail("block_samples", "expected at most 10^12 samples per block");
  if (!(options.checkpoint.seconds >= 0.0)) {
    fail("checkpoint.seconds", "expected a non-negative interval in seconds");
  }
  // The gPC algorithms other than a Gauss grid pick their nodes as they go,
  // so they have no fixed blocks to checkpoint or to share out.
  if (!runs_in_blocks(options) && (options.shard.count != 1 || !options.checkpoint.path.empty())) {
    fail(options.shard.count != 1 ? "shard" : "checkpoint",
         "not available for " + one_process_study(options) + ", which runs in one process");
  }
  if (options.mc.control_variate && options.shard.count != 1) {
    fail("shard", "not available for " + one_process_study(options) + ", which needs every sample");
  }
  if (options.mc.sobol) {
    if (options.mc.control_variate) {
      fail("study.mc.sobol", "expected either Sobol indices or a control variate, not both");
    }
    if (options.mc.sampling != Sampling::Random) {
      fail("study.mc.sampling", "expected \"random\" sampling for Sobol indices (A and B independent)");
    }
    if (options.mc.sobol_bootstrap < 10 || options.mc.sobol_bootstrap > 100000) {
      fail("study.mc.sobol_bootstrap", "expected 10 to 100000 bootstrap resamples");
    }
    if (!(options.mc.sobol_confidence > 0.0 && options.mc.sobol_confidence < 1.0)) {
      fail("study.mc.sobol_confidence", "expected a confidence level in (0, 1)");
    }
  }
  if (options.noise_probes < 0 || options.noise_probes > 100) {
    fail("noise_probes", "expected a number of probe samples in [0, 100]");
  }
  // Both methods' settings are checked whatever the method: a scenario file
  // is valid or not as a whole, and `hps compare` runs both.
  if (options.mc.samples < 2) fail("study.mc.samples", "expected at least 2 samples");
  if (options.mc.samples > kMaxSamples) {
    fail("study.mc.samples", "expected at most 10^12 samples, got " + std::to_string(options.mc.samples));
  }
  if (dimension < 1) {
    if (options.method == Method::Gpc) fail("parameters", "gPC needs at least one uncertain parameter");
    return problems;  // the gPC grid has nothing to be checked against
  }
  // A choice hps makes (the gPC algorithm within a budget, the strata of a
  // control variate) is checked as made, so that what it needs is said
  // before the study starts.
  check_gpc(problems, resolve_algorithm(options, dimension), dimension);
  return problems;
}

void require_valid_study(const Scenario& scenario, const RunOptions& options) {
  std::vector<SettingProblem> problems = scenario.validate();
  for (SettingProblem& p : validate(options, scenario.dimension())) problems.push_back(std::move(p));
  throw_if_any(std::move(problems));
}

}  // namespace hps::uq
