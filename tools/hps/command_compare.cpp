#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "hps/io/published_folder.hpp"
#include "hps/io/result_files.hpp"
#include "hps/io/scenario_json.hpp"
#include "hps/io/surrogate_files.hpp"
#include "hps/uq/analysis/moment_comparison.hpp"
#include "hps/uq/run.hpp"
#include "hps/uq/analysis/surrogate_analysis.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/option_checks.hpp"
#include "tools/hps/progress_bar.hpp"
#include "tools/hps/run_arguments.hpp"

namespace hps::cli {
namespace {

struct CompareArguments {
  std::string scenario, out;
  std::optional<long long> mc_samples;
  bool plot = false;
  StudyArguments study;
};

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

int compare(const CompareArguments& args, const mpc::ModelRegistry& registry) {
  uq::Scenario scenario = load(args.scenario, registry);
  apply_solver(scenario, args.study.solver);
  ProgressBar bar;  // one after the other: the gPC study, then the Monte Carlo one
  uq::RunOptions gpc = args.study.apply(scenario);
  gpc.method = uq::Method::Gpc;
  if (args.study.progress) gpc.observer = &bar;
  uq::RunOptions mc = gpc;
  mc.method = uq::Method::MonteCarlo;
  if (args.mc_samples) mc.mc.samples = *args.mc_samples;
  const OptionNames names = with_option_names(study_option_names(), {{"study.mc.samples", "--mc-samples"}});
  validate_study(scenario, gpc, names);
  validate_study(scenario, mc, names);
  const std::string folder = output_folder(args.out, args.scenario, "compare");
  io::PublishedFolder published(folder);
  const std::string staging = published.staging().string();
  std::filesystem::create_directory(staging + "/gpc");
  std::filesystem::create_directory(staging + "/mc");
  const std::string gpc_folder = folder + "/gpc", mc_folder = folder + "/mc";

  uq::RunSummary gs, ms;
  if (gpc.gpc.algorithm == uq::GpcAlgorithm::Adaptive) {
    std::fprintf(stderr, "hps compare: gPC (adaptive Leja sparse grid, tolerance %g, at most %lld closed loops)\n",
                 gpc.gpc.tolerance, static_cast<long long>(gpc.gpc.max_runs));
  } else if (gpc.gpc.algorithm != uq::GpcAlgorithm::Grid) {
    std::fprintf(stderr, "hps compare: gPC (%s, at most %lld closed loops)\n", uq::algorithm_name(gpc.gpc.algorithm),
                 static_cast<long long>(gpc.gpc.max_runs));
  } else {
    std::fprintf(stderr, "hps compare: gPC (%s grid, order %d)\n", uq::grid_name(gpc.gpc.grid), gpc.gpc.order);
  }
  const uq::Result g = uq::run(scenario, gpc, &gs);
  io::write_result_files(staging + "/gpc", scenario, gpc, g, gs);
  const uq::SurrogateAnalysis surrogate = write_surrogate_analysis(staging + "/gpc", scenario, g, 100000, gpc.threads);
  std::fprintf(stderr, "hps compare: Monte Carlo (%lld samples)\n", static_cast<long long>(mc.mc.samples));
  const uq::Result m = uq::run(scenario, mc, &ms);
  io::write_result_files(staging + "/mc", scenario, mc, m, ms);

  const std::vector<uq::QuantityGap> gaps = uq::compare_moments(g, m);
  const double speedup = gs.wall_seconds > 0 ? ms.wall_seconds / gs.wall_seconds : 0.0;
  const mpc::ModelInfo& info = scenario.model->info();
  std::printf("hps compare: %s (%s)\n\n", info.name.c_str(), args.scenario.c_str());
  std::printf("  %-12s %9s %8s %12s %12s %10s\n", "method", "samples", "failed", "wall [s]", "CPU [s]", "speed-up");
  std::printf("  %-12s %9lld %8lld %12.2f %12.2f %9.1fx\n", "gPC", static_cast<long long>(gs.samples),
              static_cast<long long>(gs.failed_samples), gs.wall_seconds, gs.cpu_seconds, speedup);
  std::printf("  %-12s %9lld %8lld %12.2f %12.2f %9.1fx\n\n", "Monte Carlo", static_cast<long long>(ms.samples),
              static_cast<long long>(ms.failed_samples), ms.wall_seconds, ms.cpu_seconds, 1.0);
  std::printf("  largest gPC - MC difference over time, beside the MC standard error at that instant:\n");
  std::printf("  %-8s %12s %8s %12s %12s   %12s %8s %12s %12s\n", "quantity", "|d mean|", "at t", "MC s.e.",
              "gPC est.", "|d var|", "at t", "MC s.e.", "gPC est.");
  for (const auto& gap : gaps) {
    std::printf("  %-8s %12.3e %8.4g %12.3e %12.3e   %12.3e %8.4g %12.3e %12.3e\n", gap.quantity.c_str(),
                gap.max_mean_gap, gap.mean_gap_time, gap.mean_standard_error, gap.estimated_mean_error,
                gap.max_variance_gap, gap.variance_gap_time, gap.variance_standard_error, gap.estimated_variance_error);
  }
  std::printf("\n  gPC error estimate against the Monte Carlo, |gPC - MC| <= estimate + 3 s.e. at every instant?\n");
  std::printf("  (worst (|gap| - 3 s.e.) / estimate over time; <= 1 is covered)\n");
  for (const auto& gap : gaps) {
    std::printf("  %-8s mean %s (%.2f at t = %g)   variance %s (%.2f at t = %g)\n", gap.quantity.c_str(),
                gap.mean_uncovered_instants == 0 ? "covered" : ("NOT covered at " + std::to_string(gap.mean_uncovered_instants) + " instants").c_str(),
                gap.mean_coverage, gap.mean_coverage_time,
                gap.variance_uncovered_instants == 0 ? "covered" : ("NOT covered at " + std::to_string(gap.variance_uncovered_instants) + " instants").c_str(),
                gap.variance_coverage, gap.variance_coverage_time);
  }
  std::printf("\n  actuator sizing from the gPC surrogate (%lld samples): P(max_t |u| <= size) = %g\n",
              static_cast<long long>(surrogate.samples), surrogate.sizing_probability);
  for (int q = info.nx(); q < g.quantity_count(); ++q) {
    std::printf("    %-6s size %10.5g %-9s (bound %g); P(touches a bound at some instant) = %.4f\n",
                g.quantities[q].c_str(), surrogate.peak_size(q), info.input_units[q - info.nx()].c_str(),
                std::max(std::abs(surrogate.lower_bound(q)), std::abs(surrogate.upper_bound(q))), surrogate.p_touch_any(q));
  }

  nlohmann::json j;
  j["scenario"] = args.scenario;
  const auto run_json = [](const uq::RunSummary& s) {
    return nlohmann::json{{"samples", s.samples},        {"failed_samples", s.failed_samples},
                          {"wall_seconds", s.wall_seconds}, {"cpu_seconds", s.cpu_seconds},
                          {"threads", s.threads},        {"mean_sqp_iterations", s.mean_sqp_iterations},
                          {"moments_valid", s.moments_valid}};
  };
  j["gpc"] = run_json(gs);
  j["gpc"]["grid"] = uq::grid_name(gpc.gpc.grid);
  j["gpc"]["order"] = gpc.gpc.order;
  j["mc"] = run_json(ms);
  j["mc"]["seed"] = mc.mc.seed;
  j["speedup"] = speedup;
  for (const auto& gap : gaps) {
    j["quantities"][gap.quantity] = {{"max_mean_diff", gap.max_mean_gap},
                                     {"max_mean_diff_time", gap.mean_gap_time},
                                     {"mc_mean_standard_error_there", number_or_null(gap.mean_standard_error)},
                                     {"max_mean_diff_in_standard_errors", number_or_null(gap.max_mean_z)},
                                     {"max_mean_diff_in_standard_errors_time", gap.mean_z_time},
                                     {"max_var_diff", gap.max_variance_gap},
                                     {"max_var_diff_time", gap.variance_gap_time},
                                     {"mc_var_standard_error_there", number_or_null(gap.variance_standard_error)},
                                     {"max_var_diff_in_standard_errors", number_or_null(gap.max_variance_z)},
                                     {"max_var_diff_in_standard_errors_time", gap.variance_z_time},
                                     {"reference_max_std", gap.reference_max_std},
                                     {"gpc_estimated_mean_error_there", number_or_null(gap.estimated_mean_error)},
                                     {"gpc_estimated_var_error_there", number_or_null(gap.estimated_variance_error)},
                                     {"mean_coverage", number_or_null(gap.mean_coverage)},
                                     {"mean_coverage_time", gap.mean_coverage_time},
                                     {"mean_uncovered_instants", gap.mean_uncovered_instants},
                                     {"var_coverage", number_or_null(gap.variance_coverage)},
                                     {"var_coverage_time", gap.variance_coverage_time},
                                     {"var_uncovered_instants", gap.variance_uncovered_instants}};
  }
  for (int q = 0; q < g.quantity_count(); ++q) {
    j["sizing"][g.quantities[q]] = {{"probability", surrogate.sizing_probability},
                                    {"peak_abs", number_or_null(surrogate.peak_size(q))},
                                    {"p_touch_any", number_or_null(surrogate.p_touch_any(q))}};
  }
  // Both studies' settings as they ran: gPC's, with the Monte Carlo study's
  // own (--mc-samples); each subfolder's summary.json echoes its study.
  uq::RunOptions both = gpc;
  both.mc = mc.mc;
  j["settings"] = io::scenario_json(scenario, uq::resolve_algorithm(both, scenario.dimension()));
  write_text(published.file("compare.json"), j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
  published.publish();
  std::printf("\n  wrote %s/compare.json, %s/ and %s/\n", folder.c_str(), gpc_folder.c_str(), mc_folder.c_str());
  if (args.plot) run_plot_script(folder);
  return gs.failed_samples > 0 ? kStudyIncomplete : kSuccess;
}

}  // namespace

void add_compare_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto args = std::make_shared<CompareArguments>();
  CLI::App* cmd = app.add_subcommand("compare", "Run gPC and Monte Carlo on one scenario and compare (paper Tables 3-4)");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML)")->required();
  cmd->add_option("--mc-samples", args->mc_samples, "Monte Carlo samples (default: the scenario's)")
      ->check(an_integer<long long>());
  cmd->add_option("--out", args->out, "Output folder (default out/<scenario>/compare)");
  cmd->add_flag("--plot", args->plot, "Write the figures (tools/plot.py, matplotlib)");
  args->study.add_to(*cmd, false);
  cmd->callback([args, &registry, &exit_code] { exit_code = compare(*args, registry); });
}

}  // namespace hps::cli
