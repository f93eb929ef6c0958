#include "hps/uq/methods/adaptive_gpc.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <vector>

#include "hps/chaos/adaptive_sparse_grid.hpp"
#include "hps/chaos/leja_interpolation.hpp"
#include "hps/log.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/methods/batch_study.hpp"
#include "hps/uq/study/threads_used.hpp"
#include "hps/uq/study/validate_run_options.hpp"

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
  require_valid_study(scenario, options);
  const bool refining = options.gpc.algorithm == GpcAlgorithm::Adaptive;
  if (options.method != Method::Gpc || !(refining || (options.gpc.algorithm == GpcAlgorithm::Grid &&
                                                     options.gpc.rule == RuleKind::Leja))) {
    throw InvalidSetting("study.gpc.algorithm", "expected a gPC study on Leja points (adaptive, or rule = \"leja\")");
  }
  const auto log = engine_log();
  const int threads = thread_count(options);
  const int quantities = static_cast<int>(scenario.quantity_names().size());
  const int instants = scenario.problem.steps() + 1;
  const std::vector<chaos::Germ> germs = scenario.germs();
  const chaos::LejaInterpolation leja(germs);

  RunSummary s;
  s.method = Method::Gpc;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads_used(threads);
  s.tolerance = options.gpc.tolerance;
  s.min_max_level = std::numeric_limits<double>::infinity();
  s.max_max_level = -std::numeric_limits<double>::infinity();
  if (refining) {
    log->info("study: adaptive gpc to tolerance {}, at most {} closed loops on {} threads, solver {}, model {}",
              options.gpc.tolerance, options.gpc.max_runs, threads, s.solver, scenario.model->info().name);
  } else {
    log->info("study: gpc on a {} Leja grid on {} threads, solver {}, model {}", grid_name(options.gpc.grid), threads,
              s.solver, scenario.model->info().name);
  }

  BatchStudy study(scenario, options, threads);
  const auto evaluate = [&](const Eigen::MatrixXd& x) {
    // The total is the budget while refining (the end is not known), the grid's size otherwise.
    const std::int64_t total = refining ? options.gpc.max_runs
                                                         : static_cast<std::int64_t>(study.runs().size()) + x.cols();
    // Weights 0 for now: a run's weight is known once the grid is.
    return study.run(x, Eigen::VectorXd::Zero(x.cols()), total);
  };
  chaos::AdaptiveSparseGridOptions adaptive;
  adaptive.tolerance = options.gpc.tolerance;
  adaptive.max_nodes = static_cast<int>(options.gpc.max_runs);
  // Output q + quantities·k is quantity q at instant k; a quantity is a group.
  for (int o = 0; o < quantities * instants; ++o) adaptive.output_group.push_back(o % quantities);
  const chaos::AdaptiveSparseGridResult grid = refining
                                                   ? chaos::adapt_sparse_grid(leja, evaluate, adaptive)
                                                   : fixed_leja_grid(leja, options.gpc, evaluate);

  study.probe_noise(s);

  Result result = study.result_frame();
  const auto reshape = [&](const Eigen::VectorXd& v) { return study.reshape(v); };
  result.mean = reshape(grid.mean);
  result.variance = reshape(grid.variance);
  result.mean_error = reshape(grid.mean_error);
  result.variance_error = reshape(grid.variance_error);
  study.set_from_expansion(result, grid.expansion);
  result.used_samples = grid.set.size();

  // Every closed loop's record, with its weight in the reported quadrature
  // (0 for the runs of a failed last step, which are not in the grid).
  const Eigen::VectorXd weights = leja.quadrature_weights(grid.set);
  std::map<std::vector<double>, double> weight_of;
  for (Eigen::Index k = 0; k < grid.nodes.cols(); ++k) {
    weight_of[std::vector<double>(grid.nodes.col(k).data(), grid.nodes.col(k).data() + grid.nodes.rows())] = weights(k);
  }
  for (SampleResult& r : study.runs()) {
    const auto w = weight_of.find(std::vector<double>(r.xi.data(), r.xi.data() + r.xi.size()));
    r.weight = w == weight_of.end() ? 0.0 : w->second;
  }
  study.reduce(result, s);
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
