#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "hps/io/published_folder.hpp"
#include "hps/io/scenario_json.hpp"
#include "hps/io/text_file.hpp"
#include "hps/uq/reliability/risk_study.hpp"
#include "tools/hps/cli_common.hpp"

namespace hps::cli {
namespace {

namespace rel = uq::reliability;

struct RiskArguments {
  std::string scenario;
  std::vector<std::string> events;
  std::string method = "auto";
  std::int64_t max_runs = 10000;
  std::int64_t level_runs = 1000;
  double target_cov = 0.1;
  double confidence = 0.95;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::string out;
};

// JSON has no infinity: an unbounded CoV is written as null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json estimate_json(const uq::Scenario& scenario, const uq::Event& event, const rel::RiskEstimate& e) {
  nlohmann::json j;
  j["name"] = event.name;
  j["quantity"] = event.quantity;
  j[hps::uq::direction_name(event.direction)] = event.level;
  if (std::isfinite(event.window_start)) j["window"] = {event.window_start, event.window_end};
  j["method"] = rel::risk_method_name(e.method);
  if (!e.choice.empty()) j["choice"] = e.choice;
  j["probability"] = e.probability;
  j["interval"] = {e.lower, e.upper};
  j["interval_kind"] = e.interval_kind;
  j["confidence"] = e.confidence;
  j["cov"] = finite_or_null(e.cov);
  if (e.method == rel::RiskMethod::Subset) {
    j["cov_uncorrelated_levels"] = finite_or_null(e.cov_uncorrelated);
    j["cov_correlated_levels"] = finite_or_null(e.cov_correlated);
  }
  j["runs"] = e.runs;
  j["hits"] = e.hits;
  j["failed_runs"] = e.failed_runs;
  j["complete"] = e.complete;
  if (e.surrogate_probability >= 0.0) {
    j["surrogate"] = {{"probability", e.surrogate_probability}, {"runs", e.surrogate_runs}};
  }
  if (!e.levels.empty()) {
    nlohmann::json levels = nlohmann::json::array();
    for (const rel::SubsetLevel& l : e.levels) {
      levels.push_back({{"threshold", finite_or_null(l.threshold)},
                        {"probability", l.probability},
                        {"gamma", l.gamma},
                        {"acceptance", finite_or_null(l.acceptance)},
                        {"runs", l.runs}});
    }
    j["levels"] = levels;
  }
  nlohmann::json hits = nlohmann::json::array();
  for (const rel::EventHit& h : e.hit_samples) {
    nlohmann::json theta = nlohmann::json::object();
    for (const uq::UncertainParameter& p : scenario.uncertain) theta[p.name] = h.theta(p.index);
    hits.push_back({{"theta", theta}, {"time", h.time}, {"margin", h.margin}});
  }
  j["hit_samples"] = hits;
  return j;
}

int risk(const RiskArguments& args, const mpc::ModelRegistry& registry) {
  const uq::Scenario scenario = load(args.scenario, registry);
  if (scenario.events.empty()) {
    throw std::invalid_argument(args.scenario + ": the scenario defines no [[events]] (see docs/risk.md)");
  }
  std::vector<const uq::Event*> chosen;
  for (const std::string& name : args.events) {
    const uq::Event* found = nullptr;
    for (const uq::Event& e : scenario.events) {
      if (e.name == name) found = &e;
    }
    if (!found) {
      std::string known;
      for (const uq::Event& e : scenario.events) known += " " + e.name;
      throw std::invalid_argument("--event: " + args.scenario + " has no event \"" + name + "\" (its events:" + known + ")");
    }
    chosen.push_back(found);
  }
  if (chosen.empty()) {
    for (const uq::Event& e : scenario.events) chosen.push_back(&e);
  }
  rel::RiskOptions options;
  options.method = rel::parse_risk_method(args.method);
  options.max_runs = args.max_runs;
  options.samples_per_level = args.level_runs;
  options.target_cov = args.target_cov;
  options.confidence = args.confidence;
  options.seed = args.seed.value_or(scenario.study.mc.seed);
  options.threads = args.threads.value_or(scenario.study.threads);
  // The engine's checks, before the output folder is made.
  throw_if_any(rel::validate(options));
  const std::string folder = output_folder(args.out, args.scenario, "risk");
  io::PublishedFolder published(folder);  // locked now, published whole at the end

  nlohmann::json out;
  out["scenario"] = io::scenario_json(scenario);
  out["method"] = args.method;
  out["seed"] = options.seed;
  out["max_runs"] = options.max_runs;
  out["events"] = nlohmann::json::array();
  std::printf("hps risk: %s, %zu event(s), method %s, confidence %g, seed %llu\n", scenario.source.c_str(),
              chosen.size(), args.method.c_str(), options.confidence, static_cast<unsigned long long>(options.seed));
  for (const uq::Event* event : chosen) {
    const rel::RiskEstimate e = rel::estimate_risk(scenario, *event, options);
    out["events"].push_back(estimate_json(scenario, *event, e));
    std::printf("%s (%s %s %g", event->name.c_str(), event->quantity.c_str(), hps::uq::direction_name(event->direction),
                event->level);
    if (std::isfinite(event->window_start)) std::printf(", t in [%g, %g]", event->window_start, event->window_end);
    std::printf("): P = %.4g, %g %% interval [%.4g, %.4g] (%s), CoV %.3g, %lld closed loops (%lld hit",
                e.probability, 100.0 * e.confidence, e.lower, e.upper, e.interval_kind.c_str(), e.cov,
                static_cast<long long>(e.runs), static_cast<long long>(e.hits));
    if (e.failed_runs > 0) std::printf(", %lld failed", static_cast<long long>(e.failed_runs));
    std::printf("), %s\n", rel::risk_method_name(e.method));
    if (!e.choice.empty()) std::printf("  auto chose %s\n", e.choice.c_str());
    if (e.surrogate_probability >= 0.0) {
      std::printf("  surrogate: P ~ %.4g from its %lld closed loops\n", e.surrogate_probability,
                  static_cast<long long>(e.surrogate_runs));
    }
    if (e.zero_failure) std::printf("  no loop hit: P <= %.4g with %g %% confidence\n", e.upper, 100.0 * e.confidence);
    if (!e.complete) std::printf("  incomplete: the run budget ended before a level hit the event\n");
  }
  io::write_text_file(published.file("risk.json"), out.dump(2));
  published.publish();
  std::printf("wrote %s/risk.json\n", folder.c_str());
  return kSuccess;
}

}  // namespace

void add_risk_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto args = std::make_shared<RiskArguments>();
  CLI::App* cmd = app.add_subcommand("risk", "Probabilities of the scenario's [[events]] with confidence intervals");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML) with [[events]]")->required();
  cmd->add_option("--event", args->events, "Only this event (repeatable); default: all");
  cmd->add_option("--method", args->method, "mc, subset, importance or auto")
      ->check(CLI::IsMember({"mc", "subset", "importance", "auto"}))
      ->capture_default_str();
  cmd->add_option("--max-runs", args->max_runs, "Closed loops at most per event")
      ->capture_default_str();
  cmd->add_option("--level-runs", args->level_runs, "Subset simulation: closed loops per level (a multiple of 10)")
      ->capture_default_str();
  cmd->add_option("--target-cov", args->target_cov, "auto: the CoV the chosen method is sized for")
      ->capture_default_str();
  cmd->add_option("--confidence", args->confidence, "Confidence of the intervals")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Random seed (default: the scenario's study.mc.seed)");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores); the result does not depend on it");
  cmd->add_option("--out", args->out, "Output folder (default out/<scenario>/risk)");
  cmd->callback([args, &registry, &exit_code] { exit_code = risk(*args, registry); });
}

}  // namespace hps::cli
