#include "hps/uq/adaptive_gpc.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/chaos/adaptive_sparse_grid.hpp"
#include "hps/chaos/leja_interpolation.hpp"
#include "hps/log.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/invalid_setting.hpp"
#include "hps/uq/block_state.hpp"
#include "hps/uq/noise_floor.hpp"
#include "hps/uq/run_sample.hpp"
#include "hps/uq/validate_run_options.hpp"

namespace hps::uq {
namespace {

// The point set of a fixed Leja grid and the one a level lower.
chaos::AdaptiveSparseGridResult fixed_leja_grid(const chaos::LejaInterpolation& leja, const GpcOptions& g,
                                                const chaos::BatchEvaluator& evaluate) {
  const int dim = leja.dim();
  std::vector<std::vector<int>> lower;
  if (g.grid == GridKind::Tensor) {
    std::vector<int> top(static_cast<std::size_t>(dim));
    for (int i = 0; i < dim; ++i) top[static_cast<std::size_t>(i)] = (g.points.size() == 1 ? g.points[0] : g.points[static_cast<std::size_t>(i)]) - 1;
    const chaos::MultiIndexSet points = chaos::MultiIndexSet::tensor(top);
    for (int k = 0; k < points.size(); ++k) {
      bool inside = true;
      for (int i = 0; i < dim; ++i) inside = inside && (points(k, i) < top[static_cast<std::size_t>(i)] || top[static_cast<std::size_t>(i)] == 0);
      if (inside) lower.emplace_back(points.indices().row(k).begin(), points.indices().row(k).end());
    }
    if (static_cast<int>(lower.size()) == points.size()) lower.clear();
    return chaos::leja_grid(leja, points, lower, evaluate);
  }
  const chaos::MultiIndexSet points = chaos::MultiIndexSet::total_degree(dim, g.level);
  for (int k = 0; k < points.size(); ++k) {
    if (points.total_degree_of(k) < g.level) lower.emplace_back(points.indices().row(k).begin(), points.indices().row(k).end());
  }
  return chaos::leja_grid(leja, points, lower, evaluate);
}

}  // namespace

Result run_adaptive_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  scenario.validate();
  validate_run_options(options, scenario.dimension());
  if (!runs_on_leja_points(options)) {
    throw mpc::InvalidSetting("study.gpc.tolerance", "expected a gPC study on Leja points (a tolerance or rule = \"leja\")");
  }
  const auto log = engine_log();
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  const int quantities = static_cast<int>(scenario.quantity_names().size());
  const int instants = scenario.problem.steps() + 1;
  std::vector<chaos::Germ> germs;
  for (const auto& u : scenario.uncertain) germs.push_back(u.distribution.germ());
  const chaos::LejaInterpolation leja(germs);

  RunSummary s;
  s.method = Method::Gpc;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads;
  s.tolerance = options.gpc.tolerance;
  s.min_max_level = std::numeric_limits<double>::infinity();
  s.max_max_level = -std::numeric_limits<double>::infinity();
  if (options.gpc.tolerance > 0) {
    log->info("study: adaptive gpc to tolerance {}, at most {} closed loops on {} threads, solver {}, model {}",
              options.gpc.tolerance, options.gpc.max_runs, threads, s.solver, scenario.model->info().name);
  } else {
    log->info("study: gpc on a {} Leja grid on {} threads, solver {}, model {}", grid_name(options.gpc.grid), threads,
              s.solver, scenario.model->info().name);
  }

  std::vector<SampleResult> runs;  // every closed loop, in the order run
  tbb::task_arena arena(threads);
  tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> loops;
  const auto wall_start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); };
  const auto evaluate = [&](const Eigen::MatrixXd& x) {
    const auto first = static_cast<std::int64_t>(runs.size());
    std::vector<SampleResult> batch(static_cast<std::size_t>(x.cols()));
    arena.execute([&] {
      tbb::parallel_for(Eigen::Index{0}, x.cols(), [&](Eigen::Index b) {
        std::unique_ptr<mpc::ClosedLoop>& loop = loops.local();
        if (!loop) loop = std::make_unique<mpc::ClosedLoop>(scenario.model, scenario.problem, scenario.mpc);
        Sample sample;
        sample.index = first + b;
        sample.xi = x.col(b);
        sample.theta = scenario.theta_from_germ(sample.xi);
        batch[static_cast<std::size_t>(b)] = run_sample_safely(*loop, sample, quantities, instants);
      });
    });
    Eigen::MatrixXd y(quantities * instants, x.cols());
    for (Eigen::Index b = 0; b < x.cols(); ++b) {
      const Eigen::MatrixXd& v = batch[static_cast<std::size_t>(b)].values;
      y.col(b) = Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
      runs.push_back(std::move(batch[static_cast<std::size_t>(b)]));
      if (options.observer) {
        // The total is the budget while refining (the end is not known), the grid's size otherwise.
        const std::int64_t total = options.gpc.tolerance > 0 ? options.gpc.max_runs : first + x.cols();
        options.observer->on_sample({static_cast<std::int64_t>(runs.size()), total, s.failed_samples, elapsed()});
      }
    }
    return y;
  };
  chaos::AdaptiveSparseGridOptions adaptive;
  adaptive.tolerance = options.gpc.tolerance;
  adaptive.max_nodes = static_cast<int>(options.gpc.max_runs);
  // Output q + quantities·k is quantity q at instant k; a quantity is a group.
  for (int o = 0; o < quantities * instants; ++o) adaptive.output_group.push_back(o % quantities);
  const double cpu_start = process_cpu_seconds();
  const chaos::AdaptiveSparseGridResult grid = options.gpc.tolerance > 0
                                                   ? chaos::adapt_sparse_grid(leja, evaluate, adaptive)
                                                   : fixed_leja_grid(leja, options.gpc, evaluate);

  // The noise probes: the first closed loops again, by the tight reference solver.
  const int probe_count = static_cast<int>(std::min<std::int64_t>(options.noise_probes, static_cast<std::int64_t>(runs.size())));
  std::vector<Eigen::VectorXd> probe(static_cast<std::size_t>(probe_count));
  const mpc::MpcOptions reference_options = noise_reference_options(scenario.mpc);
  arena.execute([&] {
    tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> reference_loops;
    tbb::parallel_for(0, probe_count, [&](int i) {
      const SampleResult& r = runs[static_cast<std::size_t>(i)];
      if (r.failed) return;
      std::unique_ptr<mpc::ClosedLoop>& reference = reference_loops.local();
      if (!reference) reference = std::make_unique<mpc::ClosedLoop>(scenario.model, scenario.problem, reference_options);
      Sample sample;
      sample.index = r.index;
      sample.xi = r.xi;
      sample.theta = r.theta;
      const SampleResult tight = run_sample_safely(*reference, sample, quantities, instants);
      if (!tight.failed) probe[static_cast<std::size_t>(i)] = largest_difference(r.values, tight.values);
    });
  });
  s.wall_seconds = elapsed();
  s.cpu_seconds = process_cpu_seconds() - cpu_start;

  Result result;
  result.method = Method::Gpc;
  result.quantities = scenario.quantity_names();
  for (const auto& u : scenario.uncertain) result.parameters.push_back(u.name);
  result.times.resize(instants);
  for (int k = 0; k < instants; ++k) result.times(k) = scenario.problem.time_of_step(k);
  const auto reshape = [&](const Eigen::VectorXd& v) {
    return Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(v.data(), quantities, instants));
  };
  result.mean = reshape(grid.mean);
  result.variance = reshape(grid.variance);
  result.mean_error = reshape(grid.mean_error);
  result.variance_error = reshape(grid.variance_error);
  const chaos::HigherMoments higher = grid.expansion.higher_moments();
  result.skewness = reshape(higher.skewness);
  result.kurtosis = reshape(higher.kurtosis);
  const Eigen::MatrixXd first = grid.expansion.first_order_sobol(), total = grid.expansion.total_sobol();
  for (Eigen::Index d = 0; d < first.rows(); ++d) {
    result.first_order_sobol.push_back(reshape(first.row(d).transpose()));
    result.total_sobol.push_back(reshape(total.row(d).transpose()));
  }
  result.expansion = grid.expansion;
  result.used_samples = grid.set.size();

  // Every closed loop's record, with its weight in the reported quadrature
  // (0 for the runs of a failed last step, which are not in the grid).
  const Eigen::VectorXd weights = leja.quadrature_weights(grid.set);
  std::map<std::vector<double>, double> weight_of;
  for (Eigen::Index k = 0; k < grid.nodes.cols(); ++k) {
    weight_of[std::vector<double>(grid.nodes.col(k).data(), grid.nodes.col(k).data() + grid.nodes.rows())] = weights(k);
  }
  // The runs in index order, reduced as one block of a blocked study is.
  BlockState totals(Method::Gpc, quantities, instants);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SampleResult& r = runs[i];
    const auto w = weight_of.find(std::vector<double>(r.xi.data(), r.xi.data() + r.xi.size()));
    r.weight = w == weight_of.end() ? 0.0 : w->second;
    if (i < probe.size()) r.probe_difference = std::move(probe[i]);
    totals.add(r, result.times, options.keep_samples);
    if (r.failed) log->warn("sample {} failed at t = {}: {}", r.index, totals.failures.back().time, r.failure);
  }
  totals.write_totals(s);
  result.failures = totals.failures;
  for (SampleRecord& record : totals.records) {
    if (!options.keep_samples) record.values = Eigen::MatrixXd();
    result.samples.push_back(std::move(record));
  }
  s.samples = totals.samples;
  if (options.observer) options.observer->on_finish({s.samples, s.samples, s.failed_samples, elapsed()});

  apply_noise_floor(noise_floor(scenario, totals.probe_difference, totals.probes), result, s);
  s.moments_valid = result.mean.allFinite();
  if (grid.stop != chaos::AdaptiveStop::Fixed) s.refinement_stop = chaos::adaptive_stop_name(grid.stop);
  for (const chaos::AdaptiveStep& step : grid.history) {
    s.refinement.push_back({step.refined, step.nodes, step.mean_estimate, step.variance_estimate});
  }
  log->info("adaptive gpc stopped by {} after {} closed loops ({} in the grid)", s.refinement_stop, s.samples,
            grid.set.size());
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
