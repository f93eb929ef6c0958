#pragma once

// What `hps risk` does but the printing, so that the Python module
// (hps.risk) runs the very same: the events chosen, the options from the
// arguments and the scenario, the checkpoint kept while the estimates run,
// and risk.json.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hps/mpc/model_registry.hpp"
#include "hps/uq/reliability/risk_checkpoint.hpp"
#include "hps/uq/reliability/risk_study.hpp"
#include "hps/uq/study/scenario.hpp"
#include "tools/hps/risk_arguments.hpp"

namespace hps::cli {

struct EventRisk {
  const uq::Event* event = nullptr;  // into the scenario
  uq::reliability::RiskEstimate estimate;
};

struct RiskStudy {
  uq::reliability::RiskOptions options;  // as the estimates ran (without the journal)
  std::string method;                    // as asked ("auto", ...)
  std::vector<EventRisk> events;
  std::string folder;  // where risk.json was published, or empty
};

// The engine's options from the arguments and the scenario (--seed defaults
// to study.mc.seed, --threads to study.threads); throws
// std::invalid_argument for a bad value.
uq::reliability::RiskOptions risk_options(const RiskArguments& args, const uq::Scenario& scenario);

// `problems` as one std::invalid_argument, each key with the option that
// sets it ("--max-runs (risk.max_runs): ..."); nothing when empty.
void throw_risk_problems(const std::vector<SettingProblem>& problems);

// The events --event names (every event without it); throws
// std::invalid_argument for a scenario without events or an unknown name.
std::vector<const uq::Event*> chosen_events(const RiskArguments& args, const uq::Scenario& scenario);

// Estimates every chosen event, in order, calling `report` after each. With
// `folder` non-empty: the folder is locked (io::PublishedFolder), the closed
// loops run so far are kept in its checkpoint.hpsstate at most every
// args.checkpoint_seconds, args.resume continues from that checkpoint (which
// must be of the same estimates: the same options, events and scenario
// settings, else std::invalid_argument saying what changed), and risk.json is
// published there at the end, the checkpoint going with the previous folder.
// A resumed estimate has the bits of an uninterrupted one. With `spread`
// (MPI ranks, each calling this with the same arguments and only rank 0
// with a folder) the batches of closed loops are shared among the ranks and
// no checkpoint is kept.
//
// With args.shard ("i/K"; Monte Carlo and importance sampling only) only
// the shard's batches of closed loops run (uq/reliability/risk_shard.hpp);
// `folder` gets risk_shard.hpsstate instead of risk.json, and the estimates
// returned (and reported) are not the events'. With `merged` (hps merge: the
// shards' closed loops interleaved, with their identity) the estimates
// start from it as from a checkpoint, which must be of the same estimates.
//
// Monte Carlo estimates every event on one set of closed loops
// (estimate_monte_carlo_risks), reporting them all at its end; the other
// methods estimate one event after the other. `progress` (may be null) is
// told how the closed loops advance (RiskOptions::observer); when it asks
// to stop, the estimates end with uq::StudyStopped, its message saying what
// was kept: with a folder the checkpoint is written first (every batch that
// ran whole; a resume continues it to the same bits) and nothing is
// published.
RiskStudy run_risk_study(const RiskArguments& args, const uq::Scenario& scenario, const std::string& folder,
                         const std::function<void(const EventRisk&)>& report,
                         uq::reliability::BatchSpread* spread = nullptr,
                         const uq::reliability::RiskCheckpoint* merged = nullptr,
                         uq::RunObserver* progress = nullptr);

inline constexpr const char* kRiskShardFile = "risk_shard.hpsstate";

// Prints one event's estimate as `hps risk` does.
void print_event_risk(const EventRisk& risk);

// `hps merge OUT DIR...` for folders of `hps risk --shard`: checks that the
// shards are the K shares of one estimate, interleaves their closed loops and
// writes the risk.json one process writes; the exit code.
int merge_risk_shards(const std::string& out, const std::vector<std::string>& shard_folders,
                      const mpc::ModelRegistry& registry);

// risk.json's document.
nlohmann::json risk_json(const uq::Scenario& scenario, const RiskStudy& study);

}  // namespace hps::cli
