// `hps merge OUT SHARD_DIR...`: the shards of one study (`hps run --shard
// i/K`) into the files one run writes.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hps/io/published_folder.hpp"
#include "hps/mpc/mpc_options.hpp"
#include "hps/uq/run.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/event_risks.hpp"
#include "tools/hps/run_arguments.hpp"
#include "tools/hps/study_files.hpp"
#include "tools/hps/study_outputs.hpp"

namespace hps::cli {
namespace {

struct MergeArguments {
  std::string out;
  std::vector<std::string> shards;
  OutputFormat format = OutputFormat::Csv;
};

std::string context_value(const uq::StudyState& state, const std::string& key, const std::string& file) {
  for (const auto& [k, v] : state.context) {
    if (k == key) return v;
  }
  throw std::invalid_argument(file + ": not a shard of `hps run --shard` (no " + key + " recorded)");
}

int merge(const MergeArguments& args, const mpc::ModelRegistry& registry) {
  namespace fs = std::filesystem;
  // Nothing is overwritten: the output folder is new or empty.
  if (fs::exists(args.out) && (!fs::is_directory(args.out) || !fs::is_empty(args.out))) {
    throw std::invalid_argument(args.out + " exists and is not an empty folder: hps merge writes a new one");
  }
  std::vector<uq::StudyState> shards;
  std::vector<std::string> names;
  for (const std::string& dir : args.shards) {
    const std::string file = (fs::path(dir) / kShardFile).string();
    if (!fs::exists(file)) {
      throw std::invalid_argument(dir + ": no " + std::string(kShardFile) +
                                  " (is it the output folder of a finished `hps run --shard`?)");
    }
    shards.push_back(uq::read_state_file(file));
    names.push_back(dir);
  }
  const std::string first_file = (fs::path(args.shards.front()) / kShardFile).string();
  const std::string scenario_file = context_value(shards.front(), "scenario_file", first_file);
  const std::string solver = context_value(shards.front(), "solver", first_file);
  const long long surrogate_samples = std::stoll(context_value(shards.front(), "surrogate_samples", first_file));
  uq::StudyState whole = uq::merge_shards(std::move(shards), names);

  uq::Scenario scenario = load(scenario_file, registry);
  const std::optional<mpc::SolverKind> kind = mpc::parse_solver(solver);
  if (!kind) throw std::invalid_argument(first_file + ": unknown solver '" + solver + "'");
  apply_solver(scenario, kind);
  uq::RunOptions options = whole.options;
  options.identity = scenario_identity(scenario);
  // The scenario file is read again: it must still say what the shards ran.
  if (const std::string diff = uq::identity_difference(whole.identity, uq::study_identity(options)); !diff.empty()) {
    throw std::invalid_argument(scenario_file + " has changed since the shards ran: " + diff);
  }
  uq::RunSummary summary;
  const uq::Result result = uq::finish_study(scenario, options, std::move(whole), &summary);
  const std::string folder = output_folder(args.out, scenario_file, "merge");
  io::PublishedFolder published(folder);
  RunArguments outputs;
  outputs.scenario = scenario_file;
  outputs.format = args.format;
  outputs.surrogate_samples = surrogate_samples;
  const std::optional<uq::SurrogateAnalysis> surrogate = surrogate_analysis(outputs, scenario, options, result);
  const std::string text = args.format == OutputFormat::NetCdf ? read_text(scenario_file) : std::string();
  write_study_outputs(outputs, published.staging().string(), scenario, text, options, result, summary,
                      surrogate ? &*surrogate : nullptr);
  published.publish();
  std::printf("hps: merged %zu shards\n", args.shards.size());
  print_study_report(scenario, result, summary, folder);
  return summary.failed_samples > 0 && options.method == uq::Method::Gpc ? kStudyIncomplete : kSuccess;
}

}  // namespace

void add_merge_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto args = std::make_shared<MergeArguments>();
  CLI::App* cmd = app.add_subcommand("merge", "Merge the shards of one study (hps run --shard i/K, hps risk --shard i/K) into its results");
  cmd->add_option("out", args->out, "Output folder (new or empty)")->required();
  cmd->add_option("shards", args->shards, "The shards' output folders")->required();
  add_format_option(*cmd, args->format);
  cmd->callback([args, &registry, &exit_code] {
    const bool risk = std::filesystem::exists(std::filesystem::path(args->shards.front()) / kRiskShardFile);
    exit_code = risk ? merge_risk_shards(args->out, args->shards, registry) : merge(*args, registry);
  });
}

}  // namespace hps::cli
