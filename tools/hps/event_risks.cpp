#include "tools/hps/event_risks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "hps/io/published_folder.hpp"
#include "hps/io/scenario_json.hpp"
#include "hps/io/text_file.hpp"
#include "hps/uq/reliability/risk_checkpoint.hpp"
#include "hps/uq/study/run_observer.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/study_files.hpp"

namespace hps::cli {
namespace {

namespace rel = uq::reliability;

// JSON has no infinity: an unbounded CoV is written as null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json estimate_json(const uq::Scenario& scenario, const uq::Event& event, const rel::RiskEstimate& e) {
  nlohmann::json j;
  j["name"] = event.name;
  j["quantity"] = event.quantity;
  j[hps::uq::direction_name(event.direction)] = event.level;
  if (std::isfinite(event.window_start)) j["window"] = {event.window_start, event.window_end};
  if (event.check != uq::EventCheck::Instants) j["check"] = uq::check_name(event.check);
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
    j["cov_genealogy"] = finite_or_null(e.cov_genealogy);
  }
  if (e.method == rel::RiskMethod::Importance) j["pareto_k"] = finite_or_null(e.pareto_k);
  if (e.level_runs > 0) {  // N was not given
    j["level_runs"] = e.level_runs;
    j["level_runs_choice"] = e.level_runs_choice;
  }
  j["runs"] = e.runs;
  j["hits"] = e.hits;
  j["failed_runs"] = e.failed_runs;
  j["complete"] = e.complete;
  if (e.surrogate_probability >= 0.0 || e.surrogate_runs > 0) {  // subset simulation's screen has no P of its own
    const nlohmann::json p = e.surrogate_probability >= 0.0 ? nlohmann::json(e.surrogate_probability) : nullptr;
    j["surrogate"] = {{"probability", p}, {"runs", e.surrogate_runs}};
  }
  if (!e.levels.empty()) {
    nlohmann::json levels = nlohmann::json::array();
    for (const rel::SubsetLevel& l : e.levels) {
      levels.push_back({{"threshold", finite_or_null(l.threshold)},
                        {"probability", l.probability},
                        {"gamma", l.gamma},
                        {"acceptance", finite_or_null(l.acceptance)},
                        {"proposal_scale", finite_or_null(l.proposal_scale)},
                        {"runs", l.runs},
                        {"cov_genealogy", l.genealogy_cov},
                        {"correlation_with_previous", l.correlation_with_previous}});
      if (std::isfinite(l.screen_pass)) {
        levels.back()["screen"] = {{"offset", l.screen_offset},
                                   {"spread", finite_or_null(l.screen_spread)},
                                   {"pass", l.screen_pass}};
      }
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

// parse(text), its error prefixed by the option's name.
template <class Parse>
auto parsed_option(const char* option, Parse parse, const std::string& text) {
  try {
    return parse(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(option) + ": " + e.what());
  }
}

// Writes the checkpoint after a batch when `seconds` have passed since the
// last one (0: after every batch), then the tests' signals.
class CheckpointWriter {
 public:
  CheckpointWriter(std::string path, double seconds, CheckpointSignals signals)
      : path_(std::move(path)), seconds_(seconds), signals_(signals), last_(std::chrono::steady_clock::now()) {}
  void after_batch(const rel::RiskCheckpoint& checkpoint) {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < seconds_) return;
    rel::write_risk_checkpoint(path_, checkpoint);
    last_ = std::chrono::steady_clock::now();
    signals_.after_checkpoint();
  }

 private:
  std::string path_;
  double seconds_;
  CheckpointSignals signals_;
  std::chrono::steady_clock::time_point last_;
};

// What a stopped estimate kept, and how to go on.
std::string stopped_message(bool checkpointed, bool sharded, const std::string& checkpoint_path) {
  const std::string stopped = "risk estimates stopped on request; ";
  if (sharded) return stopped + "a shard keeps nothing (run it again)";
  if (!checkpointed) return stopped + "without an output folder nothing is kept";
  return stopped + "the closed loops of every batch that ran whole are kept in " + checkpoint_path +
         ": resume continues them to the bits of an uninterrupted run";
}

}  // namespace

rel::RiskOptions risk_options(const RiskArguments& args, const uq::Scenario& scenario) {
  rel::RiskOptions options;
  options.method = parsed_option("--method", rel::parse_risk_method, args.method);
  options.max_runs = args.max_runs;
  options.samples_per_level = args.level_runs.value_or(0);
  options.subset_chains = parsed_option("--subset-chains", rel::parse_subset_chains, args.subset_chains);
  options.screen_spread_scale = args.screen_spread_scale;
  options.screen_margin = args.screen_margin;
  options.target_cov = args.target_cov;
  options.confidence = args.confidence;
  options.seed = args.seed.value_or(scenario.study.mc.seed);
  options.threads = args.threads.value_or(scenario.study.threads);
  if (std::isnan(args.checkpoint_seconds)) {
    throw std::invalid_argument("--checkpoint-seconds: expected a non-negative number of seconds, got nan");
  }
  return options;
}

void throw_risk_problems(const std::vector<SettingProblem>& problems) {
  static const OptionNames names = {
      {"risk.max_runs", "--max-runs"},       {"risk.samples_per_level", "--level-runs"},
      {"risk.confidence", "--confidence"},   {"risk.target_cov", "--target-cov"},
      {"risk.threads", "--threads"},         {"risk.shard", "--shard"},
      {"risk.subset_chains", "--subset-chains"},
      {"risk.screen_spread_scale", "--screen-spread-scale"}, {"risk.screen_margin", "--screen-margin"},
  };
  std::string text;
  for (const SettingProblem& p : problems) {
    std::string message = p.message;
    for (const auto& [k, option] : names) {
      // Another key the message points to, "(risk.samples_per_level)", by its option too.
      const std::string mention = "(" + k + ")";
      if (const std::size_t at = message.find(mention); at != std::string::npos) {
        message.replace(at, mention.size(), "(" + option + ", " + k + ")");
      }
    }
    text += (text.empty() ? "" : "\n") + option_and_key(p.key, names) + ": " + message;
  }
  if (!text.empty()) throw std::invalid_argument(text);
}

std::vector<const uq::Event*> chosen_events(const RiskArguments& args, const uq::Scenario& scenario) {
  if (scenario.events.empty()) {
    throw std::invalid_argument(scenario.source + ": the scenario defines no [[events]] (see docs/risk.md)");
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
      throw std::invalid_argument("--event: " + scenario.source + " has no event \"" + name + "\" (its events:" + known +
                                  ")");
    }
    if (std::find(chosen.begin(), chosen.end(), found) != chosen.end()) {
      throw std::invalid_argument("--event: \"" + name + "\" is named twice (each event is estimated once)");
    }
    chosen.push_back(found);
  }
  if (chosen.empty()) {
    for (const uq::Event& e : scenario.events) chosen.push_back(&e);
  }
  return chosen;
}

RiskStudy run_risk_study(const RiskArguments& args, const uq::Scenario& scenario, const std::string& folder,
                         const std::function<void(const EventRisk&)>& report, rel::BatchSpread* spread,
                         const rel::RiskCheckpoint* merged, uq::RunObserver* progress) {
  namespace fs = std::filesystem;
  RiskStudy study;
  study.options = risk_options(args, scenario);
  study.method = args.method;
  const std::vector<const uq::Event*> events = chosen_events(args, scenario);
  const bool sharded = !args.shard.empty();
  if (sharded) {
    const uq::ShardOptions shard = parse_shard(args.shard);
    study.options.shard = rel::RiskShard{shard.index, shard.count};
    if (study.options.method != rel::RiskMethod::MonteCarlo && study.options.method != rel::RiskMethod::Importance) {
      throw std::invalid_argument("--shard: only with --method mc or importance (" + args.method +
                                  ": subset simulation's levels, and auto's choice, follow from the closed loops "
                                  "before them, so its shares cannot run apart; MPI ranks share them instead)");
    }
    if (spread) throw std::invalid_argument("--shard: not with mpirun (the ranks already share the batches)");
    if (args.resume) throw std::invalid_argument("--shard: not with --resume (a shard that stopped is run again)");
    if (folder.empty()) throw std::invalid_argument("--shard: needs an output folder (for risk_shard.hpsstate)");
  }
  throw_risk_problems(args.unused());
  for (const uq::Event* e : events) throw_risk_problems(rel::validate(scenario, *e, study.options));  // before any folder
  if (folder.empty() && args.resume && !spread) {
    throw std::invalid_argument("resume: needs an output folder (the checkpoint is kept there)");
  }
  if (spread && (args.resume || args.checkpoint_seconds_given)) {
    throw std::invalid_argument(std::string(args.resume ? "--resume" : "--checkpoint-seconds") +
                                ": not with mpirun (ranks write no checkpoints; resume without mpirun)");
  }
  const bool checkpointed = !folder.empty() && !spread && !sharded;

  std::unique_ptr<io::PublishedFolder> published;  // locked now, published whole at the end
  rel::RiskCheckpoint checkpoint;
  std::string checkpoint_path;
  if (!folder.empty()) {
    published = std::make_unique<io::PublishedFolder>(folder);
  }
  if (checkpointed) {
    checkpoint_path = (fs::path(folder) / kCheckpointFile).string();
    checkpoint.identity = rel::risk_identity(study.options, events);
    const uq::StudyIdentity settings = scenario_identity(scenario);
    checkpoint.identity.insert(checkpoint.identity.end(), settings.begin(), settings.end());
    rel::RiskCheckpoint recorded;
    if (merged) {
      const std::string changed = uq::identity_difference(merged->identity, checkpoint.identity);
      if (!changed.empty()) {
        throw std::invalid_argument("the shards are of other estimates than " + scenario.source +
                                    " gives now; changed: " + changed);
      }
      recorded = *merged;
    } else if (fs::exists(checkpoint_path)) {
      if (!args.resume) {
        throw std::invalid_argument(checkpoint_path + " holds an unfinished risk estimate: pass --resume to continue "
                                    "it, or remove it to start again");
      }
      recorded = rel::read_risk_checkpoint(checkpoint_path);
      const std::string changed = uq::identity_difference(recorded.identity, checkpoint.identity);
      if (!changed.empty()) {
        throw std::invalid_argument(checkpoint_path + ": the checkpoint is of other estimates; changed: " + changed);
      }
    }
    // One journal per event, those of the checkpoint first filled; the
    // vector is complete before any pointer into it is taken.
    for (const uq::Event* e : events) {
      rel::RiskJournal journal;
      for (auto& [name, j] : recorded.events) {
        if (name == e->name) journal = std::move(j);
      }
      checkpoint.events.emplace_back(e->name, std::move(journal));
    }
    // The checkpoint lives in the target, which publishing replaces.
    published->create_target();
  }
  CheckpointWriter writer(checkpoint_path, args.checkpoint_seconds,
                          {args.kill_after_checkpoint, args.interrupt_after_checkpoint});
  rel::RiskCheckpoint shard_file;
  if (sharded) {
    for (const uq::Event* e : events) shard_file.events.emplace_back(e->name, rel::RiskJournal{});
  }
  rel::RiskOptions options = study.options;
  options.spread = spread;
  options.observer = progress;
  if (checkpointed) options.on_batch = [&](const rel::RiskJournal&) { writer.after_batch(checkpoint); };
  const auto journal = [&](std::size_t i) -> rel::RiskJournal* {
    if (sharded) return &shard_file.events[i].second;
    return checkpointed ? &checkpoint.events[i].second : nullptr;
  };
  try {
    if (options.method == rel::RiskMethod::MonteCarlo) {
      // One set of closed loops answers every event (estimate_monte_carlo_risks).
      std::vector<rel::RiskJournal*> journals;
      if (checkpointed || sharded) {
        for (std::size_t i = 0; i < events.size(); ++i) journals.push_back(journal(i));
      }
      std::vector<rel::RiskEstimate> estimates = rel::estimate_monte_carlo_risks(scenario, events, options, journals);
      for (std::size_t i = 0; i < events.size(); ++i) {
        study.events.push_back({events[i], std::move(estimates[i])});
        if (report && !sharded) report(study.events.back());
      }
    } else {
      for (std::size_t i = 0; i < events.size(); ++i) {
        options.journal = journal(i);
        try {
          study.events.push_back({events[i], rel::estimate_risk(scenario, *events[i], options)});
        } catch (const InvalidSetting& e) {  // the level size from the budget, known after the surrogate's fit
          throw_risk_problems(e.problems());
        }
        if (report && !sharded) report(study.events.back());
      }
    }
  } catch (const uq::StudyStopped&) {
    // The journals hold every batch that ran whole: kept now, whatever time
    // the last checkpoint was written; the folder stays unpublished.
    if (checkpointed) rel::write_risk_checkpoint(checkpoint_path, checkpoint);
    throw uq::StudyStopped(stopped_message(checkpointed, sharded, checkpoint_path));
  }
  if (sharded) {
    // What `hps merge` needs besides the closed loops: which share this is,
    // and what the estimates were asked with beyond their identity.
    shard_file.identity = rel::risk_identity(study.options, events);
    const uq::StudyIdentity settings = scenario_identity(scenario);
    shard_file.identity.insert(shard_file.identity.end(), settings.begin(), settings.end());
    shard_file.identity.insert(shard_file.identity.end(),
                               {{"shard.index", std::to_string(study.options.shard->index)},
                                {"shard.count", std::to_string(study.options.shard->count)},
                                {"shard.scenario_file", args.scenario},
                                {"shard.method", args.method}});
    rel::write_risk_checkpoint(published->file(kRiskShardFile), shard_file);
    published->publish();
    study.folder = folder;
  } else if (published) {
    io::write_text_file(published->file("risk.json"), risk_json(scenario, study).dump(2));
    published->publish();
    study.folder = folder;
  }
  return study;
}

nlohmann::json risk_json(const uq::Scenario& scenario, const RiskStudy& study) {
  nlohmann::json out;
  out["scenario"] = io::scenario_json(scenario);
  out["method"] = study.method;
  out["seed"] = study.options.seed;
  out["max_runs"] = study.options.max_runs;
  out["events"] = nlohmann::json::array();
  for (const EventRisk& e : study.events) out["events"].push_back(estimate_json(scenario, *e.event, e.estimate));
  return out;
}

}  // namespace hps::cli
