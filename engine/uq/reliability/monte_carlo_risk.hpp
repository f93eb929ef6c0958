#pragma once

#include <cstdint>
#include <vector>

#include "hps/uq/reliability/limit_state.hpp"
#include "hps/uq/reliability/risk_estimate.hpp"

namespace hps::uq::reliability {

struct MonteCarloRiskOptions {
  std::int64_t runs = 10000;
  double confidence = 0.95;
  std::uint64_t seed = 1;
  // Points handed to the limit state at once (memory and parallelism only:
  // the estimate does not depend on it).
  std::int64_t batch = 1024;
  std::int64_t max_recorded_hits = 1000;
};

// Plain Monte Carlo: `runs` independent standard-normal points, the share
// that hit, its Clopper–Pearson interval (the zero-failure bound when none
// hit) and CoV √((1 − p)/(n p)).
RiskEstimate estimate_monte_carlo(LimitState& g, const MonteCarloRiskOptions& options);

// The same for several events at once: the very points the estimate of one
// event draws, every batch handed to each event's limit state in turn (which
// may answer them all from one run: shared_batch.hpp), so each event's
// estimate has the bits of its estimate alone.
std::vector<RiskEstimate> estimate_monte_carlo(const std::vector<LimitState*>& events,
                                               const MonteCarloRiskOptions& options);

}  // namespace hps::uq::reliability
