#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "hps/io/published_folder.hpp"
#include "hps/uq/analysis/gpc_error_summary.hpp"
#include "hps/uq/run.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/interrupt_stop.hpp"
#include "tools/hps/option_checks.hpp"
#include "tools/hps/progress_bar.hpp"
#include "tools/hps/run_arguments.hpp"
#include "tools/hps/study_files.hpp"
#include "tools/hps/study_outputs.hpp"

namespace hps::cli {
namespace {

// Forwards progress to the bar, and each checkpoint to the tests' signals.
class StudyObserver : public uq::RunObserver {
 public:
  StudyObserver(uq::RunObserver* progress, CheckpointSignals signals) : progress_(progress), signals_(signals) {}
  void on_sample(const uq::RunProgress& p) override {
    if (progress_) progress_->on_sample(p);
  }
  void on_finish(const uq::RunProgress& p) override {
    if (progress_) progress_->on_finish(p);
  }
  void on_checkpoint(std::int64_t, std::int64_t) override { signals_.after_checkpoint(); }

 private:
  uq::RunObserver* progress_;
  CheckpointSignals signals_;
};

// The outputs of a finished study.
void write_outputs(const RunArguments& args, const std::string& folder, const uq::Scenario& scenario,
                   const uq::RunOptions& options, const uq::Result& result, const uq::RunSummary& summary) {
  const std::optional<uq::SurrogateAnalysis> surrogate = surrogate_analysis(args, scenario, options, result);
  const std::string text = args.format == OutputFormat::NetCdf ? read_text(args.scenario) : std::string();
  write_study_outputs(args, folder, scenario, text, options, result, summary, surrogate ? &*surrogate : nullptr);
}

// What is refused under mpirun with several ranks, and why.
void check_ranks(const RunArguments& args, const uq::RunOptions& options) {
  std::string why;
  if (!args.shard.empty()) why = "--shard: not with mpirun (the ranks already share the blocks)";
  if (args.resume) why = "--resume: not with mpirun (ranks write no checkpoints; resume without mpirun)";
  if (args.checkpoint_seconds_given) why = "--checkpoint-seconds: not with mpirun (ranks write no checkpoints)";
  if (!uq::spreads_over_processes(options)) {
    why = uq::one_process_study(options) + " runs in one process: run it without mpirun";
  }
  if (!why.empty()) throw std::invalid_argument(why);
}

// The study spread over the ranks of `distribution`: every rank runs
// blocks, rank 0 writes the files one run writes and prints the report.
int run_on_ranks(const RunArguments& args, const uq::Scenario& scenario, uq::RunOptions options,
                 io::PublishedFolder* published, Distribution& distribution) {
  std::unique_ptr<uq::BlockExchange> exchange = distribution.exchange();
  uq::RunSummary summary;
  const std::optional<uq::Result> result = uq::run_distributed(scenario, options, *exchange, &summary);
  if (!result) return kSuccess;  // rank 0 writes and reports
  write_outputs(args, published->staging().string(), scenario, options, *result, summary);
  published->publish();
  std::printf("hps: %d MPI ranks\n", distribution.ranks());
  print_study_report(scenario, *result, summary, output_folder(args.out, args.scenario, uq::method_name(options.method)));
  return summary.failed_samples > 0 && options.method == uq::Method::Gpc ? kStudyIncomplete : kSuccess;
}

int run_study(const RunArguments& args, const mpc::ModelRegistry& registry, Distribution* distribution) {
  const bool ranked = distribution && distribution->ranks() > 1;
  const bool writer = !ranked || distribution->rank() == 0;
  ProgressBar bar;
  StudyObserver observer(args.study.progress && writer ? &bar : nullptr,
                         {args.kill_after_checkpoint, args.interrupt_after_checkpoint});
  uq::Scenario scenario;
  uq::RunOptions options;
  std::unique_ptr<io::PublishedFolder> published;  // on the writer only
  std::string folder;
  // Everything that reads input and checks it, before any rank starts: with
  // several ranks they agree first that every one of them can.
  std::exception_ptr error;
  try {
    scenario = load(args.scenario, registry);
    options = study_options(args, scenario);
    options.observer = &observer;
    if (ranked) check_ranks(args, options);
    if (writer) {
      folder = output_folder(args.out, args.scenario, uq::method_name(options.method));
      published = std::make_unique<io::PublishedFolder>(folder);
    }
  } catch (...) {
    if (!ranked) throw;
    error = std::current_exception();
  }
  if (ranked) {
    const Distribution::Agreement agreed = distribution->agree(!error);
    if (error && distribution->rank() > 0 && !agreed.rank0_ok) throw QuietExit{kBadInput};  // rank 0 says why
    if (error) std::rethrow_exception(error);
    if (!agreed.all_ok) {
      if (distribution->rank() > 0) throw QuietExit{kBadInput};
      throw std::invalid_argument("another MPI rank cannot run the study (its message above says why)");
    }
  }
  namespace fs = std::filesystem;
  const std::string checkpoint = (fs::path(folder) / kCheckpointFile).string();
  if (writer && !args.resume && fs::exists(checkpoint)) {
    if (ranked) throw std::invalid_argument(checkpoint + " holds an unfinished study: continue it without mpirun "
                                            "(--resume), or remove it to start again");
    throw std::invalid_argument(checkpoint + " holds an unfinished study: pass --resume to continue it, or remove it "
                                "to start again");
  }
  if (ranked) return run_on_ranks(args, scenario, options, published.get(), *distribution);

  const std::string shard_file = (fs::path(folder) / kShardFile).string();
  const bool sharded = !args.shard.empty();
  if (sharded && fs::exists(shard_file)) {
    throw std::invalid_argument(shard_file + " exists: this shard is done (remove it to run the shard again)");
  }
  const uq::RunOptions resolved = uq::resolve_algorithm(options, scenario.dimension());
  if (!uq::runs_in_blocks(resolved)) {
    if (sharded || args.resume) {
      throw std::invalid_argument(std::string(sharded ? "--shard" : "--resume") + ": not available for " +
                                  uq::one_process_study(resolved) + ", which runs in one process");
    }
  } else {
    // The checkpoint lives in the target, which publishing replaces: it
    // survives every failure before the result is complete, and goes with
    // the previous result when the new one is in place.
    published->create_target();
    options.checkpoint = {checkpoint, args.checkpoint_seconds, args.resume};
  }
  uq::RunSummary summary;
  // Ctrl-C stops a study in blocks after the blocks under way, its
  // checkpoint written (--resume continues it); the others end at once.
  std::optional<InterruptStop> interrupt;
  if (uq::runs_in_blocks(resolved)) options.observer = &interrupt.emplace(&observer);
  const auto saying_how_to_resume = [](const auto& run) {
    try {
      return run();
    } catch (const uq::StudyStopped& e) {
      throw uq::StudyStopped(std::string(e.what()) + "; the same command with --resume continues it");
    }
  };
  if (sharded) {
    uq::StudyState state = saying_how_to_resume([&] { return uq::run_shard(scenario, options, &summary); });
    interrupt.reset();
    state.context = {{"scenario_file", fs::absolute(args.scenario).string()},
                     {"solver", mpc::solver_name(scenario.mpc.solver)},
                     {"surrogate_samples", std::to_string(args.surrogate_samples)}};
    uq::write_state_file(published->file(kShardFile), state);
    published->publish();
    std::printf("hps: shard %d of %d: blocks %lld..%lld of %lld (%lld samples) in %.2f s\n  wrote %s\n",
                options.shard.index, options.shard.count, static_cast<long long>(state.first_block),
                static_cast<long long>(state.end_block) - 1, static_cast<long long>(state.block_count),
                static_cast<long long>(summary.samples), summary.wall_seconds, shard_file.c_str());
    return kSuccess;
  }
  const uq::Result result = saying_how_to_resume([&] { return uq::run(scenario, options, &summary); });
  interrupt.reset();
  write_outputs(args, published->staging().string(), scenario, options, result, summary);
  // The previous folder, and with it the checkpoint that has served, goes.
  published->publish();
  print_study_report(scenario, result, summary, folder);
  return summary.failed_samples > 0 && options.method == uq::Method::Gpc ? kStudyIncomplete : kSuccess;
}

}  // namespace

void print_study_report(const uq::Scenario& scenario, const uq::Result& result, const uq::RunSummary& summary,
                        const std::string& folder) {
  const mpc::ModelInfo& info = scenario.model->info();
  std::printf("hps: %s on %s\n%s\n", summary.method == uq::Method::Gpc ? "gPC" : "Monte Carlo", info.name.c_str(),
              summary.full_report().c_str());
  for (const auto& f : result.failures) {
    std::printf("  failed sample %lld at t = %g: %s\n", static_cast<long long>(f.index), f.time, f.reason.c_str());
  }
  std::printf("  peak over time of mean ± 3 std (deviation coordinates for states):\n");
  for (int q = 0; q < result.quantity_count(); ++q) {
    const auto [low, high] = result.band_extremes(q, 3.0);
    const bool input = q >= info.nx();
    const std::string& unit = input ? info.input_units[q - info.nx()] : info.state_units[q];
    std::printf("    %-6s [%12.6g, %12.6g] %s%s\n", result.quantities[q].c_str(), low, high, unit.c_str(),
                input ? "  (input)" : "");
  }
  if (const std::string line = uq::estimated_error_line(result); !line.empty()) std::printf("  %s\n", line.c_str());
  std::printf("  wrote %s/\n", folder.c_str());
}

void add_run_command(CLI::App& app, const mpc::ModelRegistry& registry, Distribution* distribution, int& exit_code) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* cmd = app.add_subcommand("run", "Run a gPC or Monte Carlo study and write its moments");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML)")->required();
  args->add_to(*cmd);
  cmd->callback([args, cmd, &registry, distribution, &exit_code] {
    args->checkpoint_seconds_given = cmd->count("--checkpoint-seconds") > 0;
    exit_code = run_study(*args, registry, distribution);
  });
}

}  // namespace hps::cli
