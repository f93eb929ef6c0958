// `hps merge OUT DIR...` for the shards of `hps risk --shard i/K`: the
// shards' closed loops interleaved into one journal per event, from which
// the estimates replay without running a loop (risk_shard.hpp), giving the
// risk.json of one process.

#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "hps/uq/reliability/risk_checkpoint.hpp"
#include "hps/uq/reliability/risk_shard.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/event_risks.hpp"
#include "tools/hps/study_files.hpp"

namespace hps::cli {
namespace {

namespace fs = std::filesystem;
namespace rel = uq::reliability;

struct RiskShardFile {
  std::string file;
  rel::RiskCheckpoint content;
  std::map<std::string, std::string> entries;  // its identity by key
  int index = 0, count = 0;
};

const std::string& entry(const RiskShardFile& s, const std::string& key) {
  const auto it = s.entries.find(key);
  if (it == s.entries.end()) {
    throw std::invalid_argument(s.file + ": not a shard of `hps risk --shard` (no " + key + " recorded)");
  }
  return it->second;
}

// The identity without the shard's own entries: what every shard of one
// estimate shares, and what the merged estimates must have.
uq::StudyIdentity shared_identity(const rel::RiskCheckpoint& c) {
  uq::StudyIdentity shared;
  for (const auto& entry : c.identity) {
    if (entry.first.rfind("shard.", 0) != 0) shared.push_back(entry);
  }
  return shared;
}

}  // namespace

int merge_risk_shards(const std::string& out, const std::vector<std::string>& shard_folders,
                      const mpc::ModelRegistry& registry) {
  if (fs::exists(out) && (!fs::is_directory(out) || !fs::is_empty(out))) {
    throw std::invalid_argument(out + " exists and is not an empty folder: hps merge writes a new one");
  }
  std::vector<RiskShardFile> shards;
  for (const std::string& dir : shard_folders) {
    RiskShardFile s;
    s.file = (fs::path(dir) / kRiskShardFile).string();
    if (!fs::exists(s.file)) {
      throw std::invalid_argument(dir + ": no " + std::string(kRiskShardFile) +
                                  " (is it the output folder of a finished `hps risk --shard`?)");
    }
    s.content = rel::read_risk_checkpoint(s.file);
    for (const auto& [k, v] : s.content.identity) s.entries[k] = v;
    s.index = std::stoi(entry(s, "shard.index"));
    s.count = std::stoi(entry(s, "shard.count"));
    shards.push_back(std::move(s));
  }
  const RiskShardFile& first = shards.front();
  const int count = first.count;
  std::vector<const RiskShardFile*> by_index(static_cast<std::size_t>(count), nullptr);
  const uq::StudyIdentity identity = shared_identity(first.content);
  for (const RiskShardFile& s : shards) {
    if (s.count != count || s.index < 0 || s.index >= count) {
      throw std::invalid_argument(s.file + ": shard " + std::to_string(s.index) + " of " + std::to_string(s.count) +
                                  ", but " + first.file + " is one of " + std::to_string(count));
    }
    if (by_index[static_cast<std::size_t>(s.index)]) {
      throw std::invalid_argument(s.file + ": shard " + std::to_string(s.index) + " is given twice (also " +
                                  by_index[static_cast<std::size_t>(s.index)]->file + ")");
    }
    by_index[static_cast<std::size_t>(s.index)] = &s;
    if (const std::string diff = uq::identity_difference(identity, shared_identity(s.content)); !diff.empty()) {
      throw std::invalid_argument(s.file + " is a shard of other estimates than " + first.file + ": " + diff);
    }
    if (entry(s, "shard.scenario_file") != entry(first, "shard.scenario_file") ||
        entry(s, "shard.method") != entry(first, "shard.method")) {
      throw std::invalid_argument(s.file + " is a shard of another `hps risk` command than " + first.file +
                                  " (scenario file or --method)");
    }
  }
  for (int i = 0; i < count; ++i) {
    if (!by_index[static_cast<std::size_t>(i)]) {
      throw std::invalid_argument("shard " + std::to_string(i) + " of " + std::to_string(count) +
                                  " is missing (give the output folders of all " + std::to_string(count) + " shards)");
    }
  }

  // The command the shards ran, whole.
  RiskArguments args;
  args.scenario = entry(first, "shard.scenario_file");
  args.method = entry(first, "shard.method");
  args.max_runs = std::stoll(entry(first, "risk.max_runs"));
  if (const long long n = std::stoll(entry(first, "risk.samples_per_level")); n != 0) args.level_runs = n;
  args.subset_chains = entry(first, "risk.subset_chains");
  args.screen_spread_scale = std::stod(entry(first, "risk.screen_spread_scale"));
  args.screen_margin = std::stod(entry(first, "risk.screen_margin"));
  args.target_cov = std::stod(entry(first, "risk.target_cov"));
  args.confidence = std::stod(entry(first, "risk.confidence"));
  args.seed = std::stoull(entry(first, "risk.seed"));
  rel::RiskCheckpoint merged;
  merged.identity = identity;
  for (std::size_t e = 0; e < first.content.events.size(); ++e) {
    const std::string& name = first.content.events[e].first;
    args.events.push_back(name);
    std::vector<const rel::RiskJournal*> journals;
    for (const RiskShardFile* s : by_index) {
      if (s->content.events.size() != first.content.events.size() || s->content.events[e].first != name) {
        throw std::invalid_argument(s->file + " holds other events than " + first.file);
      }
      journals.push_back(&s->content.events[e].second);
    }
    merged.events.emplace_back(name, rel::interleave_shard_journals(journals));
  }
  const uq::Scenario scenario = load(args.scenario, registry);
  const std::string folder = output_folder(out, args.scenario, "risk");
  const RiskStudy study = run_risk_study(args, scenario, folder, print_event_risk, nullptr, &merged);
  std::printf("hps: merged %d shards\nwrote %s/risk.json\n", count, study.folder.c_str());
  return kSuccess;
}

}  // namespace hps::cli
