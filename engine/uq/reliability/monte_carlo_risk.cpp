#include "hps/uq/reliability/monte_carlo_risk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hps/uq/reliability/binomial_interval.hpp"
#include "hps/uq/reliability/standard_normal_space.hpp"

namespace hps::uq::reliability {

std::vector<RiskEstimate> estimate_monte_carlo(const std::vector<LimitState*>& events,
                                               const MonteCarloRiskOptions& options) {
  if (options.runs < 1) throw std::invalid_argument("Monte Carlo needs at least one run");
  if (events.empty()) throw std::invalid_argument("Monte Carlo needs at least one limit state");
  const int d = events.front()->dimension();
  std::vector<RiskEstimate> estimates(events.size());
  for (RiskEstimate& e : estimates) {
    e.method = RiskMethod::MonteCarlo;
    e.confidence = options.confidence;
  }
  for (std::int64_t first = 0; first < options.runs; first += options.batch) {
    const std::int64_t n = std::min(options.batch, options.runs - first);
    Eigen::MatrixXd z(d, n);
    for (std::int64_t i = 0; i < n; ++i) {
      std::mt19937_64 rng = stream_generator(options.seed, StreamFamily::MonteCarlo, 0, static_cast<std::uint64_t>(first + i));
      z.col(i) = standard_normal_point(rng, d);
    }
    for (std::size_t k = 0; k < events.size(); ++k) {
      LimitState& g = *events[k];
      RiskEstimate& e = estimates[k];
      const LimitStateValues v = g.evaluate(z);
      e.failed_runs += v.failed_runs;
      for (std::int64_t i = 0; i < n; ++i) {
        if (!(v.g(i) > 0.0)) continue;
        ++e.hits;
        if (static_cast<std::int64_t>(e.hit_samples.size()) < options.max_recorded_hits) {
          e.hit_samples.push_back({z.col(i), g.parameters(z.col(i)), v.time(i), v.g(i)});
        }
      }
    }
  }
  const double n = static_cast<double>(options.runs);
  for (RiskEstimate& e : estimates) {
    e.runs = options.runs;
    e.probability = static_cast<double>(e.hits) / n;
    e.cov = e.hits == 0 ? std::numeric_limits<double>::infinity() : std::sqrt((1.0 - e.probability) / (n * e.probability));
    const ProbabilityInterval interval = clopper_pearson(e.hits, options.runs, options.confidence);
    e.lower = interval.lower;
    e.upper = interval.upper;
    e.zero_failure = e.hits == 0;
    e.interval_kind = e.zero_failure ? "zero-failure" : "clopper-pearson";
  }
  return estimates;
}

RiskEstimate estimate_monte_carlo(LimitState& g, const MonteCarloRiskOptions& options) {
  return estimate_monte_carlo(std::vector<LimitState*>{&g}, options).front();
}

}  // namespace hps::uq::reliability
