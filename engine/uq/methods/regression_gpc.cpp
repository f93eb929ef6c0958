#include "hps/uq/methods/regression_gpc.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "hps/chaos/sampled_moments.hpp"
#include "hps/log.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/methods/batch_study.hpp"
#include "hps/uq/study/sample_plan.hpp"
#include "hps/uq/methods/sparse_fit.hpp"
#include "hps/uq/study/validate_run_options.hpp"

namespace hps::uq {
namespace {

// A fit needs a few runs per term it may choose, and at least this many.
constexpr Eigen::Index kMinimumRuns = 10;

}  // namespace

Eigen::MatrixXd regression_design(const Scenario& scenario, const RunOptions& options) {
  McOptions design;
  design.samples = options.gpc.max_runs;
  design.seed = options.mc.seed;
  design.sampling = options.gpc.design;
  const SamplePlan plan = SamplePlan::monte_carlo(scenario, design);
  const int dim = scenario.dimension();
  Eigen::MatrixXd xi(dim, plan.size());
  for (std::int64_t j = 0; j < plan.size(); ++j) {
    const Eigen::VectorXd u = plan.sample(j).xi;
    for (int i = 0; i < dim; ++i) xi(i, j) = chaos::germ_from_unit(scenario.uncertain[i].distribution.germ(), u(i));
  }
  return xi;
}

Result run_regression_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  require_valid_study(scenario, options);
  if (options.method != Method::Gpc || options.gpc.algorithm != GpcAlgorithm::Regression) {
    throw InvalidSetting("study.gpc.algorithm", "expected gPC by sparse regression");
  }
  const auto log = engine_log();
  const int threads = thread_count(options);
  RunSummary s;
  s.method = Method::Gpc;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads;
  log->info("study: gpc by sparse regression on {} closed loops ({} design) on {} threads, solver {}, model {}",
            options.gpc.max_runs, sampling_name(options.gpc.design), threads, s.solver, scenario.model->info().name);

  const Eigen::MatrixXd xi = regression_design(scenario, options);
  const Eigen::Index n = xi.cols();
  BatchStudy study(scenario, options, threads);
  const Eigen::MatrixXd values = study.run(xi, Eigen::VectorXd::Constant(n, 1.0 / static_cast<double>(n)), n);
  study.probe_noise(s);

  std::vector<Eigen::Index> good;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!study.runs()[static_cast<std::size_t>(j)].failed && values.col(j).allFinite()) good.push_back(j);
  }
  Result result = study.result_frame();
  const int quantities = study.quantities();
  const std::vector<chaos::Germ> germs = scenario.germs();
  if (static_cast<Eigen::Index>(good.size()) < kMinimumRuns) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const Eigen::MatrixXd none = Eigen::MatrixXd::Constant(quantities, study.instants(), nan);
    result.mean = result.variance = result.skewness = result.kurtosis = result.mean_error = result.variance_error = none;
    result.first_invalid_instant = 0;
    log->warn("sparse regression: only {} of {} closed loops succeeded; no expansion fitted", good.size(), n);
  } else {
    Eigen::MatrixXd x(xi.rows(), static_cast<Eigen::Index>(good.size()));
    Eigen::MatrixXd y(values.rows(), static_cast<Eigen::Index>(good.size()));
    for (std::size_t m = 0; m < good.size(); ++m) {
      x.col(static_cast<Eigen::Index>(m)) = xi.col(good[m]);
      y.col(static_cast<Eigen::Index>(m)) = values.col(good[m]);
    }
    const chaos::ParallelFor parallel_for = parallel_for_on_threads(threads);
    const SparseStudyFit fit = fit_closed_loops(germs, x, y, quantities, options.gpc, parallel_for);
    const chaos::Expansion& expansion = fit.fit.expansion;
    const auto reshape = [&](const Eigen::VectorXd& v) { return study.reshape(v); };
    result.mean = reshape(expansion.mean());
    result.variance = reshape(expansion.variance());
    const chaos::ControlVariateEstimate& cv = fit.moments;
    result.mean_error = reshape((expansion.mean() - cv.mean).cwiseAbs() + 2.0 * cv.mean_standard_error);
    result.variance_error =
        reshape((expansion.variance() - cv.variance).cwiseAbs() + 2.0 * cv.variance_standard_error);
    study.set_from_expansion(result, expansion,
                             chaos::sampled_higher_moments(expansion, chaos::kSampledMomentPoints, parallel_for));
    s.sparse_fits = sparse_fit_report(fit.fit, result.quantities);
    if (static_cast<Eigen::Index>(good.size()) < n) {
      log->warn("sparse regression: fitted to the {} of {} closed loops that succeeded", good.size(), n);
    }
  }
  result.used_samples = static_cast<std::int64_t>(good.size());
  const int invalid_from = result.first_invalid_instant;
  study.reduce(result, s);
  // A failed run is left out of the fit, not a hole in it: the moments stay
  // valid at every instant.
  result.first_invalid_instant = invalid_from;
  s.moments_valid = result.mean.allFinite();
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
