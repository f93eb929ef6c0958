#include "hps/uq/study/validate_run_options.hpp"

#include <cstdint>
#include <string>

#include "hps/chaos/quadrature.hpp"

#include "hps/mpc/invalid_setting.hpp"

namespace hps::uq {

namespace {

// 2^12 = 4096 pilot runs: beyond that the pilot alone outweighs any grid
// the split could save.

// A million closed loops a day is a large machine's pace: 10^12 samples is
// beyond any study, and keeps every count of samples and blocks far from
// overflowing.
constexpr std::int64_t kMaxSamples = 1000000000000;

// The largest Gauss rule per parameter: the weights of larger rules lose
// their accuracy in double precision (the Christoffel numbers at the outer
// Hermite nodes underflow), and a tensor grid beyond it is no study.
constexpr int kMaxGaussPoints = chaos::kMaxGaussRulePoints;

}  // namespace

void validate_run_options(const RunOptions& options, int dimension) {
  using mpc::InvalidSetting;
  if (options.threads < 0) throw InvalidSetting("threads", "expected a non-negative thread count (0: all cores)");
  if (options.max_in_flight < 0) throw InvalidSetting("max_in_flight", "expected a non-negative count");
  if (options.block_samples < 1) throw InvalidSetting("block_samples", "expected at least 1 sample per block");
  if (options.shard.count < 1 || options.shard.index < 0 || options.shard.index >= options.shard.count) {
    throw InvalidSetting("shard", "expected shard i of K with 0 <= i < K");
  }
  if (options.block_samples > kMaxSamples) throw InvalidSetting("block_samples", "expected at most 10^12 samples per block");
  if (!(options.checkpoint.seconds >= 0.0)) {
    throw InvalidSetting("checkpoint.seconds", "expected a non-negative interval in seconds");
  }
  // The gPC algorithms other than a Gauss grid pick their nodes as they go,
  // so they have no fixed blocks to checkpoint or to share out.
  if (!runs_in_blocks(options) && (options.shard.count != 1 || !options.checkpoint.path.empty())) {
    throw InvalidSetting(options.shard.count != 1 ? "shard" : "checkpoint",
                         "not available for " + one_process_study(options) + ", which runs in one process");
  }
  if (options.mc.control_variate && options.shard.count != 1) {
    throw InvalidSetting("shard", "not available for " + one_process_study(options) + ", which needs every sample");
  }
  if (options.mc.sobol) {
    if (options.mc.control_variate) {
      throw InvalidSetting("study.mc.sobol", "expected either Sobol indices or a control variate, not both");
    }
    if (options.mc.sampling != Sampling::Random) {
      throw InvalidSetting("study.mc.sampling", "expected \"random\" sampling for Sobol indices (A and B independent)");
    }
    if (options.mc.sobol_bootstrap < 10 || options.mc.sobol_bootstrap > 100000) {
      throw InvalidSetting("study.mc.sobol_bootstrap", "expected 10 to 100000 bootstrap resamples");
    }
    if (!(options.mc.sobol_confidence > 0.0 && options.mc.sobol_confidence < 1.0)) {
      throw InvalidSetting("study.mc.sobol_confidence", "expected a confidence level in (0, 1)");
    }
  }
  if (options.noise_probes < 0 || options.noise_probes > 100) {
    throw InvalidSetting("noise_probes", "expected a number of probe samples in [0, 100]");
  }
  // Both methods' settings are checked whatever the method: a scenario file
  // is valid or not as a whole, and `hps compare` runs both.
  if (options.mc.samples < 2) throw InvalidSetting("study.mc.samples", "expected at least 2 samples");
  if (options.mc.samples > kMaxSamples) {
    throw InvalidSetting("study.mc.samples", "expected at most 10^12 samples, got " + std::to_string(options.mc.samples));
  }
  if (dimension < 1) {
    if (options.method == Method::Gpc) throw InvalidSetting("parameters", "gPC needs at least one uncertain parameter");
    return;  // the gPC grid has nothing to be checked against
  }
  const GpcOptions& g = options.gpc;
  if (!(g.tolerance >= 0.0 && g.tolerance < 1.0)) {
    throw InvalidSetting("study.gpc.tolerance", "expected a relative tolerance in (0, 1), or 0 for the fixed grid");
  }
  if (g.max_runs < 1 || g.max_runs > 100000) {
    throw InvalidSetting("study.gpc.max_runs", "expected a budget of closed loops in [1, 100000]");
  }
  if (g.algorithm == GpcAlgorithm::Adaptive && !(g.tolerance > 0.0)) {
    throw InvalidSetting("study.gpc.tolerance", "expected a relative tolerance in (0, 1) for the adaptive grid");
  }
  const bool kinks_by_regression = g.algorithm == GpcAlgorithm::KinkSplit && dimension >= kKinkRegressionDimension;
  if (g.algorithm == GpcAlgorithm::Regression || g.algorithm == GpcAlgorithm::Automatic ||
      options.mc.control_variate || kinks_by_regression) {
    if (g.max_degree < 1 || g.max_degree > 20) {
      throw InvalidSetting("study.gpc.max_degree", "expected a largest degree in [1, 20]");
    }
    if (!(g.q > 0.0 && g.q <= 1.0)) throw InvalidSetting("study.gpc.q", "expected a hyperbolic-cross exponent in (0, 1]");
  }
  if (options.mc.control_variate && options.mc.samples < 20) {
    throw InvalidSetting("study.mc.samples", "expected at least 20 samples for a control variate (it is fitted to them)");
  }
  if (g.algorithm == GpcAlgorithm::Regression && g.max_runs < 10) {
    throw InvalidSetting("study.gpc.max_runs", "expected at least 10 closed loops for a sparse regression");
  }
  if (kinks_by_regression && g.max_runs < 2 * dimension + 1 + kMinimumSlabRuns) {
    throw InvalidSetting("study.gpc.max_runs", "expected at least " + std::to_string(2 * dimension + 1 + kMinimumSlabRuns) +
                                                   " closed loops for the split at kinks in " +
                                                   std::to_string(dimension) + " parameters (an axial pilot of " +
                                                   std::to_string(2 * dimension + 1) + ", then at least " +
                                                   std::to_string(kMinimumSlabRuns) + " per slab)");
  }
  if (g.algorithm == GpcAlgorithm::Regression || g.algorithm == GpcAlgorithm::Automatic) return;
  if (g.algorithm == GpcAlgorithm::KinkSplit) {
    // With one or two parameters the pilot is a tensor design (4 corners at
    // most, or pilot_points^d); with more, the axial one of 2d + 1 runs.
    if (g.pilot == PilotKind::Gauss && (g.pilot_points < 2 || g.pilot_points > 10)) {
      throw InvalidSetting("study.gpc.pilot_points", "expected 2 to 10 pilot points per parameter");
    }
    if (g.points_along < 1 || g.points_along > 200) {
      throw InvalidSetting("study.gpc.points_along", "expected 1 to 200 points along the kinks");
    }
    if (g.points_across < 1 || g.points_across > 30) {
      throw InvalidSetting("study.gpc.points_across", "expected 1 to 30 points across the kinks");
    }
    if (!(g.kink_reach > 0.0 && g.kink_reach <= 8.0)) {
      throw InvalidSetting("study.gpc.kink_reach", "expected a reach in standard deviations in (0, 8]");
    }
    if (g.order < 0 || g.order > 60) throw InvalidSetting("study.gpc.order", "expected an order in [0, 60]");
    return;
  }
  if (g.algorithm == GpcAlgorithm::Adaptive) return;  // no fixed grid to check
  if (g.rule == RuleKind::Leja) {
    // The expansion is the interpolant of the grid: no order to fit.
    if (g.grid == GridKind::Tensor) {
      if (g.points.size() != 1 && static_cast<int>(g.points.size()) != dimension) {
        throw InvalidSetting("study.gpc.points", "expected one point count, or one per uncertain parameter (" +
                                                     std::to_string(dimension) + ")");
      }
      for (const int p : g.points) {
        if (p < 1 || p > 100) throw InvalidSetting("study.gpc.points", "expected 1 to 100 Leja points per parameter");
      }
    } else if (g.level < 0 || g.level > 99) {
      throw InvalidSetting("study.gpc.level", "expected a Leja Smolyak level in [0, 99]");
    }
    return;
  }
  if (g.order < 0 || g.order > 60) throw InvalidSetting("study.gpc.order", "expected an order in [0, 60]");
  if (g.basis == BasisKind::Hyperbolic && !(g.q > 0.0 && g.q <= 1.0)) {
    throw InvalidSetting("study.gpc.q", "expected a hyperbolic-cross exponent in (0, 1]");
  }
  if (g.grid == GridKind::Tensor) {
    if (g.points.size() != 1 && static_cast<int>(g.points.size()) != dimension) {
      throw InvalidSetting("study.gpc.points", "expected one point count, or one per uncertain parameter (" +
                                                   std::to_string(dimension) + ")");
    }
    for (int i = 0; i < dimension; ++i) {
      const int points = g.points.size() == 1 ? g.points[0] : g.points[i];
      if (points > kMaxGaussPoints) {
        throw InvalidSetting("study.gpc.points", "expected at most " + std::to_string(kMaxGaussPoints) +
                                                     " Gauss points per parameter (larger rules lose their weights' "
                                                     "accuracy), got " + std::to_string(points));
      }
      if (points < g.order + 1) {
        throw InvalidSetting("study.gpc.points", "too few nodes for order " + std::to_string(g.order) + ": need at least " +
                                                     std::to_string(g.order + 1) + " per parameter, got " +
                                                     std::to_string(points));
      }
    }
  } else {
    if (g.level < 0 || g.level > 20) throw InvalidSetting("study.gpc.level", "expected a Smolyak level in [0, 20]");
    // Level k integrates total degree 2k + 1; the basis' squares reach twice
    // its largest total degree (order, or dimension · order for a tensor basis).
    const int needed = g.basis == BasisKind::Tensor ? dimension * g.order : g.order;
    if (g.level < needed) {
      throw InvalidSetting("study.gpc.level", "too few nodes for order " + std::to_string(g.order) +
                                                  ": this basis needs a Smolyak level of at least " +
                                                  std::to_string(needed) + ", got " + std::to_string(g.level));
    }
  }
}

}  // namespace hps::uq
