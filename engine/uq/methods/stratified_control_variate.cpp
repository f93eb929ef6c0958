#include "hps/uq/methods/stratified_control_variate.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hps/invalid_setting.hpp"
#include "hps/log.hpp"
#include "hps/uq/methods/batch_study.hpp"
#include "hps/uq/methods/control_variate_mc.hpp"
#include "hps/uq/methods/cross_fitted_strata.hpp"
#include "hps/uq/methods/slab_split.hpp"
#include "hps/uq/methods/sparse_fit.hpp"
#include "hps/uq/methods/stratified_moments.hpp"
#include "hps/uq/study/threads_used.hpp"
#include "hps/uq/study/validate_run_options.hpp"

namespace hps::uq {

Result run_stratified_control_variate(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  require_valid_study(scenario, options);
  if (options.method != Method::MonteCarlo || !options.mc.control_variate || !options.mc.stratified) {
    throw InvalidSetting("study.mc.control_variate", "expected Monte Carlo with a stratified control variate");
  }
  const auto log = engine_log();
  const int threads = thread_count(options);
  RunSummary s;
  s.method = Method::MonteCarlo;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads_used(threads);
  log->info("study: Monte Carlo with a control variate stratified at a switch, {} closed loops, on {} threads, "
            "solver {}",
            options.mc.samples, threads, s.solver);
  BatchStudy study(scenario, options, threads);
  const SlabRuns runs = run_slabs(scenario, options, study, options.mc.samples);
  study.probe_noise(s);
  const Eigen::Index outputs = runs.values.rows();
  const chaos::ParallelFor parallel_for = parallel_for_on_threads(threads);

  std::vector<Eigen::MatrixXd> slab_values;
  bool valid = true;
  Eigen::Index used = 0;
  std::vector<SlabSample> samples;
  for (std::size_t k = 0; k < runs.slabs.size() && valid; ++k) {
    samples.push_back(slab_sample(runs, study.runs(), k));
    if (samples.back().values.cols() < kMinimumSlabSuccesses) {
      log->warn("stratified control variate: only {} of {} closed loops of stratum {} succeeded; no moments",
                samples.back().values.cols(), runs.slabs[k].runs, k);
      valid = false;
    }
  }
  // The control variate: with a switch, one surrogate of every stratum's
  // closed loops in the germs (in a thin stratum its own few closed loops
  // would fit a poor one), beside the fit of every run for the report;
  // without, the one stratum's own.
  StratifiedMoments strata;
  if (valid && runs.split.found) {
    const SlabColumns all = side_by_side(samples);
    std::optional<chaos::SparseExpansionFit> every_run;
    parallel_for(2, [&](int i) {
      if (i == 0) {
        strata = cross_fitted_strata(runs.slabs, samples, scenario.germs(), study.quantities(), options.gpc,
                                     parallel_for);
      } else {
        every_run = fit_surrogate(scenario.germs(), all.xi, all.values, study.quantities(), options.gpc, parallel_for);
      }
    });
    s.sparse_fits = sparse_fit_report(*every_run, scenario.quantity_names());
  } else if (valid) {
    const SparseStudyFit fit = fit_closed_loops(runs.designs.front().germs, samples.front().coordinates,
                                                samples.front().values, study.quantities(), options.gpc,
                                                parallel_for);
    strata = stratified_moments({1.0}, {fit.moments});
    s.sparse_fits = sparse_fit_report(fit.fit, scenario.quantity_names());
  }
  if (valid) {
    for (SlabSample& sample : samples) {
      used += sample.values.cols();
      slab_values.push_back(std::move(sample.values));
    }
  }

  Result result = study.result_frame();
  result.method = Method::MonteCarlo;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd none = Eigen::MatrixXd::Constant(study.quantities(), study.instants(), nan);
  result.mean = result.variance = result.skewness = result.kurtosis = none;
  result.mean_standard_error = result.variance_standard_error = result.minimum = result.maximum = none;
  // The weighted sample's central moments (each run weighs its slab's mass
  // over its runs), for the higher moments and plain Monte Carlo's errors.
  Eigen::ArrayXd m2 = Eigen::ArrayXd::Zero(outputs), m3 = m2, m4 = m2;
  if (valid) {
    const Eigen::VectorXd& mean = strata.mean;
    Eigen::ArrayXd low = Eigen::ArrayXd::Constant(outputs, std::numeric_limits<double>::infinity()), high = -low;
    for (std::size_t k = 0; k < slab_values.size(); ++k) {
      const double w = runs.slabs[k].mass;
      const Eigen::MatrixXd& y = slab_values[k];
      const double per_run = w / static_cast<double>(y.cols());
      for (Eigen::Index j = 0; j < y.cols(); ++j) {
        const Eigen::ArrayXd d = y.col(j).array() - mean.array();
        m2 += per_run * d.square();
        m3 += per_run * d.cube();
        m4 += per_run * d.square().square();
        low = low.min(y.col(j).array());
        high = high.max(y.col(j).array());
      }
    }
    result.mean = study.reshape(mean);
    result.variance = study.reshape(strata.variance);
    result.mean_standard_error = study.reshape(strata.mean_standard_error);
    result.variance_standard_error = study.reshape(strata.variance_standard_error);
    result.skewness = study.reshape((m3 / m2.pow(1.5)).matrix());
    result.kurtosis = study.reshape((m4 / m2.square()).matrix());
    result.minimum = study.reshape(low.matrix());
    result.maximum = study.reshape(high.matrix());
  }
  result.used_samples = used;
  study.reduce(result, s);
  s.method = Method::MonteCarlo;
  if (valid) {
    // Against plain Monte Carlo with as many closed loops, where the spread
    // is above the closed loops' resolution.
    const double n = static_cast<double>(used);
    std::vector<double> mean_ratio, variance_ratio;
    for (Eigen::Index o = 0; o < outputs; ++o) {
      const int q = static_cast<int>(o % study.quantities());
      const double plain_mean_se2 = m2(o) / n, plain_variance_se2 = (m4(o) - m2(o) * m2(o)) / n;
      const double floor = result.resolution.size() == study.quantities() ? result.resolution(q) : 0.0;
      const double mean_se2 = std::pow(strata.mean_standard_error(o), 2);
      const double variance_se2 = std::pow(strata.variance_standard_error(o), 2);
      if (!(std::sqrt(m2(o)) > floor) || !(mean_se2 > 0.0) || !(variance_se2 > 0.0)) continue;
      mean_ratio.push_back(plain_mean_se2 / mean_se2);
      variance_ratio.push_back(plain_variance_se2 / variance_se2);
    }
    s.mean_variance_reduction = median_variance_reduction(mean_ratio);
    s.variance_variance_reduction = median_variance_reduction(variance_ratio);
  }
  if (!options.keep_samples) result.samples.clear();
  s.moments_valid = result.mean.allFinite();

  s.kinks = slab_report(scenario, runs, study.runs());
  s.kinks.strata_for_control_variate = true;
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
