#include "tools/hps/run_arguments.hpp"

#include "tools/hps/cli_common.hpp"
#include "tools/hps/option_checks.hpp"

namespace hps::cli {

void StudyArguments::add_to(CLI::App& command, bool with_method_options) {
  using uq::GridKind, uq::Method, uq::Sampling;
  // The ranges are validate_run_options' (study.gpc.order, study.gpc.level),
  // so a bad value is named by its option rather than its scenario key.
  command.add_option("--order", order, "gPC expansion order (default: the scenario's)")->check(integer_in(0, 60));
  command.add_option("--grid", grid, "gPC grid: tensor or smolyak")
      ->transform(named(uq::parse_grid, uq::grid_name, {GridKind::Tensor, GridKind::Smolyak}));
  command.add_option("--points", points, "gPC tensor grid points per parameter (one value, or one per parameter)")
      ->check(integer_in(1));
  command.add_option("--level", level, "gPC Smolyak level")->check(integer_in(0, 20));
  command.add_option("--tolerance", tolerance,
                     "gPC: refine a dimension-adaptive sparse grid (Leja points) until every estimated mean and "
                     "variance error is below TOL x the quantity's largest std / variance (replaces the grid)")
      ->check(tolerance_in_unit_interval());
  command.add_option("--max-runs", max_runs, "gPC with --tolerance: at most this many closed loops (default 200)")
      ->check(integer_in(1LL, 100000LL));
  command.add_flag("--kinks", kinks,
                   "gPC: split the (normal) germ where an input bound switches at a theta-dependent step, found by a "
                   "pilot grid (replaces the grid; docs/gpc-error-and-kinks.md)");
  command.add_option("--points-along", points_along, "gPC with --kinks: Gauss points along the kinks, over all slabs")
      ->check(integer_in(1, 200));
  command.add_option("--points-across", points_across, "gPC with --kinks: Gauss-Hermite points across, per direction")
      ->check(integer_in(1, 30));
  if (with_method_options) {
    command.add_option("--method", method, "gpc or mc (default: the scenario's)")
        ->transform(named(uq::parse_method, uq::method_name, {Method::Gpc, Method::MonteCarlo}));
    command.add_option("--samples", samples, "Monte Carlo samples")->check(integer_in(1LL));
  }
  command.add_option("--seed", seed, "Monte Carlo seed")->check(integer_in<std::uint64_t>(0));
  command.add_option("--sampling", sampling, "Monte Carlo sampling: random, lhs or sobol")
      ->transform(named(uq::parse_sampling, uq::sampling_name,
                       {Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol}));
  command.add_option("--threads", threads, "Worker threads (default: all cores)")->check(integer_in(0));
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
  if (kinks) o.gpc.kinks = true;
  if (points_along) o.gpc.points_along = *points_along;
  if (points_across) o.gpc.points_across = *points_across;
  if (samples) o.mc.samples = *samples;
  if (seed) o.mc.seed = *seed;
  if (sampling) o.mc.sampling = *sampling;
  if (threads) o.threads = *threads;
  return o;
}

}  // namespace hps::cli
