#include "tools/hps/run_arguments.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hps/invalid_setting.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/named_options.hpp"
#include "tools/hps/option_checks.hpp"
#include "tools/hps/study_files.hpp"

namespace hps::cli {

void StudyArguments::add_to(CLI::App& command, bool with_method_options) {
  using uq::GridKind, uq::Method, uq::Sampling;
  // The command line checks that a value is an integer or a number; its
  // range is the engine's (uq::validate), whose message names the option
  // (validate_study).
  command.add_option("--order", order, "gPC expansion order (default: the scenario's)")->check(an_integer<int>());
  command.add_option("--grid", grid, "gPC grid: tensor or smolyak")
      ->transform(named(uq::parse_grid, uq::grid_name, {GridKind::Tensor, GridKind::Smolyak}));
  command.add_option("--points", points, "gPC tensor grid points per parameter (one value, or one per parameter)")
      ->check(an_integer<int>());
  command.add_option("--level", level, "gPC Smolyak level")->check(an_integer<int>());
  command.add_option("--tolerance", tolerance,
                     "gPC: refine a dimension-adaptive sparse grid (Leja points) until every estimated mean and "
                     "variance error is below TOL x the quantity's largest std / variance (replaces the grid)")
      ->check(a_number());
  command.add_option("--max-runs", max_runs,
                     "gPC: at most this many closed loops (--tolerance: the budget, default 200; --regression: the "
                     "runs); alone, hps chooses the algorithm within it")
      ->check(an_integer<long long>());
  command.add_flag("--regression", regression,
                   "gPC: sparse regression (least squares on terms chosen by the corrected leave-one-out error) on "
                   "--max-runs closed loops at a --design (replaces the grid)");
  command.add_option("--algorithm", algorithm, "gPC algorithm: grid, adaptive, kinks, regression or auto")
      ->transform(named(uq::parse_algorithm, uq::algorithm_name,
                        {uq::GpcAlgorithm::Grid, uq::GpcAlgorithm::Adaptive, uq::GpcAlgorithm::KinkSplit,
                         uq::GpcAlgorithm::Regression, uq::GpcAlgorithm::Automatic}));
  command.add_option("--design", design, "gPC with --regression: the closed loops' design, random, lhs or sobol")
      ->transform(named(uq::parse_sampling, uq::sampling_name,
                        {Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol}));
  command.add_option("--max-degree", max_degree, "sparse expansions: the largest total degree of the candidates")
      ->check(an_integer<int>());
  command.add_flag("--kinks", kinks,
                   "gPC: split the (normal) germ where an input bound switches at a theta-dependent step, found by a "
                   "pilot grid (replaces the grid; docs/gpc-error-and-kinks.md)");
  command.add_option("--points-along", points_along, "gPC with --kinks: Gauss points along the kinks, over all slabs")
      ->check(an_integer<int>());
  command.add_option("--points-across", points_across, "gPC with --kinks: Gauss-Hermite points across, per direction")
      ->check(an_integer<int>());
  if (with_method_options) {
    command.add_option("--method", method, "gpc or mc (default: the scenario's)")
        ->transform(named(uq::parse_method, uq::method_name, {Method::Gpc, Method::MonteCarlo}));
    command.add_option("--samples", samples, "Monte Carlo samples")->check(an_integer<long long>());
    command.add_flag("--control-variate", control_variate,
                     "Monte Carlo: a sparse polynomial chaos of the samples as control variate (unbiased, smaller "
                     "standard errors)");
    command.add_flag("--sobol", sobol,
                     "Monte Carlo: Sobol indices with bootstrap intervals by the pick-freeze design, samples x "
                     "(parameters + 2) closed loops (docs/many-parameters.md)");
    command.add_option("--bootstrap", bootstrap, "Monte Carlo with --sobol: bootstrap resamples of the intervals")
        ->check(an_integer<int>());
  }
  command.add_option("--seed", seed, "Monte Carlo seed")->check(integer_in<std::uint64_t>(0));
  command.add_option("--sampling", sampling, "Monte Carlo sampling: random, lhs or sobol")
      ->transform(named(uq::parse_sampling, uq::sampling_name,
                       {Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol}));
  command.add_option("--threads", threads, "Worker threads (default: all cores)")->check(an_integer<int>());
  add_solver_option(command, solver);
  command.add_flag("!--no-progress", progress, "No progress reports on stderr");
}

uq::RunOptions StudyArguments::apply(const uq::Scenario& scenario) const {
  uq::RunOptions o = scenario.study;
  if (method) o.method = *method;
  if (order) o.gpc.order = *order;
  if (grid) o.gpc.grid = *grid;
  if (!points.empty()) o.gpc.points = points;
  if (level) o.gpc.level = *level;
  if (tolerance) o.gpc.tolerance = *tolerance;
  if (max_runs) o.gpc.max_runs = *max_runs;
  if (design) o.gpc.design = *design;
  if (max_degree) o.gpc.max_degree = *max_degree;
  if (control_variate) o.mc.control_variate = true;
  if (sobol) o.mc.sobol = true;
  if (bootstrap) o.mc.sobol_bootstrap = *bootstrap;
  // The algorithm, chosen here once: named, or implied by its own option, or
  // left to hps when only a budget is given.
  const bool grid_given = grid || !points.empty() || level || order;
  if (algorithm) {
    o.gpc.algorithm = *algorithm;
  } else if (kinks) {
    o.gpc.algorithm = uq::GpcAlgorithm::KinkSplit;
  } else if (regression) {
    o.gpc.algorithm = uq::GpcAlgorithm::Regression;
  } else if (tolerance) {
    o.gpc.algorithm = *tolerance > 0 ? uq::GpcAlgorithm::Adaptive : uq::GpcAlgorithm::Grid;
  } else if (max_runs && !grid_given) {
    o.gpc.algorithm = uq::GpcAlgorithm::Automatic;
  } else if (grid_given) {
    o.gpc.algorithm = uq::GpcAlgorithm::Grid;
  }
  if (points_along) o.gpc.points_along = *points_along;
  if (points_across) o.gpc.points_across = *points_across;
  if (samples) o.mc.samples = *samples;
  if (seed) o.mc.seed = *seed;
  if (sampling) o.mc.sampling = *sampling;
  if (threads) o.threads = *threads;
  return o;
}

std::vector<SettingProblem> StudyArguments::unused_by(const uq::RunOptions& options, int dimension,
                                                      const OptionNames& names) const {
  std::vector<SettingProblem> unused;
  const auto refuse = [&](bool given, const std::string& key, const std::string& why) {
    if (given) unused.push_back({key, why});
  };
  if (options.method == uq::Method::MonteCarlo) {
    const std::string gpc = "a gPC setting, which a Monte Carlo study does not use";
    refuse(order.has_value(), "study.gpc.order", gpc);
    refuse(grid.has_value(), "study.gpc.grid", gpc);
    refuse(!points.empty(), "study.gpc.points", gpc);
    refuse(level.has_value(), "study.gpc.level", gpc);
    refuse(tolerance.has_value(), "study.gpc.tolerance", gpc);
    refuse(max_runs.has_value(), "study.gpc.max_runs", gpc);
    refuse(algorithm.has_value(), "study.gpc.algorithm", gpc);
    refuse(kinks, "study.gpc.algorithm = kinks", gpc);
    refuse(regression, "study.gpc.algorithm = regression", gpc);
    refuse(points_along.has_value(), "study.gpc.points_along", gpc);
    refuse(points_across.has_value(), "study.gpc.points_across", gpc);
    // The stratified control variate's strata are designs of study.gpc.design,
    // and every control variate is a sparse expansion of study.gpc.max_degree.
    refuse(design.has_value() && !uq::resolve_algorithm(options, dimension).mc.stratified, "study.gpc.design",
           "used by Monte Carlo only with a stratified control variate (" +
               option_and_key("study.mc.control_variate", names) + ", 3 or more parameters)");
    refuse(max_degree.has_value() && !options.mc.control_variate, "study.gpc.max_degree",
           "used by Monte Carlo only with " + option_and_key("study.mc.control_variate", names));
    refuse(bootstrap.has_value() && !options.mc.sobol, "study.mc.sobol_bootstrap",
           "used only with " + option_and_key("study.mc.sobol", names));
  } else {
    // What each algorithm reads; with one or two parameters the split at
    // kinks is a grid across the kink, with more a regression per slab.
    using uq::GpcAlgorithm;
    const GpcAlgorithm a = options.gpc.algorithm;
    const bool kink_grid = a == GpcAlgorithm::KinkSplit && dimension < uq::kKinkRegressionDimension;
    const bool fitted = a == GpcAlgorithm::Regression || a == GpcAlgorithm::Automatic ||
                        (a == GpcAlgorithm::KinkSplit && !kink_grid);
    const std::string other = std::string("not used by this study's gPC algorithm, ") + uq::algorithm_name(a) +
                              (a != GpcAlgorithm::KinkSplit ? ""
                               : kink_grid            ? " (a grid across the kink)"
                                                      : " (a sparse regression per slab)");
    refuse(kinks && a != GpcAlgorithm::KinkSplit, "study.gpc.algorithm = kinks", other);
    refuse(regression && a != GpcAlgorithm::Regression, "study.gpc.algorithm = regression", other);
    refuse(tolerance.has_value() && a != (*tolerance > 0.0 ? GpcAlgorithm::Adaptive : GpcAlgorithm::Grid),
           "study.gpc.tolerance", other);
    refuse(max_runs.has_value() && !fitted && a != GpcAlgorithm::Adaptive, "study.gpc.max_runs", other);
    refuse(!points.empty() && a != GpcAlgorithm::Grid, "study.gpc.points", other);
    refuse(level.has_value() && a != GpcAlgorithm::Grid, "study.gpc.level", other);
    refuse(grid.has_value() && a != GpcAlgorithm::Grid, "study.gpc.grid", other);
    refuse(order.has_value() && a != GpcAlgorithm::Grid && !kink_grid, "study.gpc.order", other);
    refuse(points_along.has_value() && !kink_grid, "study.gpc.points_along", other);
    refuse(points_across.has_value() && !kink_grid, "study.gpc.points_across", other);
    refuse(design.has_value() && !fitted, "study.gpc.design", other);
    refuse(max_degree.has_value() && !fitted, "study.gpc.max_degree", other);
    const std::string mc = "a Monte Carlo setting, which a gPC study does not use";
    refuse(samples.has_value(), "study.mc.samples", mc);
    refuse(control_variate, "study.mc.control_variate", mc);
    refuse(sobol, "study.mc.sobol", mc);
    refuse(bootstrap.has_value(), "study.mc.sobol_bootstrap", mc);
    refuse(sampling.has_value(), "study.mc.sampling", mc);
  }
  return unused;
}

void add_format_option(CLI::App& command, OutputFormat& format) {
  command.add_option("--format", format, "Tables as csv files, or netcdf: one NetCDF-4 file result.nc")
      ->transform(CLI::CheckedTransformer(std::map<std::string, OutputFormat>{{"csv", OutputFormat::Csv},
                                                                               {"netcdf", OutputFormat::NetCdf}}))
      ->default_str("csv");
}

void RunArguments::add_to(CLI::App& cmd) {
  cmd.add_option("--out", out, "Output folder (default out/<scenario>/<method>)");
  cmd.add_flag("--dump-samples", dump_samples, "Also write every sample's trajectory (samples.csv)");
  cmd.add_option("--surrogate-samples", surrogate_samples,
                 "gPC: samples of the surrogate for quantiles, bound risk and sizing (0: none)")
      ->check(integer_in(0LL))
      ->capture_default_str();
  add_format_option(cmd, format);
  cmd.add_option("--shard", shard,
                 "Run share i of K of the study's blocks (0 <= i < K) and write shard.hpsstate for `hps merge`");
  cmd.add_flag("--resume", resume, "Continue the study from the checkpoint in the output folder");
  cmd.add_option("--checkpoint-seconds", checkpoint_seconds,
                 "Write the reduced state to the output folder at most this often (0: after every block)")
      ->check(a_number())
      ->capture_default_str();
  cmd.add_option("--block-samples", block_samples,
                 "Samples per reduction block (part of the study: changes the last bits of MC moments)")
      ->check(an_integer<long long>())
      ->capture_default_str();
  cmd.add_option("--kill-after-checkpoint", kill_after_checkpoint)->group("");  // tests only
  cmd.add_option("--interrupt-after-checkpoint", interrupt_after_checkpoint)->group("");  // tests only
  study.add_to(cmd, true);
}

uq::RunOptions study_options(const RunArguments& args, uq::Scenario& scenario, const OptionNames& names) {
  apply_solver(scenario, args.study.solver);
  uq::RunOptions options = args.study.apply(scenario);
  options.keep_samples = args.dump_samples;
  options.block_samples = args.block_samples;
  if (!args.shard.empty()) options.shard = parse_shard(args.shard);
  options.checkpoint.seconds = args.checkpoint_seconds;  // checked with the rest; the path is set where it is known
  validate_study(scenario, options, names, args.study.unused_by(options, scenario.dimension(), names));
  if (options.method == uq::Method::Gpc) check_surrogate_samples(scenario, options, args.surrogate_samples);
  options.identity = scenario_identity(scenario);
  return options;
}

RunArguments parse_named_run_arguments(const std::vector<std::pair<std::string, std::string>>& named) {
  RunArguments args;
  CLI::App app("hps run's options by name");
  args.add_to(app);
  parse_named_options(app, named);
  args.checkpoint_seconds_given = app.count("--checkpoint-seconds") > 0;
  return args;
}

}  // namespace hps::cli
