#include "hps/uq/kink_gpc.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/chaos/element_grid.hpp"
#include "hps/chaos/expansion_projector.hpp"
#include "hps/chaos/multi_index_set.hpp"
#include "hps/log.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/invalid_setting.hpp"
#include "hps/uq/block_state.hpp"
#include "hps/uq/kink_detection.hpp"
#include "hps/uq/noise_floor.hpp"
#include "hps/uq/run_sample.hpp"
#include "hps/uq/validate_run_options.hpp"

namespace hps::uq {

std::vector<int> points_per_slab(const std::vector<double>& masses, int points_along) {
  const auto slabs = static_cast<int>(masses.size());
  std::vector<int> points(masses.size(), 2);
  int left = points_along - 2 * slabs;
  // The rest one at a time to the slab whose share √p_e / Σ√p most exceeds
  // what it has: a deterministic largest-remainder rounding.
  double root_sum = 0;
  for (const double p : masses) root_sum += std::sqrt(p);
  const int extra_total = std::max(left, 0);
  for (; left > 0; --left) {
    int best = 0;
    double best_gap = -1e300;
    for (int e = 0; e < slabs; ++e) {
      const double share = extra_total * std::sqrt(masses[static_cast<std::size_t>(e)]) / root_sum;
      const double gap = share - (points[static_cast<std::size_t>(e)] - 2);
      if (gap > best_gap) {
        best_gap = gap;
        best = e;
      }
    }
    ++points[static_cast<std::size_t>(best)];
  }
  return points;
}

Result run_kink_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  scenario.validate();
  validate_run_options(options, scenario.dimension());
  const GpcOptions& g = options.gpc;
  for (const auto& u : scenario.uncertain) {
    if (u.distribution.germ().family != chaos::GermFamily::Hermite) {
      throw mpc::InvalidSetting("study.gpc.kinks", "expected normal germs only (parameter '" + u.name +
                                                       "' has a " + u.distribution.germ().name() +
                                                       " germ): the split rotates the germ, which keeps N(0, I) only");
    }
  }
  const auto log = engine_log();
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  const int dim = scenario.dimension();
  const int quantities = static_cast<int>(scenario.quantity_names().size());
  const int instants = scenario.problem.steps() + 1;
  const int states = static_cast<int>(scenario.problem.state_lower.size());

  RunSummary s;
  s.method = Method::Gpc;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads;
  log->info("study: gpc split at kinks, pilot {} per parameter, {} along, {} across, on {} threads, solver {}",
            g.pilot_points, g.points_along, g.points_across, threads, s.solver);

  std::vector<SampleResult> runs;  // every closed loop, in the order run
  tbb::task_arena arena(threads);
  tbb::enumerable_thread_specific<std::unique_ptr<mpc::ClosedLoop>> loops;
  const auto wall_start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); };
  const double cpu_start = process_cpu_seconds();
  std::int64_t planned = 0;
  // Runs the closed loops at the columns of x (germ points), in parallel;
  // appends them to `runs` in column order and returns their values.
  const auto evaluate = [&](const Eigen::MatrixXd& x, const Eigen::VectorXd& weights) {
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
        sample.weight = weights(b);
        batch[static_cast<std::size_t>(b)] = run_sample_safely(*loop, sample, quantities, instants);
      });
    });
    Eigen::MatrixXd y(quantities * instants, x.cols());
    for (Eigen::Index b = 0; b < x.cols(); ++b) {
      const Eigen::MatrixXd& v = batch[static_cast<std::size_t>(b)].values;
      y.col(b) = Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
      runs.push_back(std::move(batch[static_cast<std::size_t>(b)]));
      if (options.observer) {
        options.observer->on_sample({static_cast<std::int64_t>(runs.size()), planned, s.failed_samples, elapsed()});
      }
    }
    return y;
  };

  // 1. The pilot (weights 0: it does not enter the moments).
  const chaos::Grid pilot = chaos::tensor_grid(std::vector<chaos::Germ>(static_cast<std::size_t>(dim), chaos::Germ::hermite()),
                                               std::vector<int>(static_cast<std::size_t>(dim), g.pilot_points));
  planned = pilot.size();
  evaluate(pilot.nodes, Eigen::VectorXd::Zero(pilot.size()));
  // 2. The kinks the pilot shows.
  const KinkSplit split = detect_kinks(runs, states, scenario.problem.input_lower, scenario.problem.input_upper,
                                       g.kink_reach);
  Eigen::VectorXd direction = Eigen::VectorXd::Unit(dim, 0);
  std::vector<double> cuts;
  if (split.found) {
    direction = split.direction;
    cuts = split.cuts;
  }
  std::vector<double> masses;
  for (std::size_t e = 0; e <= cuts.size(); ++e) {
    const double lower = e == 0 ? -std::numeric_limits<double>::infinity() : cuts[e - 1];
    const double upper = e == cuts.size() ? std::numeric_limits<double>::infinity() : cuts[e];
    masses.push_back(chaos::standard_normal_mass(lower, upper));
  }
  const std::vector<int> along = cuts.empty() ? std::vector<int>{g.points_along} : points_per_slab(masses, g.points_along);
  // 3. The multi-element grid.
  const chaos::ElementGrid grid = chaos::element_grid(direction, cuts, along, g.points_across);
  planned += grid.grid.size();
  const Eigen::MatrixXd values = evaluate(grid.grid.nodes, grid.grid.weights);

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
  // The moments are the multi-element quadrature's (computed shifted).
  const Eigen::VectorXd mean = values * grid.grid.weights;
  const Eigen::VectorXd variance = (values.colwise() - mean).array().square().matrix() * grid.grid.weights;
  const chaos::MomentErrors errors = chaos::element_moment_errors(grid, values, mean);
  const chaos::PolynomialBasis basis(std::vector<chaos::Germ>(static_cast<std::size_t>(dim), chaos::Germ::hermite()),
                                     chaos::MultiIndexSet::total_degree(dim, g.order));
  const chaos::Expansion expansion = chaos::project(basis, grid.grid, values);
  result.mean = reshape(mean);
  result.variance = reshape(variance);
  result.mean_error = reshape(errors.mean);
  result.variance_error = reshape(errors.variance);
  const chaos::HigherMoments higher = expansion.higher_moments();
  result.skewness = reshape(higher.skewness);
  result.kurtosis = reshape(higher.kurtosis);
  const Eigen::MatrixXd first = expansion.first_order_sobol(), total = expansion.total_sobol();
  for (Eigen::Index d = 0; d < first.rows(); ++d) {
    result.first_order_sobol.push_back(reshape(first.row(d).transpose()));
    result.total_sobol.push_back(reshape(total.row(d).transpose()));
  }
  result.expansion = expansion;
  result.used_samples = grid.grid.size();

  // The runs in index order, reduced as one block of a blocked study is.
  BlockState totals(Method::Gpc, quantities, instants);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SampleResult& r = runs[i];
    if (i < probe.size()) r.probe_difference = std::move(probe[i]);
    totals.add(r, result.times, options.keep_samples);
    if (r.failed) log->warn("sample {} failed at t = {}: {}", r.index, totals.failures.back().time, r.failure);
  }
  totals.write_totals(s);
  result.failures = totals.failures;
  result.first_invalid_instant = totals.first_invalid_instant;
  for (SampleRecord& record : totals.records) {
    if (!options.keep_samples) record.values = Eigen::MatrixXd();
    result.samples.push_back(std::move(record));
  }
  s.samples = totals.samples;
  if (options.observer) options.observer->on_finish({s.samples, s.samples, s.failed_samples, elapsed()});
  apply_noise_floor(noise_floor(scenario, totals.probe_difference, totals.probes), result, s);
  s.moments_valid = result.mean.allFinite();

  s.kinks.used = true;
  s.kinks.found = split.found;
  if (split.found) {
    s.kinks.input = scenario.model->info().input_names[static_cast<std::size_t>(split.input)];
    s.kinks.bound = split.upper ? "upper" : "lower";
    s.kinks.switch_step = split.offset_and_gradient(0);
    s.kinks.direction.assign(split.direction.data(), split.direction.data() + split.direction.size());
  }
  s.kinks.cuts = cuts;
  s.kinks.points_along = along;
  s.kinks.points_across = g.points_across;
  s.kinks.pilot_runs = pilot.size();
  log->info("gpc split at kinks: {} cuts, {} pilot + {} grid closed loops", cuts.size(), pilot.size(), grid.grid.size());
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
