#include "hps/uq/methods/kink_regression.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hps/chaos/sampled_moments.hpp"
#include "hps/log.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/methods/batch_study.hpp"
#include "hps/uq/methods/cross_fitted_strata.hpp"
#include "hps/uq/methods/slab_split.hpp"
#include "hps/uq/methods/sparse_fit.hpp"
#include "hps/uq/methods/stratified_moments.hpp"
#include "hps/uq/study/threads_used.hpp"
#include "hps/uq/study/validate_run_options.hpp"

namespace hps::uq {

Result run_kink_regression_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  require_valid_study(scenario, options);
  const int dim = scenario.dimension();
  if (options.method != Method::Gpc || options.gpc.algorithm != GpcAlgorithm::KinkSplit ||
      dim < kKinkRegressionDimension) {
    throw InvalidSetting("study.gpc.algorithm", "expected gPC split at kinks with at least " +
                                                         std::to_string(kKinkRegressionDimension) + " parameters");
  }
  const GpcOptions& g = options.gpc;
  const auto log = engine_log();
  const int threads = thread_count(options);
  const std::vector<chaos::Germ> germs = scenario.germs();
  RunSummary s;
  s.method = Method::Gpc;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads_used(threads);
  log->info("study: gpc split at kinks by an axial pilot and a sparse regression per slab, {} closed loops, on {} "
            "threads, solver {}",
            g.max_runs, threads, s.solver);
  BatchStudy study(scenario, options, threads);
  const SlabRuns split_runs = run_slabs(scenario, options, study, g.max_runs);
  const std::vector<Slab>& slabs = split_runs.slabs;
  const std::vector<SlabDesign>& designs = split_runs.designs;
  const Eigen::MatrixXd& values = split_runs.values;
  const Eigen::Index pilot_runs = split_runs.pilot_xi.cols(), total = split_runs.xi.cols();
  study.probe_noise(s);

  // 3. A sparse expansion per slab, in its own coordinates.
  const chaos::ParallelFor parallel_for = parallel_for_on_threads(threads);
  const Eigen::Index outputs = values.rows();
  bool valid = true;
  std::vector<SlabSample> samples;
  for (std::size_t k = 0; k < slabs.size() && valid; ++k) {
    samples.push_back(slab_sample(split_runs, study.runs(), k));
    if (samples.back().values.cols() < kMinimumSlabSuccesses) {
      log->warn("split at kinks: only {} of {} closed loops of slab {} succeeded; no moments",
                samples.back().values.cols(), slabs[k].runs, k);
      valid = false;
    }
  }
  // The surrogate: one sparse expansion of every run in the original germs.
  std::vector<Eigen::Index> all;
  std::int64_t slab_successes = 0;  // the runs the moments are made of
  for (Eigen::Index c = 0; c < pilot_runs + total; ++c) {
    if (!completed_finite(study.runs()[static_cast<std::size_t>(c)])) continue;
    all.push_back(c);
    slab_successes += c >= pilot_runs;
  }
  Eigen::MatrixXd x_all(dim, static_cast<Eigen::Index>(all.size())), y_all(outputs, static_cast<Eigen::Index>(all.size()));
  for (std::size_t m = 0; m < all.size(); ++m) {
    const Eigen::Index c = all[m];
    const auto column = static_cast<Eigen::Index>(m);
    if (c < pilot_runs) {
      x_all.col(column) = split_runs.pilot_xi.col(c);
      y_all.col(column) = split_runs.pilot_values.col(c);
    } else {
      x_all.col(column) = split_runs.xi.col(c - pilot_runs);
      y_all.col(column) = values.col(c - pilot_runs);
    }
  }
  // The slabs' fits and the surrogate's side by side (each fit's numbers are
  // its own, whatever runs beside it): one after the other, the threads
  // would wait at the end of each fit for its slowest quantity.
  const std::size_t fitted = valid ? slabs.size() : 0;
  // The yardstick, the stratified control variate of the same closed loops:
  // with a switch from one surrogate of every slab's closed loops, without
  // from the one slab's.
  const bool switched = split_runs.split.found;
  std::vector<std::optional<chaos::SparseExpansionFit>> fits(fitted);
  std::optional<chaos::SparseExpansionFit> surrogate_fit;
  StratifiedMoments unbiased;
  parallel_for(static_cast<int>(fitted) + 2, [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    if (k == fitted) {
      surrogate_fit = fit_surrogate(germs, x_all, y_all, study.quantities(), g, parallel_for);
    } else if (k == fitted + 1) {
      if (switched && fitted > 0) {
        unbiased = cross_fitted_strata(slabs, samples, germs, study.quantities(), g, parallel_for);
      }
    } else if (switched) {
      fits[k] = fit_surrogate(designs[k].germs, samples[k].coordinates, samples[k].values, study.quantities(), g,
                              parallel_for);
    } else {
      SparseStudyFit fit = fit_closed_loops(designs[k].germs, samples[k].coordinates, samples[k].values,
                                            study.quantities(), g, parallel_for);
      fits[k] = std::move(fit.fit);
      unbiased = stratified_moments({1.0}, {fit.moments});
    }
  });
  std::vector<Eigen::VectorXd> slab_means, slab_variances;
  for (std::size_t k = 0; k < fitted; ++k) {
    slab_means.push_back(fits[k]->expansion.mean());
    slab_variances.push_back(fits[k]->expansion.variance());
  }

  Result result = study.result_frame();
  if (valid) {
    // The law of total variance over the slabs' expansions. Their error is
    // bounded by the distance to the unbiased stratified control variate of
    // the same closed loops plus two of its standard errors.
    const std::vector<double> masses = slab_masses(slabs);
    const MixtureMoments expansion = mixture_moments(masses, slab_means, slab_variances);
    const Eigen::VectorXd& mean = expansion.mean;
    const Eigen::VectorXd& variance = expansion.variance;
    result.mean = study.reshape(mean);
    result.variance = study.reshape(variance);
    result.mean_error = study.reshape((mean - unbiased.mean).cwiseAbs() + 2.0 * unbiased.mean_standard_error);
    result.variance_error =
        study.reshape((variance - unbiased.variance).cwiseAbs() + 2.0 * unbiased.variance_standard_error);
  } else {
    const Eigen::MatrixXd none =
        Eigen::MatrixXd::Constant(study.quantities(), study.instants(), std::numeric_limits<double>::quiet_NaN());
    result.mean = result.variance = result.mean_error = result.variance_error = none;
  }
  const chaos::SparseExpansionFit& surrogate = *surrogate_fit;
  study.set_from_expansion(
      result, surrogate.expansion,
      chaos::sampled_higher_moments(surrogate.expansion, chaos::kSampledMomentPoints, parallel_for));
  s.sparse_fits = sparse_fit_report(surrogate, result.quantities);
  result.used_samples = slab_successes;
  study.reduce(result, s);
  // A failed run is left out of its slab's fit, not a hole in the moments.
  result.first_invalid_instant = valid ? -1 : 0;
  s.moments_valid = result.mean.allFinite();

  s.kinks = slab_report(scenario, split_runs, study.runs());
  log->info("gpc split at kinks: {} cuts, {} pilot + {} closed loops in the slabs", s.kinks.cuts.size(), pilot_runs,
            total);
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
