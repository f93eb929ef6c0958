#include "hps/uq/methods/kink_gpc.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "hps/chaos/element_grid.hpp"
#include "hps/chaos/projection.hpp"
#include "hps/chaos/multi_index_set.hpp"
#include "hps/log.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/methods/batch_study.hpp"
#include "hps/uq/methods/kink_detection.hpp"
#include "hps/uq/study/threads_used.hpp"
#include "hps/uq/study/validate_run_options.hpp"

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

Eigen::MatrixXd pilot_grid(const GpcOptions& options, int dim) {
  if (options.pilot == PilotKind::Gauss) {
    const auto d = static_cast<std::size_t>(dim);
    return chaos::tensor_grid(std::vector<chaos::Germ>(d, chaos::Germ::hermite()),
                              std::vector<int>(d, options.pilot_points))
        .nodes;
  }
  const Eigen::Index corners = Eigen::Index{1} << dim;
  Eigen::MatrixXd nodes(dim, corners + (dim == 1 ? 1 : 0));
  for (Eigen::Index c = 0; c < corners; ++c) {
    for (int i = 0; i < dim; ++i) nodes(i, c) = ((c >> i) & 1) ? std::sqrt(2.0) : -std::sqrt(2.0);
  }
  if (dim == 1) nodes(0, corners) = 0.0;
  return nodes;
}

Result run_kink_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  require_valid_study(scenario, options);
  const GpcOptions& g = options.gpc;
  for (const auto& u : scenario.uncertain) {
    if (u.distribution.germ().family != chaos::GermFamily::Hermite) {
      throw InvalidSetting("study.gpc.algorithm", "expected normal germs only (parameter '" + u.name +
                                                       "' has a " + u.distribution.germ().name() +
                                                       " germ): the split rotates the germ, which keeps N(0, I) only");
    }
  }
  const auto log = engine_log();
  const int threads = thread_count(options);
  const int dim = scenario.dimension();
  const int states = static_cast<int>(scenario.problem.state_lower.size());

  RunSummary s;
  s.method = Method::Gpc;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads_used(threads);
  log->info("study: gpc split at kinks, pilot {}, {} along, {} across, on {} threads, solver {}",
            g.pilot == PilotKind::Gauss ? std::to_string(g.pilot_points) + " Gauss points per parameter" : "corners",
            g.points_along, g.points_across, threads, s.solver);

  BatchStudy study(scenario, options, threads);
  std::int64_t planned = 0;  // closed loops, as the progress is told

  // 1. The pilot (weights 0: it does not enter the moments).
  const Eigen::MatrixXd pilot = pilot_grid(g, dim);
  planned = pilot.cols();
  study.run(pilot, Eigen::VectorXd::Zero(pilot.cols()), planned);
  // 2. The kinks the pilot shows.
  const KinkSplit split = detect_kinks(study.runs(), states, scenario.problem.input_lower, scenario.problem.input_upper,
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
  const Eigen::MatrixXd values = study.run(grid.grid.nodes, grid.grid.weights, planned);

  study.probe_noise(s);

  Result result = study.result_frame();
  const auto reshape = [&](const Eigen::VectorXd& v) { return study.reshape(v); };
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
  study.set_from_expansion(result, expansion);
  result.used_samples = grid.grid.size();

  study.reduce(result, s);

  describe_split(split, scenario.model->info(), s.kinks);
  s.kinks.cuts = cuts;
  s.kinks.points_along = along;
  s.kinks.points_across = g.points_across;
  s.kinks.pilot_runs = pilot.cols();
  log->info("gpc split at kinks: {} cuts, {} pilot + {} grid closed loops", cuts.size(), pilot.cols(), grid.grid.size());
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
