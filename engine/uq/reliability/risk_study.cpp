#include "hps/uq/reliability/risk_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "hps/invalid_setting.hpp"
#include "hps/uq/reliability/closed_loop_limit_state.hpp"
#include "hps/uq/reliability/event_loops.hpp"
#include "hps/uq/reliability/importance_sampling.hpp"
#include "hps/uq/reliability/monte_carlo_risk.hpp"
#include "hps/uq/reliability/subset_level_size.hpp"
#include "hps/uq/reliability/subset_simulation.hpp"
#include "hps/uq/reliability/surrogate_limit_state.hpp"
#include "hps/uq/run.hpp"

namespace hps::uq::reliability {
namespace {

constexpr double kSubsetP0 = 0.1;
constexpr double kTypicalChainCorrelation = 2.0;

struct Surrogate {
  std::unique_ptr<SurrogateLimitState> limit_state;
  std::optional<BiasingFit> fit;  // importance sampling and auto only
  std::int64_t runs = 0;
};

// The gPC study runs on its own nodes, a function of the scenario alone, so
// a resumed or distributed estimate fits the very same surrogate again.
Surrogate fit_surrogate(const Scenario& scenario, const Event& event, const RiskOptions& o, int threads,
                        bool biasing_density) {
  RunOptions study = scenario.study;
  study.method = Method::Gpc;
  study.threads = threads;
  study.noise_probes = 0;
  study.observer = o.observer;  // its closed loops are the estimate's too
  RunSummary summary;
  // Fitted on loops that watch what the event's closed loops watch, so that
  // the surrogate models the same worst margin.
  const Scenario watching = scenario_for_event(scenario, event);
  const Result result = run(watching, study, &summary);
  if (!result.expansion) throw std::runtime_error("the gPC study gave no expansion to build a surrogate on");
  std::vector<chaos::Germ> germs;
  for (const UncertainParameter& p : scenario.uncertain) germs.push_back(p.distribution.germ());
  Surrogate s;
  s.limit_state =
      std::make_unique<SurrogateLimitState>(*result.expansion, germs, event, static_cast<int>(result.quantities.size()),
                                            result.times, checks_between_instants(event, scenario));
  if (biasing_density) {
    BiasingOptions biasing;
    biasing.seed = o.seed;
    s.fit = fit_biasing_density(*s.limit_state, biasing);
  }
  s.runs = summary.samples;
  return s;
}

// Σ_i Σ_j ρ̄^{|i−j|} over m levels: the CoV² of m levels of δ_j each, in
// units of δ_j², with successive levels correlated by ρ̄ as the interval takes them.
double correlated_levels_factor(int m, double rho) {
  double sum = m;
  for (int k = 1; k < m; ++k) sum += 2.0 * (m - k) * std::pow(rho, k);
  return sum;
}

std::int64_t subset_level_size(double p, double target_cov, int* levels) {
  *levels = predicted_subset_levels(p, kSubsetP0, SubsetOptions{}.max_levels);
  const double factor = correlated_levels_factor(*levels, SubsetOptions{}.level_correlation);
  const double n = factor * (1.0 - kSubsetP0) * (1.0 + kTypicalChainCorrelation) / (kSubsetP0 * target_cov * target_cov);
  return std::max<std::int64_t>(100, 10 * static_cast<std::int64_t>(std::ceil(n / 10.0)));
}

// The smallest N whose p0 N chains of 1/p0 states are worth an estimate.
constexpr std::int64_t kSmallestLevel = 100;

LevelSizeChoice level_size_from_budget(std::int64_t budget, double p, SubsetChains chains, std::int64_t surrogate_runs,
                                       std::int64_t max_runs) {
  LevelSizeChoice c = subset_level_size_for_budget(budget, p, chains, kSubsetP0, SubsetOptions{}.max_levels);
  if (c.samples_per_level < kSmallestLevel) {
    const std::string text =
        std::to_string(max_runs) + " closed loops" +
        (surrogate_runs > 0
             ? " (" + std::to_string(budget) + " after the surrogate's " + std::to_string(surrogate_runs) + ")"
             : std::string()) +
        " size subset simulation's level at " + std::to_string(c.samples_per_level) +
        " points (" + c.reason + "), below " + std::to_string(kSmallestLevel) +
        " (10 chains of 1/p0 states): raise it, or give the level size (risk.samples_per_level)";
    throw InvalidSetting("risk.max_runs", text);
  }
  return c;
}

EventLoopsOptions event_loops_options(const RiskOptions& o, int threads) {
  EventLoopsOptions l;
  l.threads = threads;
  l.spread = o.spread;
  l.shard = o.shard;
  l.observer = o.observer;
  return l;
}

}  // namespace

std::vector<SettingProblem> validate(const RiskOptions& o) {
  std::vector<SettingProblem> problems;
  if (o.max_runs < 2) problems.push_back({"risk.max_runs", "at least 2"});
  if (o.samples_per_level != 0 && (o.samples_per_level < 10 || o.samples_per_level % 10 != 0)) {
    problems.push_back(
        {"risk.samples_per_level", "a positive multiple of 10 (1/p0 chains of p0 N points), or 0: from the budget"});
  }
  const std::int64_t smallest_budget = smallest_budget_for_level_size(kSmallestLevel, o.subset_chains, kSubsetP0);
  if (o.samples_per_level == 0 && o.method == RiskMethod::Subset && o.max_runs >= 2 && o.max_runs < smallest_budget) {
    problems.push_back({"risk.max_runs", "at least " + std::to_string(smallest_budget) +
                                             " for subset simulation's level size from the budget (levels of 10 "
                                             "chains of 1/p0 states), or give the level size (risk.samples_per_level)"});
  }
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) problems.push_back({"risk.confidence", "in (0, 1)"});
  if (!(o.target_cov > 0.0)) problems.push_back({"risk.target_cov", "positive"});
  if (!(o.screen_spread_scale > 0.0) || !std::isfinite(o.screen_spread_scale)) {
    problems.push_back({"risk.screen_spread_scale", "a positive finite factor"});
  }
  if (!(o.screen_margin >= 0.0) || !std::isfinite(o.screen_margin)) {
    problems.push_back({"risk.screen_margin", "a finite k >= 0 (screen spreads)"});
  }
  if (o.threads < 0) problems.push_back({"risk.threads", "0 (all cores) or a positive count"});
  if (o.shard) {
    if (o.shard->count < 1 || o.shard->index < 0 || o.shard->index >= o.shard->count) {
      problems.push_back({"risk.shard", "i/K with 0 <= i < K"});
    }
    if (o.method != RiskMethod::MonteCarlo && o.method != RiskMethod::Importance) {
      problems.push_back({"risk.shard", "only with the method mc or importance: subset simulation's levels (and auto's "
                                        "choice) follow from the closed loops before them, so its shares cannot run "
                                        "apart (MPI ranks share them)"});
    }
    if (o.spread) problems.push_back({"risk.shard", "not with MPI ranks (the ranks already share the batches)"});
  }
  return problems;
}

std::vector<SettingProblem> validate(const Scenario& scenario, const Event& event, const RiskOptions& o) {
  std::vector<SettingProblem> problems;
  if (scenario.dimension() < 1) problems.push_back({"parameters", "at least one uncertain parameter"});
  const auto quantities = static_cast<int>(scenario.quantity_names().size());
  if (event.quantity_index < 0 || event.quantity_index >= quantities) {
    problems.push_back({"events.quantity", "a state or input of the model"});
  }
  for (SettingProblem& p : validate(o)) problems.push_back(std::move(p));
  return problems;
}

RiskEstimate estimate_risk(const Scenario& scenario, const Event& event, const RiskOptions& o) {
  throw_if_any(validate(scenario, event, o));
  const int threads = o.threads > 0 ? o.threads : thread_count(scenario.study);
  if (o.shard && !o.journal) throw std::invalid_argument("estimate_risk: a shard needs a journal for its closed loops");

  RiskMethod method = o.method;
  std::int64_t budget = o.max_runs;
  std::int64_t per_level = o.samples_per_level;
  const bool sized_from_budget = o.samples_per_level == 0;
  std::string level_runs_choice;
  std::optional<Surrogate> surrogate;
  std::string choice;
  const bool screened_subset = o.subset_chains == SubsetChains::DelayedAcceptance;
  if (method == RiskMethod::Importance || method == RiskMethod::Auto ||
      (method == RiskMethod::Subset && screened_subset)) {
    // Screened chains sized from the budget need the surrogate's P, which
    // the biasing density's fit gives (surrogate evaluations only).
    const bool biasing = method != RiskMethod::Subset || sized_from_budget;
    surrogate = fit_surrogate(scenario, event, o, threads, biasing);
    budget = std::max<std::int64_t>(2, o.max_runs - surrogate->runs);
  }
  // Subset simulation's chains: screened only where there is a surrogate.
  const SubsetChains chains = surrogate ? o.subset_chains : SubsetChains::Plain;
  if (method == RiskMethod::Auto) {
    const double p = surrogate->fit->probability, d2 = o.target_cov * o.target_cov;
    if (!(p > 0.0)) {
      method = RiskMethod::Subset;
      choice = "subset (the surrogate sees no event)";
    } else {
      const double mc = (1.0 - p) / (p * d2);
      int levels = 1;
      const std::int64_t target_level = subset_level_size(p, o.target_cov, &levels);
      const auto subset = static_cast<double>(
          predicted_subset_runs(target_level, levels, kSubsetP0, prior_pass_share(chains)));
      if (!sized_from_budget || subset <= static_cast<double>(budget)) {
        per_level = target_level;
        char sized[96];
        std::snprintf(sized, sizeof sized, "for the target CoV %.3g (auto)", o.target_cov);
        level_runs_choice = sized;
      }  // else from the budget below, so that its levels fit
      const double importance = surrogate->fit->reached_event ? surrogate->fit->unit_cov2 / d2 : std::numeric_limits<double>::infinity();
      char text[256];
      if (importance <= subset && importance <= mc) {
        method = RiskMethod::Importance;
        budget = std::min<std::int64_t>(budget, std::max<std::int64_t>(100, static_cast<std::int64_t>(std::ceil(importance))));
      } else if (subset <= mc) {
        method = RiskMethod::Subset;
      } else {
        method = RiskMethod::MonteCarlo;
        budget = std::min<std::int64_t>(budget, std::max<std::int64_t>(100, static_cast<std::int64_t>(std::ceil(mc))));
      }
      std::snprintf(text, sizeof text, "%s (predicted loops for CoV %.3g: mc %.3g, subset %.3g, importance %.3g)",
                    risk_method_name(method), o.target_cov, mc, subset, importance);
      choice = text;
    }
  }

  if (method == RiskMethod::Subset && per_level == 0) {
    const double p = surrogate && surrogate->fit ? surrogate->fit->probability : 0.0;
    const LevelSizeChoice c = level_size_from_budget(budget, p, chains, surrogate ? surrogate->runs : 0, o.max_runs);
    per_level = c.samples_per_level;
    level_runs_choice = c.reason;
  }

  // Monte Carlo and importance sampling run `budget` points in batches of
  // 1,024; subset simulation at most `budget`.
  EventLoopsOptions loop_options = event_loops_options(o, threads);
  loop_options.journals = {o.journal};
  loop_options.on_batch = o.journal ? o.on_batch : nullptr;
  loop_options.expected_runs = expected_runs(budget, MonteCarloRiskOptions{}.batch, o.shard, o.journal);
  EventLoops loops(scenario, {event}, loop_options);
  LimitState& g = loops.event(0);
  RiskEstimate e;
  switch (method) {
    case RiskMethod::MonteCarlo: {
      MonteCarloRiskOptions mc;
      mc.runs = budget;
      mc.confidence = o.confidence;
      mc.seed = o.seed;
      mc.max_recorded_hits = o.max_recorded_hits;
      e = estimate_monte_carlo(g, mc);
      break;
    }
    case RiskMethod::Subset: {
      SubsetOptions subset;
      subset.samples_per_level = per_level;
      subset.p0 = kSubsetP0;
      subset.max_runs = budget;
      subset.confidence = o.confidence;
      subset.seed = o.seed;
      subset.max_recorded_hits = o.max_recorded_hits;
      subset.chains = chains;
      subset.screen_spread_scale = o.screen_spread_scale;
      subset.screen_margin = o.screen_margin;
      e = estimate_subset(g, subset, surrogate ? surrogate->limit_state.get() : nullptr);
      break;
    }
    default: {
      ImportanceOptions importance;
      importance.runs = budget;
      importance.confidence = o.confidence;
      importance.seed = o.seed;
      importance.max_recorded_hits = o.max_recorded_hits;
      e = estimate_importance(g, surrogate->fit->density, importance);
      break;
    }
  }
  loops.finish();
  if (surrogate) {
    if (surrogate->fit) e.surrogate_probability = surrogate->fit->probability;
    e.surrogate_runs = surrogate->runs;
    e.runs += surrogate->runs;
  }
  e.choice = choice;
  if (e.method == RiskMethod::Subset && sized_from_budget) {
    e.level_runs = per_level;
    e.level_runs_choice = level_runs_choice;
  }
  return e;
}

std::vector<RiskEstimate> estimate_monte_carlo_risks(const Scenario& scenario, const std::vector<const Event*>& events,
                                                     const RiskOptions& o, const std::vector<RiskJournal*>& journals) {
  for (const Event* e : events) throw_if_any(validate(scenario, *e, o));
  if (o.method != RiskMethod::MonteCarlo) throw std::invalid_argument("estimate_monte_carlo_risks: the method is not mc");
  if (o.journal) throw std::invalid_argument("estimate_monte_carlo_risks: journals are given per event");
  if (!journals.empty() && journals.size() != events.size()) {
    throw std::invalid_argument("estimate_monte_carlo_risks: one journal per event, or none");
  }
  const int threads = o.threads > 0 ? o.threads : thread_count(scenario.study);
  MonteCarloRiskOptions mc;
  mc.runs = o.max_runs;
  mc.confidence = o.confidence;
  mc.seed = o.seed;
  mc.max_recorded_hits = o.max_recorded_hits;
  std::vector<RiskEstimate> estimates(events.size());
  for (const std::vector<std::size_t>& group : closed_loop_groups(scenario, events)) {
    std::vector<Event> group_events;
    EventLoopsOptions loop_options = event_loops_options(o, threads);
    for (std::size_t i : group) {
      group_events.push_back(*events[i]);
      if (!journals.empty()) loop_options.journals.push_back(journals[i]);
    }
    loop_options.on_batch = o.on_batch;
    loop_options.expected_runs =
        expected_runs(mc.runs, mc.batch, o.shard, loop_options.journals.empty() ? nullptr : loop_options.journals.front());
    EventLoops loops(scenario, std::move(group_events), loop_options);
    std::vector<RiskEstimate> group_estimates = estimate_monte_carlo(loops.events(), mc);
    loops.finish();
    for (std::size_t k = 0; k < group.size(); ++k) estimates[group[k]] = std::move(group_estimates[k]);
  }
  return estimates;
}

const char* risk_method_name(RiskMethod method) {
  switch (method) {
    case RiskMethod::MonteCarlo: return "mc";
    case RiskMethod::Subset: return "subset";
    case RiskMethod::Importance: return "importance";
    case RiskMethod::Auto: return "auto";
  }
  return "auto";
}

RiskMethod parse_risk_method(const std::string& name) {
  if (name == "mc") return RiskMethod::MonteCarlo;
  if (name == "subset") return RiskMethod::Subset;
  if (name == "importance") return RiskMethod::Importance;
  if (name == "auto") return RiskMethod::Auto;
  throw std::invalid_argument("expected mc, subset, importance or auto, got \"" + name + "\"");
}

}  // namespace hps::uq::reliability
