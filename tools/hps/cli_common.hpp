#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "hps/cli.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/mpc/model_registry.hpp"
#include "hps/mpc/mpc_options.hpp"
#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"
#include "hps/uq/analysis/surrogate_analysis.hpp"

namespace hps::cli {

// Exit codes of the hps program.
enum ExitCode : int {
  kSuccess = 0,
  kStudyIncomplete = 1,  // samples failed (gPC moments invalid from some instant on)
  kBadInput = 2,         // scenario or command-line error
  kInternalError = 3,
  kInterrupted = 130,    // Ctrl-C: a study or risk estimate stopped, what it ran kept for --resume
};

// Thrown on the ranks other than 0 where rank 0 reports the same error:
// the program exits with `code` and prints nothing.
struct QuietExit {
  int code;
};

// For the kill-and-resume and Ctrl-C tests: SIGKILL or SIGINT the process
// itself after the n-th checkpoint written (0: never), a point that depends
// on no timing.
class CheckpointSignals {
 public:
  CheckpointSignals(long long kill_after, long long interrupt_after)
      : kill_after_(kill_after), interrupt_after_(interrupt_after) {}
  void after_checkpoint();

 private:
  long long kill_after_, interrupt_after_, written_ = 0;
};

// Loads a scenario whose model is one of `registry`'s; ScenarioError propagates.
// Prints the scenario's warnings (e.g. a non-smooth function in an equation
// model) on stderr.
uq::Scenario load(const std::string& path, const mpc::ModelRegistry& registry);

// Applies --theta name=value overrides to a parameter vector; throws
// std::invalid_argument naming a bad override.
Eigen::VectorXd apply_theta_overrides(const uq::Scenario& scenario, Eigen::VectorXd theta,
                                      const std::vector<std::string>& overrides);

// Adds --solver (slsqp or sqp) to a command; unset keeps the scenario's.
void add_solver_option(CLI::App& command, std::optional<mpc::SolverKind>& solver);
// Applies --solver, when given, to the scenario's MPC options.
void apply_solver(uq::Scenario& scenario, std::optional<mpc::SolverKind> solver);

// Which command-line option sets each study key ("study.gpc.order" is
// --order), for messages.
using OptionNames = std::vector<std::pair<std::string, std::string>>;
const OptionNames& study_option_names();
// `names` with the keys of `changed` set by other options (compare's
// --mc-samples sets study.mc.samples).
OptionNames with_option_names(OptionNames names, const OptionNames& changed);
// "--order (study.gpc.order)" for a key an option of `names` sets; the key
// alone otherwise. For messages about a setting.
std::string option_and_key(const std::string& key, const OptionNames& names);
// study_option_names() as Python's keywords: "samples" for --samples,
// "max_runs" for --max-runs.
OptionNames keyword_option_names();

// Checks a study's settings after the command line's overrides, before
// anything is written, by the engine's uq::validate; throws
// std::invalid_argument naming the scenario file, the option and its key,
// and what was expected, one line per problem, the command line's own
// `problems` (options it does not use) first.
void validate_study(const uq::Scenario& scenario, const uq::RunOptions& options,
                    const OptionNames& names = study_option_names(), std::vector<SettingProblem> problems = {});

// Refuses --surrogate-samples whose memory would exceed the study's budget
// (uq/memory_budget.hpp), before the study runs; std::invalid_argument.
void check_surrogate_samples(const uq::Scenario& scenario, const uq::RunOptions& options, std::int64_t samples);

// The output folder: --out, or out/<scenario file stem>/<command>; not
// created (io::PublishedFolder writes beside it and publishes it).
std::string output_folder(const std::string& requested, const std::string& scenario_path, const std::string& command);

// Writes a JSON document (pretty) to a file; throws on failure.
void write_text(const std::string& path, const std::string& text);

// The commands; each adds a subcommand whose callback sets `exit_code`.
// `registry` must outlive the parse (the callbacks run inside it).
void add_simulate_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code);
void add_check_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code);
void add_models_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code);
// `distribution`: null, or the ranks `hps run` spreads over (cli.hpp).
void add_run_command(CLI::App& app, const mpc::ModelRegistry& registry, Distribution* distribution, int& exit_code);
void add_compare_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code);
void add_converge_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code);
void add_merge_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code);
// `distribution`: null, or the ranks `hps risk` spreads its closed loops over.
void add_risk_command(CLI::App& app, const mpc::ModelRegistry& registry, Distribution* distribution, int& exit_code);

// Samples the gPC surrogate (quantiles, bound risk, actuator sizing) and
// writes quantiles.csv, risk.csv and sizing.csv into `folder`, on the
// study's thread count.
uq::SurrogateAnalysis write_surrogate_analysis(const std::string& folder, const uq::Scenario& scenario,
                                               const uq::Result& result, std::int64_t samples, int threads);

// Runs tools/plot.py on an output folder (prints why when it cannot).
void run_plot_script(const std::string& folder);

// The human summary of a study: what ran, time, failures, 3σ bands.
void print_study_report(const uq::Scenario& scenario, const uq::Result& result, const uq::RunSummary& summary,
                        const std::string& folder);

}  // namespace hps::cli
