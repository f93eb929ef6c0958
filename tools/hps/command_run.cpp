#include <cstdio>
#include <memory>

#include "hps/io/result_files.hpp"
#include "hps/uq/gpc_error_summary.hpp"
#include "hps/uq/run.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/option_checks.hpp"
#include "tools/hps/progress_bar.hpp"
#include "tools/hps/run_arguments.hpp"

namespace hps::cli {
namespace {

struct RunArguments {
  std::string scenario, out;
  bool dump_samples = false;
  long long surrogate_samples = 100000;
  StudyArguments study;
};

int run_study(const RunArguments& args, const mpc::ModelRegistry& registry) {
  uq::Scenario scenario = load(args.scenario, registry);
  apply_solver(scenario, args.study.solver);
  ProgressBar bar;
  uq::RunOptions options = args.study.apply(scenario);
  options.keep_samples = args.dump_samples;
  if (args.study.progress) options.observer = &bar;
  validate_study(scenario, options);
  const std::string folder = output_folder(args.out, args.scenario, uq::method_name(options.method));
  uq::RunSummary summary;
  const uq::Result result = uq::run(scenario, options, &summary);
  io::write_result_files(folder, scenario, options, result, summary);
  if (options.method == uq::Method::Gpc && args.surrogate_samples > 0) {
    write_surrogate_analysis(folder, scenario, result, args.surrogate_samples, options.threads);
  }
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

void add_run_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* cmd = app.add_subcommand("run", "Run a gPC or Monte Carlo study and write its moments");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML)")->required();
  cmd->add_option("--out", args->out, "Output folder (default out/<scenario>/<method>)");
  cmd->add_flag("--dump-samples", args->dump_samples, "Also write every sample's trajectory (samples.csv)");
  cmd->add_option("--surrogate-samples", args->surrogate_samples,
                  "gPC: samples of the surrogate for quantiles, bound risk and sizing (0: none)")
      ->check(integer_in(0LL))
      ->capture_default_str();
  args->study.add_to(*cmd, true);
  cmd->callback([args, &registry, &exit_code] { exit_code = run_study(*args, registry); });
}

}  // namespace hps::cli
