#include "hps/uq/reliability/subset_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "hps/uq/reliability/binomial_interval.hpp"
#include "hps/uq/reliability/delayed_acceptance.hpp"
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

const char* subset_chains_name(SubsetChains chains) {
  return chains == SubsetChains::DelayedAcceptance ? "delayed-acceptance" : "plain";
}

SubsetChains parse_subset_chains(const std::string& name) {
  if (name == "plain") return SubsetChains::Plain;
  if (name == "delayed-acceptance") return SubsetChains::DelayedAcceptance;
  throw std::invalid_argument("expected plain or delayed-acceptance, got \"" + name + "\"");
}

std::vector<SettingProblem> validate(const SubsetOptions& o) {
  std::vector<SettingProblem> problems;
  const double chain_length_real = 1.0 / o.p0;
  const bool p0_usable = o.p0 > 0.0 && o.p0 < 1.0 &&
                         std::abs(chain_length_real - static_cast<double>(std::llround(chain_length_real))) <= 1e-9;
  if (!p0_usable) problems.push_back({"subset.p0", "in (0, 1) with 1/p0 an integer"});
  if (p0_usable) {
    const auto length = static_cast<std::int64_t>(std::llround(chain_length_real));
    if (o.samples_per_level < length || o.samples_per_level % length != 0) {
      problems.push_back({"subset.samples_per_level", "a positive multiple of 1/p0 (p0 N chains of 1/p0 states)"});
    }
  }
  if (!(o.proposal_spread > 0.0)) problems.push_back({"subset.proposal_spread", "positive"});
  if (!(o.level_correlation >= 0.0 && o.level_correlation <= 1.0)) {
    problems.push_back({"subset.level_correlation", "in [0, 1]"});
  }
  if (o.max_levels < 1) problems.push_back({"subset.max_levels", "at least 1"});
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) problems.push_back({"subset.confidence", "in (0, 1)"});
  if (!(o.screen_spread_scale > 0.0) || !std::isfinite(o.screen_spread_scale)) {
    problems.push_back({"subset.screen_spread_scale", "a positive finite factor"});
  }
  if (!(o.screen_margin >= 0.0) || !std::isfinite(o.screen_margin)) {
    problems.push_back({"subset.screen_margin", "a finite k >= 0 (screen spreads)"});
  }
  return problems;
}

RiskEstimate estimate_subset(LimitState& g, const SubsetOptions& o, LimitState* surrogate) {
  throw_if_any(validate(o));
  const bool delayed = o.chains == SubsetChains::DelayedAcceptance;
  if (delayed && !surrogate) {
    throw std::invalid_argument("subset simulation: delayed acceptance needs a surrogate limit state");
  }
  if (delayed && surrogate->dimension() != g.dimension()) {
    throw std::invalid_argument("subset simulation: the surrogate's dimension is not the limit state's");
  }
  const auto length = static_cast<std::int64_t>(std::llround(1.0 / o.p0));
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
  // ĝ at every point of a level (delayed acceptance only): what the next
  // level's screen is fitted to, and each chain state's own w.
  Eigen::VectorXd surrogate_values = delayed ? surrogate->evaluate(z).g : Eigen::VectorXd();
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
  double screen_pass = std::numeric_limits<double>::quiet_NaN();
  SurrogateScreen screen;
  screen.spread = std::numeric_limits<double>::quiet_NaN();
  ConditionalSampler conditional;
  SubsetGenealogy genealogy(n);

  for (int level = 0;; ++level) {
    SubsetLevel record;
    record.threshold = threshold;
    record.runs = level_runs;
    record.acceptance = acceptance;
    record.proposal_scale = scale;
    record.screen_offset = delayed && level > 0 ? screen.offset : std::numeric_limits<double>::quiet_NaN();
    record.screen_spread = delayed && level > 0 ? screen.spread : std::numeric_limits<double>::quiet_NaN();
    record.screen_pass = screen_pass;
    std::vector<std::int64_t> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), std::int64_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::int64_t a, std::int64_t b) { return values(a) > values(b); });
    const auto at = [&](std::int64_t rank) { return values(order[static_cast<std::size_t>(rank)]); };
    std::int64_t beyond_zero = 0;
    for (std::int64_t i = 0; i < n; ++i) beyond_zero += values(i) > 0.0;
    // A level's cost: plain chains run at most every candidate; screened ones
    // about the share the last level passed (1.2 times it, all before any).
    const double expected_pass = std::isnan(screen_pass) ? 1.0 : std::min(1.0, 1.2 * screen_pass);
    const std::int64_t next_cost =
        delayed ? static_cast<std::int64_t>(std::ceil(static_cast<double>(n - chains) * expected_pass)) : n - chains;
    const bool last = beyond_zero >= chains || level + 1 >= o.max_levels || e.runs + next_cost > o.max_runs;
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
    // The screen is fixed before the level's chains start, so each chain is
    // a Metropolis–Hastings chain with one fixed two-stage kernel.
    if (delayed) {
      screen = fit_surrogate_screen(values, surrogate_values, threshold, 2 * chains, o.screen_spread_scale,
                                    o.screen_margin);
    }
    Eigen::MatrixXd states(d, n);
    Eigen::VectorXd state_values(n);
    Eigen::VectorXd state_surrogate(delayed ? n : 0);
    Eigen::MatrixXd current(d, chains);
    Eigen::VectorXd current_values(chains);
    Eigen::VectorXd current_surrogate(delayed ? chains : 0);
    std::vector<std::mt19937_64> streams;
    genealogy.start_chains(std::vector<std::int64_t>(order.begin(), order.begin() + chains), length);
    for (std::int64_t c = 0; c < chains; ++c) {
      const std::int64_t seed_point = order[static_cast<std::size_t>(c)];
      current.col(c) = z.col(seed_point);
      current_values(c) = values(seed_point);
      states.col(c * length) = current.col(c);
      state_values(c * length) = current_values(c);
      if (delayed) {
        current_surrogate(c) = surrogate_values(seed_point);
        state_surrogate(c * length) = current_surrogate(c);
      }
      streams.push_back(stream_generator(o.seed, StreamFamily::Chain, static_cast<std::uint64_t>(level + 1),
                                         static_cast<std::uint64_t>(c)));
    }
    std::int64_t accepted = 0, proposed = 0;
    level_runs = 0;
    if (o.proposal == SubsetProposal::AdaptiveConditional) conditional.start_level(current);
    for (std::int64_t s = 1; s < length; ++s) {
      Eigen::MatrixXd candidates(d, chains);
      std::vector<Eigen::Index> changed_chains;
      // Delayed acceptance's two uniforms per chain and step, drawn from the
      // chain's stream right after its candidate, whatever the stages decide.
      Eigen::VectorXd screen_u(delayed ? chains : 0), accept_u(delayed ? chains : 0);
      for (std::int64_t c = 0; c < chains; ++c) {
        std::mt19937_64& rng = streams[static_cast<std::size_t>(c)];
        bool changed = true;
        if (o.proposal == SubsetProposal::AdaptiveConditional) {
          candidates.col(c) = conditional.propose(current.col(c), rng);
        } else {
          candidates.col(c) = componentwise_metropolis(current.col(c), o.proposal_spread, rng, &changed);
        }
        if (delayed) {
          screen_u(c) = to_unit_interval(rng());
          accept_u(c) = to_unit_interval(rng());
        }
        if (changed) changed_chains.push_back(static_cast<Eigen::Index>(c));
      }
      proposed += static_cast<std::int64_t>(changed_chains.size());
      // Stage 1 on the surrogate; plain chains send every moved candidate on.
      Eigen::VectorXd candidate_surrogate;
      std::vector<Eigen::Index> moved;
      if (delayed) {
        candidate_surrogate = surrogate->evaluate(candidates).g;
        for (Eigen::Index c : changed_chains) {
          if (passes_screen(screen.log_weight(candidate_surrogate(c)), screen.log_weight(current_surrogate(c)),
                            screen_u(c))) {
            moved.push_back(c);
          }
        }
        // Where the budget ends inside a level, the remaining candidates are
        // not run and their chains stay: staying put leaves the conditional
        // distribution invariant too (γ_j counts the repeated states).
        const std::int64_t room = std::max<std::int64_t>(0, o.max_runs - e.runs - level_runs);
        if (static_cast<std::int64_t>(moved.size()) > room) moved.resize(static_cast<std::size_t>(room));
      } else {
        moved = changed_chains;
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
          const double value = bv.g(static_cast<Eigen::Index>(m));
          // Stage 2's min(1, w(z)/w(ẑ)) cancels stage 1's w: the two stages are one
          // Metropolis–Hastings step whose target is exactly φ(z) I(g(z) > b).
          const bool accept =
              delayed ? accepted_after_screen(value, threshold, screen.log_weight(candidate_surrogate(c)),
                                              screen.log_weight(current_surrogate(c)), accept_u(c))
                      : value > threshold;
          if (accept) {
            current.col(c) = batch.col(static_cast<Eigen::Index>(m));
            current_values(c) = value;
            if (delayed) current_surrogate(c) = candidate_surrogate(c);
            ++accepted_now;
          }
        }
      }
      accepted += accepted_now;
      // λ steers the share of proposed candidates accepted, screened out or not.
      if (o.proposal == SubsetProposal::AdaptiveConditional) {
        conditional.adapt(accepted_now, static_cast<std::int64_t>(changed_chains.size()));
      }
      for (std::int64_t c = 0; c < chains; ++c) {
        states.col(c * length + s) = current.col(c);
        state_values(c * length + s) = current_values(c);
        if (delayed) state_surrogate(c * length + s) = current_surrogate(c);
      }
    }
    e.runs += level_runs;
    screen_pass = delayed && proposed > 0 ? static_cast<double>(level_runs) / static_cast<double>(proposed)
                                          : std::numeric_limits<double>::quiet_NaN();
    acceptance = static_cast<double>(accepted) / static_cast<double>(chains * (length - 1));
    scale = o.proposal == SubsetProposal::AdaptiveConditional ? conditional.scale() : o.proposal_spread;
    z = std::move(states);
    values = std::move(state_values);
    surrogate_values = std::move(state_surrogate);
  }
  const ProbabilityInterval interval = lognormal_interval(e.probability, e.cov, o.confidence);
  e.lower = interval.lower;
  e.upper = interval.upper;
  return e;
}

}  // namespace hps::uq::reliability
