#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "hps/invalid_setting.hpp"
#include "hps/mpc/mpc_options.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/scenario.hpp"
#include "tools/hps/cli_common.hpp"

namespace hps::cli {

// The study options every study command shares (run, compare, converge),
// as given on the command line; unset ones keep the scenario's values.
struct StudyArguments {
  std::optional<uq::Method> method;
  std::optional<int> order, level, threads, points_along, points_across;
  // --kinks, --regression and --tolerance choose an algorithm, --max-runs
  // alone the automatic choice; none of them keeps the scenario's.
  bool kinks = false, regression = false, control_variate = false, sobol = false;
  std::optional<int> bootstrap;
  std::optional<uq::GpcAlgorithm> algorithm;
  std::optional<uq::Sampling> design;
  std::optional<int> max_degree;
  std::optional<uq::GridKind> grid;
  std::vector<int> points;
  std::optional<long long> samples, max_runs;
  std::optional<double> tolerance;
  std::optional<std::uint64_t> seed;
  std::optional<uq::Sampling> sampling;
  std::optional<mpc::SolverKind> solver;
  bool progress = true;  // --no-progress clears it; the command then sets no observer

  void add_to(CLI::App& command, bool with_method_options);
  // The scenario's study settings with these overrides applied.
  uq::RunOptions apply(const uq::Scenario& scenario) const;
  // The options given that `options` (from apply) would not use: a gPC
  // setting in a Monte Carlo study or the reverse, --bootstrap without
  // Sobol indices, --max-degree in Monte Carlo without a control variate,
  // and in gPC what the algorithm that runs does not read. Given and not
  // used would be a silent default; each is a problem keyed as
  // study_option_names() keys it.
  std::vector<SettingProblem> unused_by(const uq::RunOptions& options, int dimension,
                                        const OptionNames& names) const;
};

// How `hps run` writes its tables: CSV files, or one NetCDF-4 file
// (result.nc, engine/io/netcdf_file.hpp) beside summary.json.
enum class OutputFormat { Csv, NetCdf };
// --format csv|netcdf (hps run, hps merge).
void add_format_option(CLI::App& command, OutputFormat& format);

// Everything `hps run` takes besides the scenario's path. The Python module
// fills the same struct from keyword arguments (parse_named_run_arguments),
// so both share the options' names, checks and defaults.
struct RunArguments {
  std::string scenario;  // the scenario file (the command's positional argument)
  std::string out;
  bool dump_samples = false;
  long long surrogate_samples = 100000;
  StudyArguments study;
  std::string shard;
  bool resume = false;
  double checkpoint_seconds = 5.0;
  long long block_samples = 16;
  bool checkpoint_seconds_given = false;
  OutputFormat format = OutputFormat::Csv;
  long long kill_after_checkpoint = 0;  // hidden, for tests: SIGKILL itself after this many checkpoints
  long long interrupt_after_checkpoint = 0;  // hidden, for tests: SIGINT itself (Ctrl-C) after as many

  void add_to(CLI::App& command);
};

// The study's options from the scenario and the arguments, checked as
// `hps run` checks them: the solver override is applied to the scenario, the
// study overrides, samples kept, blocks and shard, then validated (throws
// std::invalid_argument naming the scenario file and the setting) and the
// scenario's settings added to the study's identity. No observer, no
// checkpoint (those depend on the caller's output folder). `names` name the
// options in messages (Python's keywords: keyword_option_names()).
uq::RunOptions study_options(const RunArguments& args, uq::Scenario& scenario,
                             const OptionNames& names = study_option_names());

// Arguments given by name, as Python's keyword arguments: ("max_runs", "40")
// is --max-runs 40, ("kinks", "true") is --kinks ("false": left out), a
// list is several values separated by spaces. Parsed by the options of
// `hps run`, so a bad value gets the program's message, with the keyword's
// name; throws std::invalid_argument (also for an unknown name, listing the
// known ones).
RunArguments parse_named_run_arguments(const std::vector<std::pair<std::string, std::string>>& named);

}  // namespace hps::cli
