#include "hps/uq/reliability/subset_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "hps/uq/reliability/binomial_interval.hpp"
#include "hps/uq/reliability/standard_normal_space.hpp"
#include "hps/uq/reliability/subset_genealogy.hpp"
#include "hps/uq/reliability/subset_proposal.hpp"
#include "hps/uq/study/sample_plan.hpp"

namespace hps::uq::reliability {
namespace {

// Au & Beck's γ for one conditional level: `hit` holds the chains' indicator
// I(g > b_{j+1}) chain after chain, `length` states each.
double chain_correlation_factor(const std::vector<char>& hit, std::int64_t chains, std::int64_t length, double p) {
  const double r0 = p * (1.0 - p);
  if (!(r0 > 0.0)) return 0.0;
  double gamma = 0.0;
  for (std::int64_t k = 1; k < length; ++k) {
    double sum = 0.0;
    for (std::int64_t c = 0; c < chains; ++c) {
      for (std::int64_t s = 0; s + k < length; ++s) {
        sum += static_cast<double>(hit[static_cast<std::size_t>(c * length + s)] &
                                   hit[static_cast<std::size_t>(c * length + s + k)]);
      }
    }
    const double rk = sum / static_cast<double>(chains * (length - k)) - p * p;
    gamma += 2.0 * (1.0 - static_cast<double>(k) / static_cast<double>(length)) * rk / r0;
  }
  return gamma;
}

// Σ_i Σ_j ρ^{|i−j|} δ_i δ_j: levels i and j correlated by ρ^{|i−j|}.
double decaying_correlation_cov2(const std::vector<double>& delta, double rho) {
  double sum = 0.0;
  for (std::size_t i = 0; i < delta.size(); ++i) {
    for (std::size_t j = 0; j < delta.size(); ++j) {
      sum += std::pow(rho, static_cast<double>(i > j ? i - j : j - i)) * delta[i] * delta[j];
    }
  }
  return sum;
}

void record_hits(RiskEstimate& e, LimitState& g, const Eigen::MatrixXd& z, const LimitStateValues& v,
                 const std::vector<Eigen::Index>& columns, std::int64_t max_recorded) {
  for (Eigen::Index i : columns) {
    if (!(v.g(i) > 0.0)) continue;
    ++e.hits;
    if (static_cast<std::int64_t>(e.hit_samples.size()) < max_recorded) {
      e.hit_samples.push_back({z.col(i), g.parameters(z.col(i)), v.time(i), v.g(i)});
    }
  }
}

}  // namespace

RiskEstimate estimate_subset(LimitState& g, const SubsetOptions& o) {
  const double chain_length_real = 1.0 / o.p0;
  const auto length = static_cast<std::int64_t>(std::llround(chain_length_real));
  if (!(o.p0 > 0.0 && o.p0 < 1.0) || std::abs(chain_length_real - static_cast<double>(length)) > 1e-9) {
    throw std::invalid_argument("subset simulation: 1/p0 must be an integer");
  }
  if (o.samples_per_level < length || o.samples_per_level % length != 0) {
    throw std::invalid_argument("subset simulation: samples_per_level must be a multiple of 1/p0");
  }
  if (!(o.proposal_spread > 0.0)) throw std::invalid_argument("subset simulation: proposal_spread must be positive");
  if (!(o.level_correlation >= 0.0 && o.level_correlation <= 1.0)) {
    throw std::invalid_argument("subset simulation: level_correlation must be in [0, 1]");
  }
  const int d = g.dimension();
  const std::int64_t n = o.samples_per_level, chains = n / length;

  RiskEstimate e;
  e.method = RiskMethod::Subset;
  e.confidence = o.confidence;
  e.interval_kind = "lognormal";

  // Level 0: independent points.
  Eigen::MatrixXd z(d, n);
  for (std::int64_t i = 0; i < n; ++i) {
    std::mt19937_64 rng = stream_generator(o.seed, StreamFamily::MonteCarlo, 0, static_cast<std::uint64_t>(i));
    z.col(i) = standard_normal_point(rng, d);
  }
  LimitStateValues v = g.evaluate(z);
  e.failed_runs += v.failed_runs;
  e.runs = n;
  {
    std::vector<Eigen::Index> all(static_cast<std::size_t>(n));
    std::iota(all.begin(), all.end(), Eigen::Index{0});
    record_hits(e, g, z, v, all, o.max_recorded_hits);
  }
  Eigen::VectorXd values = v.g;
  double threshold = -std::numeric_limits<double>::infinity();
  double log_probability = 0.0, cov2 = 0.0, cov_sum = 0.0;
  std::vector<double> level_covs;  // δ_j
  // What sampling the current level took.
  std::int64_t level_runs = n;
  double acceptance = std::numeric_limits<double>::quiet_NaN();
  double scale = std::numeric_limits<double>::quiet_NaN();
  ConditionalSampler conditional;
  SubsetGenealogy genealogy(n);

  for (int level = 0;; ++level) {
    SubsetLevel record;
    record.threshold = threshold;
    record.runs = level_runs;
    record.acceptance = acceptance;
    record.proposal_scale = scale;
    std::vector<std::int64_t> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), std::int64_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::int64_t a, std::int64_t b) { return values(a) > values(b); });
    const auto at = [&](std::int64_t rank) { return values(order[static_cast<std::size_t>(rank)]); };
    std::int64_t beyond_zero = 0;
    for (std::int64_t i = 0; i < n; ++i) beyond_zero += values(i) > 0.0;
    const bool last = beyond_zero >= chains || level + 1 >= o.max_levels ||
                      e.runs + n - chains > o.max_runs;
    const double next_threshold = last ? 0.0 : 0.5 * (at(chains - 1) + at(chains));
    std::int64_t beyond = 0;
    std::vector<char> hit(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
      hit[static_cast<std::size_t>(i)] = values(i) > next_threshold;
      beyond += hit[static_cast<std::size_t>(i)];
    }
    const double p = static_cast<double>(beyond) / static_cast<double>(n);
    record.probability = p;
    record.gamma = level == 0 ? 0.0 : chain_correlation_factor(hit, chains, length, p);
    e.levels.push_back(record);
    if (p > 0.0) {
      genealogy.add_level(hit, p);
      log_probability += std::log(p);
      const double level_cov2 = (1.0 - p) / (p * static_cast<double>(n)) * (1.0 + record.gamma);
      cov2 += level_cov2;
      cov_sum += std::sqrt(level_cov2);
      level_covs.push_back(std::sqrt(level_cov2));
    }
    if (last) {
      e.probability = p > 0.0 ? std::exp(log_probability) : 0.0;
      e.cov_uncorrelated = p > 0.0 ? std::sqrt(cov2) : std::numeric_limits<double>::infinity();
      e.cov_correlated = p > 0.0 ? cov_sum : std::numeric_limits<double>::infinity();
      e.cov = p > 0.0 ? std::sqrt(decaying_correlation_cov2(level_covs, o.level_correlation))
                      : std::numeric_limits<double>::infinity();
      e.cov_genealogy = p > 0.0 ? genealogy.cov() : std::numeric_limits<double>::infinity();
      for (std::size_t l = 0; l < genealogy.level_covs().size() && l < e.levels.size(); ++l) {
        e.levels[l].genealogy_cov = genealogy.level_covs()[l];
        if (l > 0) e.levels[l].correlation_with_previous = genealogy.successive_correlations()[l - 1];
      }
      e.complete = beyond_zero > 0;
      break;
    }

    // The next level: chains from the p0 N points beyond the threshold.
    threshold = next_threshold;
    Eigen::MatrixXd states(d, n);
    Eigen::VectorXd state_values(n);
    Eigen::MatrixXd current(d, chains);
    Eigen::VectorXd current_values(chains);
    std::vector<std::mt19937_64> streams;
    genealogy.start_chains(std::vector<std::int64_t>(order.begin(), order.begin() + chains), length);
    for (std::int64_t c = 0; c < chains; ++c) {
      const std::int64_t seed_point = order[static_cast<std::size_t>(c)];
      current.col(c) = z.col(seed_point);
      current_values(c) = values(seed_point);
      states.col(c * length) = current.col(c);
      state_values(c * length) = current_values(c);
      streams.push_back(stream_generator(o.seed, StreamFamily::Chain, static_cast<std::uint64_t>(level + 1),
                                         static_cast<std::uint64_t>(c)));
    }
    std::int64_t accepted = 0;
    level_runs = 0;
    if (o.proposal == SubsetProposal::AdaptiveConditional) conditional.start_level(current);
    for (std::int64_t s = 1; s < length; ++s) {
      Eigen::MatrixXd candidates(d, chains);
      std::vector<Eigen::Index> moved;
      for (std::int64_t c = 0; c < chains; ++c) {
        std::mt19937_64& rng = streams[static_cast<std::size_t>(c)];
        bool changed = true;
        if (o.proposal == SubsetProposal::AdaptiveConditional) {
          candidates.col(c) = conditional.propose(current.col(c), rng);
        } else {
          candidates.col(c) = componentwise_metropolis(current.col(c), o.proposal_spread, rng, &changed);
        }
        if (changed) moved.push_back(static_cast<Eigen::Index>(c));
      }
      std::int64_t accepted_now = 0;
      Eigen::MatrixXd batch(d, static_cast<Eigen::Index>(moved.size()));
      for (std::size_t m = 0; m < moved.size(); ++m) batch.col(static_cast<Eigen::Index>(m)) = candidates.col(moved[m]);
      if (batch.cols() > 0) {
        const LimitStateValues bv = g.evaluate(batch);
        e.failed_runs += bv.failed_runs;
        level_runs += batch.cols();
        std::vector<Eigen::Index> all(static_cast<std::size_t>(batch.cols()));
        std::iota(all.begin(), all.end(), Eigen::Index{0});
        record_hits(e, g, batch, bv, all, o.max_recorded_hits);
        for (std::size_t m = 0; m < moved.size(); ++m) {
          const Eigen::Index c = moved[m];
          if (bv.g(static_cast<Eigen::Index>(m)) > threshold) {
            current.col(c) = batch.col(static_cast<Eigen::Index>(m));
            current_values(c) = bv.g(static_cast<Eigen::Index>(m));
            ++accepted_now;
          }
        }
      }
      accepted += accepted_now;
      if (o.proposal == SubsetProposal::AdaptiveConditional) conditional.adapt(accepted_now, batch.cols());
      for (std::int64_t c = 0; c < chains; ++c) {
        states.col(c * length + s) = current.col(c);
        state_values(c * length + s) = current_values(c);
      }
    }
    e.runs += level_runs;
    acceptance = static_cast<double>(accepted) / static_cast<double>(chains * (length - 1));
    scale = o.proposal == SubsetProposal::AdaptiveConditional ? conditional.scale() : o.proposal_spread;
    z = std::move(states);
    values = std::move(state_values);
  }
  const ProbabilityInterval interval = lognormal_interval(e.probability, e.cov, o.confidence);
  e.lower = interval.lower;
  e.upper = interval.upper;
  return e;
}

}  // namespace hps::uq::reliability
