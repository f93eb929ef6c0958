#include "hps/uq/methods/sobol_mc.hpp"

#include <cstdint>
#include <vector>

#include "hps/chaos/pick_freeze_sobol.hpp"
#include "hps/log.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/methods/batch_study.hpp"
#include "hps/uq/methods/sparse_fit.hpp"
#include "hps/uq/reduce/mc_reducer.hpp"
#include "hps/uq/reduce/streaming_moments.hpp"
#include "hps/uq/study/sample_plan.hpp"
#include "hps/uq/study/validate_run_options.hpp"

namespace hps::uq {

Result run_sobol_mc(const Scenario& scenario, const RunOptions& options, RunSummary* summary) {
  require_valid_study(scenario, options);
  if (options.method != Method::MonteCarlo || !options.mc.sobol) {
    throw InvalidSetting("study.mc.sobol", "expected Monte Carlo Sobol indices");
  }
  const int dim = scenario.dimension();
  if (dim < 1) throw InvalidSetting("parameters", "Sobol indices need at least one uncertain parameter");
  const auto log = engine_log();
  const int threads = thread_count(options);
  const Eigen::Index n = options.mc.samples;
  RunSummary s;
  s.method = Method::MonteCarlo;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads;
  log->info("study: Monte Carlo Sobol indices, {} rows of the pick-freeze design ({} closed loops) on {} threads, "
            "solver {}, model {}",
            n, n * (dim + 2), threads, s.solver, scenario.model->info().name);

  // A: samples 0..n-1 of the seeded random plan (a plain study's), B: n..2n-1.
  McOptions draws = options.mc;
  draws.samples = 2 * n;
  const SamplePlan plan = SamplePlan::monte_carlo(scenario, draws);
  const std::vector<chaos::Germ> germs = scenario.germs();
  Eigen::MatrixXd a(dim, n), b(dim, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::VectorXd ua = plan.sample(j).xi, ub = plan.sample(n + j).xi;
    for (int i = 0; i < dim; ++i) {
      a(i, j) = chaos::germ_from_unit(germs[static_cast<std::size_t>(i)], ua(i));
      b(i, j) = chaos::germ_from_unit(germs[static_cast<std::size_t>(i)], ub(i));
    }
  }
  // The design's columns: A, B, then A_B^i (A with row i from B) for each i.
  Eigen::MatrixXd x(dim, n * (dim + 2));
  x.leftCols(n) = a;
  x.middleCols(n, n) = b;
  for (int i = 0; i < dim; ++i) {
    Eigen::MatrixXd abi = a;
    abi.row(i) = b.row(i);
    x.middleCols(n * (2 + i), n) = abi;
  }
  BatchStudy study(scenario, options, threads);
  const Eigen::MatrixXd values =
      study.run(x, Eigen::VectorXd::Constant(x.cols(), 1.0 / static_cast<double>(x.cols())), x.cols());
  study.probe_noise(s);

  std::vector<Eigen::Index> rows;
  for (Eigen::Index j = 0; j < n; ++j) {
    bool whole = true;
    for (int block = 0; block < dim + 2 && whole; ++block) {
      const Eigen::Index c = n * block + j;
      whole = !study.runs()[static_cast<std::size_t>(c)].failed && values.col(c).allFinite();
    }
    if (whole) rows.push_back(j);
  }
  const auto kept = static_cast<Eigen::Index>(rows.size());
  const auto pick = [&](int block) {
    Eigen::MatrixXd m(values.rows(), kept);
    for (Eigen::Index r = 0; r < kept; ++r) m.col(r) = values.col(n * block + rows[static_cast<std::size_t>(r)]);
    return m;
  };
  Result result = study.result_frame();
  result.method = Method::MonteCarlo;
  const int quantities = study.quantities(), instants = study.instants();
  StreamingMoments moments(quantities, instants);
  for (int block = 0; block < 2; ++block) {
    for (const Eigen::Index j : rows) moments.add(study.reshape(values.col(n * block + j)));
  }
  set_monte_carlo_moments(moments, result);

  if (kept >= 2) {
    std::vector<Eigen::MatrixXd> f_ab;
    for (int i = 0; i < dim; ++i) f_ab.push_back(pick(2 + i));
    chaos::PickFreezeOptions o;
    o.bootstrap_resamples = options.mc.sobol_bootstrap;
    o.confidence = options.mc.sobol_confidence;
    o.seed = options.mc.seed;
    o.parallel_for = parallel_for_on_threads(threads);
    const chaos::PickFreezeSobol sobol = chaos::pick_freeze_sobol(pick(0), pick(1), f_ab, o);
    for (int i = 0; i < dim; ++i) {
      result.first_order_sobol.push_back(study.reshape(sobol.first.col(i)));
      result.total_sobol.push_back(study.reshape(sobol.total.col(i)));
      result.first_order_sobol_low.push_back(study.reshape(sobol.first_low.col(i)));
      result.first_order_sobol_high.push_back(study.reshape(sobol.first_high.col(i)));
      result.total_sobol_low.push_back(study.reshape(sobol.total_low.col(i)));
      result.total_sobol_high.push_back(study.reshape(sobol.total_high.col(i)));
    }
  } else {
    log->warn("Sobol indices: only {} of {} rows of the design succeeded; no indices", kept, n);
  }
  if (kept < n) log->warn("Sobol indices: {} of {} rows left out (a closed loop failed)", n - kept, n);
  study.reduce(result, s);
  s.sobol_rows = n;
  s.sobol_rows_used = kept;
  s.sobol_bootstrap = options.mc.sobol_bootstrap;
  s.sobol_confidence = options.mc.sobol_confidence;
  // A failed row is left out of the estimates, not a hole in them.
  result.first_invalid_instant = -1;
  s.moments_valid = result.mean.allFinite();
  if (!options.keep_samples) result.samples.clear();
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
