#include "hps/uq/methods/kink_regression.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hps/chaos/sampled_moments.hpp"
#include "hps/log.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/methods/batch_study.hpp"
#include "hps/uq/methods/kink_detection.hpp"
#include "hps/uq/methods/regression_gpc.hpp"
#include "hps/uq/methods/sparse_fit.hpp"
#include "hps/uq/study/sample_plan.hpp"
#include "hps/uq/study/threads_used.hpp"
#include "hps/uq/study/validate_run_options.hpp"

namespace hps::uq {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double normal_quantile(double u) { return chaos::germ_from_unit(chaos::Germ::hermite(), u); }

// The germ value with the same probability below it as z has under N(0, 1).
double germ_from_normal(const chaos::Germ& germ, double z) {
  if (germ.family == chaos::GermFamily::Hermite) return z;
  return chaos::germ_from_unit(germ, normal_cdf(z));
}

// d × (d − 1): an orthonormal basis of the complement of the unit vector n,
// the columns 2..d of the Householder reflector that maps e_1 to ±n.
Eigen::MatrixXd complement_basis(const Eigen::VectorXd& n) {
  const Eigen::Index d = n.size();
  Eigen::VectorXd v = n;
  v(0) += n(0) >= 0 ? 1.0 : -1.0;
  const Eigen::MatrixXd h = Eigen::MatrixXd::Identity(d, d) - 2.0 * v * v.transpose() / v.squaredNorm();
  return h.rightCols(d - 1);
}

struct Slab {
  double lower = -kInfinity, upper = kInfinity;  // of n·z
  double mass = 1.0;
  Eigen::Index runs = 0;
  Eigen::Index first = 0;  // its first column among the study's runs
};

// Slabs between the cuts, dropping the outermost cut (the one whose outer
// slab is lighter) until every slab gets kMinimumSlabRuns of `runs`; then
// each gets the minimum and the rest in proportion to √mass (largest
// remainder, deterministic).
std::vector<Slab> allocate_slabs(std::vector<double> cuts, Eigen::Index runs) {
  while (!cuts.empty() && static_cast<Eigen::Index>(cuts.size() + 1) * kMinimumSlabRuns > runs) {
    const double first_mass = normal_cdf(cuts.front()), last_mass = 1.0 - normal_cdf(cuts.back());
    if (first_mass <= last_mass) {
      cuts.erase(cuts.begin());
    } else {
      cuts.pop_back();
    }
  }
  std::vector<Slab> slabs(cuts.size() + 1);
  double root_sum = 0.0;
  for (std::size_t k = 0; k < slabs.size(); ++k) {
    slabs[k].lower = k == 0 ? -kInfinity : cuts[k - 1];
    slabs[k].upper = k == cuts.size() ? kInfinity : cuts[k];
    slabs[k].mass = normal_cdf(slabs[k].upper) - normal_cdf(slabs[k].lower);
    slabs[k].runs = kMinimumSlabRuns;
    root_sum += std::sqrt(slabs[k].mass);
  }
  const Eigen::Index extra = runs - static_cast<Eigen::Index>(slabs.size()) * kMinimumSlabRuns;
  for (Eigen::Index left = extra; left > 0; --left) {
    std::size_t best = 0;
    double best_gap = -1e300;
    for (std::size_t k = 0; k < slabs.size(); ++k) {
      const double share = static_cast<double>(extra) * std::sqrt(slabs[k].mass) / root_sum;
      const double gap = share - static_cast<double>(slabs[k].runs - kMinimumSlabRuns);
      if (gap > best_gap) {
        best_gap = gap;
        best = k;
      }
    }
    ++slabs[best].runs;
  }
  return slabs;
}

// A slab's design: the germ points to run, and the coordinates its
// expansion is fitted in, with their germs.
struct SlabDesign {
  Eigen::MatrixXd xi, coordinates;
  std::vector<chaos::Germ> germs;
};

// Between cuts: u ∈ [−1, 1] along n (Legendre), ζ across (Hermite); z =
// n·along + across·ζ, mapped to the germs by `to_germs`.
template <class ToGerms>
SlabDesign slab_design(const Scenario& scenario, const RunOptions& options, const Slab& slab, std::size_t index,
                       const Eigen::VectorXd& n, const Eigen::MatrixXd& across, const ToGerms& to_germs) {
  McOptions design;
  design.samples = slab.runs;
  design.sampling = options.gpc.design;
  // A stream per slab, a function of the study's seed and the slab's place.
  design.seed = options.mc.seed ^ (0x9E3779B97F4A7C15ULL * (index + 1));
  const SamplePlan plan = SamplePlan::monte_carlo(scenario, design);
  const Eigen::Index dim = n.size();
  const double low = normal_cdf(slab.lower), high = normal_cdf(slab.upper);
  SlabDesign out{Eigen::MatrixXd(), Eigen::MatrixXd(dim, slab.runs),
                 std::vector<chaos::Germ>(static_cast<std::size_t>(dim), chaos::Germ::hermite())};
  out.germs[0] = chaos::Germ::legendre();
  Eigen::MatrixXd z(dim, slab.runs);
  for (Eigen::Index j = 0; j < slab.runs; ++j) {
    const Eigen::VectorXd u = plan.sample(j).xi;
    const double along = normal_quantile(low + u(0) * (high - low));
    Eigen::VectorXd zeta(dim - 1);
    for (Eigen::Index i = 1; i < dim; ++i) zeta(i - 1) = normal_quantile(u(i));
    out.coordinates(0, j) = 2.0 * u(0) - 1.0;
    out.coordinates.col(j).tail(dim - 1) = zeta;
    z.col(j) = along * n + across * zeta;
  }
  out.xi = to_germs(z);
  return out;
}

struct SlabMoments {
  Eigen::VectorXd mean, variance, mean_error, variance_error;
};

}  // namespace

Eigen::MatrixXd axial_pilot(int dim) {
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(dim, 2 * dim + 1);
  for (int i = 0; i < dim; ++i) {
    z(i, 1 + 2 * i) = -std::sqrt(2.0);
    z(i, 2 + 2 * i) = std::sqrt(2.0);
  }
  return z;
}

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
  const int states = static_cast<int>(scenario.problem.state_lower.size());
  const std::vector<chaos::Germ> germs = scenario.germs();
  RunSummary s;
  s.method = Method::Gpc;
  s.solver = mpc::solver_name(scenario.mpc.solver);
  s.threads = threads_used(threads);
  log->info("study: gpc split at kinks by an axial pilot and a sparse regression per slab, {} closed loops, on {} "
            "threads, solver {}",
            g.max_runs, threads, s.solver);
  const auto to_germs = [&](const Eigen::MatrixXd& z) {
    Eigen::MatrixXd xi(z.rows(), z.cols());
    for (Eigen::Index j = 0; j < z.cols(); ++j) {
      for (int i = 0; i < dim; ++i) xi(i, j) = germ_from_normal(germs[static_cast<std::size_t>(i)], z(i, j));
    }
    return xi;
  };

  BatchStudy study(scenario, options, threads);
  // 1. The pilot, and the switch it shows (fitted in z).
  const Eigen::MatrixXd pilot = axial_pilot(dim);
  const Eigen::MatrixXd pilot_xi = to_germs(pilot);
  const Eigen::MatrixXd pilot_values = study.run(pilot_xi, Eigen::VectorXd::Zero(pilot.cols()), g.max_runs);
  std::vector<SampleResult> pilot_in_z;
  for (Eigen::Index j = 0; j < pilot.cols(); ++j) {
    const SampleResult& r = study.runs()[static_cast<std::size_t>(j)];
    if (r.failed) continue;
    SampleResult copy = r;
    copy.xi = pilot.col(j);
    pilot_in_z.push_back(std::move(copy));
  }
  const KinkSplit split =
      detect_kinks(pilot_in_z, states, scenario.problem.input_lower, scenario.problem.input_upper, g.kink_reach);
  const Eigen::VectorXd n = split.found ? split.direction : Eigen::VectorXd::Unit(dim, 0);
  const Eigen::MatrixXd across = complement_basis(n);

  // 2. The slabs and their designs, run as one batch. No switch: one slab,
  // the sparse regression's own design in the germs.
  std::vector<Slab> slabs = allocate_slabs(split.found ? split.cuts : std::vector<double>{}, g.max_runs - pilot.cols());
  std::vector<SlabDesign> designs;
  Eigen::Index total = 0;
  for (std::size_t k = 0; k < slabs.size(); ++k) {
    slabs[k].first = pilot.cols() + total;
    total += slabs[k].runs;
    if (split.found) {
      designs.push_back(slab_design(scenario, options, slabs[k], k, n, across, to_germs));
    } else {
      RunOptions plain = options;
      plain.gpc.max_runs = slabs[k].runs;
      const Eigen::MatrixXd design = regression_design(scenario, plain);
      designs.push_back({design, design, germs});
    }
  }
  Eigen::MatrixXd xi(dim, total);
  Eigen::VectorXd weights(total);
  for (std::size_t k = 0; k < slabs.size(); ++k) {
    xi.middleCols(slabs[k].first - pilot.cols(), slabs[k].runs) = designs[k].xi;
    weights.segment(slabs[k].first - pilot.cols(), slabs[k].runs)
        .setConstant(slabs[k].mass / static_cast<double>(slabs[k].runs));
  }
  const Eigen::MatrixXd values = study.run(xi, weights, g.max_runs);
  study.probe_noise(s);

  const auto good = [&](Eigen::Index column) {
    const SampleResult& r = study.runs()[static_cast<std::size_t>(column)];
    return !r.failed && r.values.allFinite();
  };
  // 3. A sparse expansion per slab, in its own coordinates.
  const chaos::ParallelFor parallel_for = parallel_for_on_threads(threads);
  const Eigen::Index outputs = values.rows();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(outputs), second = Eigen::VectorXd::Zero(outputs);
  std::vector<SlabMoments> per_slab;
  bool valid = true;
  for (std::size_t k = 0; k < slabs.size(); ++k) {
    std::vector<Eigen::Index> kept;
    for (Eigen::Index j = 0; j < slabs[k].runs; ++j) {
      if (good(slabs[k].first + j)) kept.push_back(j);
    }
    if (kept.size() < 10) {
      log->warn("split at kinks: only {} of {} closed loops of slab {} succeeded; no moments", kept.size(),
                slabs[k].runs, k);
      valid = false;
      break;
    }
    Eigen::MatrixXd x(dim, static_cast<Eigen::Index>(kept.size())), y(outputs, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t m = 0; m < kept.size(); ++m) {
      x.col(static_cast<Eigen::Index>(m)) = designs[k].coordinates.col(kept[m]);
      y.col(static_cast<Eigen::Index>(m)) = values.col(slabs[k].first - pilot.cols() + kept[m]);
    }
    const SparseStudyFit fit = fit_closed_loops(designs[k].germs, x, y, study.quantities(), g, parallel_for);
    const chaos::ControlVariateEstimate& cv = fit.moments;
    SlabMoments m{fit.fit.expansion.mean(), fit.fit.expansion.variance(), Eigen::VectorXd(), Eigen::VectorXd()};
    m.mean_error = (m.mean - cv.mean).cwiseAbs() + 2.0 * cv.mean_standard_error;
    m.variance_error = (m.variance - cv.variance).cwiseAbs() + 2.0 * cv.variance_standard_error;
    mean += slabs[k].mass * m.mean;
    per_slab.push_back(std::move(m));
  }

  Result result = study.result_frame();
  if (valid) {
    // The law of total variance over the slabs, and the errors combined alike.
    Eigen::VectorXd variance = Eigen::VectorXd::Zero(outputs), mean_error = Eigen::VectorXd::Zero(outputs),
                    variance_error = Eigen::VectorXd::Zero(outputs);
    for (std::size_t k = 0; k < slabs.size(); ++k) {
      const SlabMoments& m = per_slab[k];
      const Eigen::ArrayXd offset = (m.mean - mean).array();
      variance += slabs[k].mass * (m.variance.array() + offset.square()).matrix();
      mean_error += slabs[k].mass * m.mean_error;
      variance_error += slabs[k].mass * (m.variance_error.array() + 2.0 * offset.abs() * m.mean_error.array()).matrix();
    }
    result.mean = study.reshape(mean);
    result.variance = study.reshape(variance);
    result.mean_error = study.reshape(mean_error);
    result.variance_error = study.reshape(variance_error);
  } else {
    const Eigen::MatrixXd none =
        Eigen::MatrixXd::Constant(study.quantities(), study.instants(), std::numeric_limits<double>::quiet_NaN());
    result.mean = result.variance = result.mean_error = result.variance_error = none;
  }
  // The surrogate: one sparse expansion of every run in the original germs.
  std::vector<Eigen::Index> all;
  for (Eigen::Index c = 0; c < pilot.cols() + total; ++c) {
    if (good(c)) all.push_back(c);
  }
  Eigen::MatrixXd x_all(dim, static_cast<Eigen::Index>(all.size())), y_all(outputs, static_cast<Eigen::Index>(all.size()));
  for (std::size_t m = 0; m < all.size(); ++m) {
    const Eigen::Index c = all[m];
    const auto column = static_cast<Eigen::Index>(m);
    if (c < pilot.cols()) {
      x_all.col(column) = pilot_xi.col(c);
      y_all.col(column) = pilot_values.col(c);
    } else {
      x_all.col(column) = xi.col(c - pilot.cols());
      y_all.col(column) = values.col(c - pilot.cols());
    }
  }
  const SparseStudyFit surrogate = fit_closed_loops(germs, x_all, y_all, study.quantities(), g, parallel_for);
  study.set_from_expansion(result, surrogate.fit.expansion,
                           chaos::sampled_higher_moments(surrogate.fit.expansion, chaos::kSampledMomentPoints,
                                                         parallel_for));
  s.sparse_fits = sparse_fit_report(surrogate, result.quantities);
  result.used_samples = total;
  study.reduce(result, s);
  // A failed run is left out of its slab's fit, not a hole in the moments.
  result.first_invalid_instant = valid ? -1 : 0;
  s.moments_valid = result.mean.allFinite();

  s.kinks.used = true;
  s.kinks.per_slab_regression = true;
  s.kinks.found = split.found;
  if (split.found) {
    s.kinks.input = scenario.model->info().input_names[static_cast<std::size_t>(split.input)];
    s.kinks.bound = split.upper ? "upper" : "lower";
    s.kinks.switch_step = split.offset_and_gradient(0);
    s.kinks.direction.assign(split.direction.data(), split.direction.data() + split.direction.size());
  }
  for (std::size_t k = 0; k + 1 < slabs.size(); ++k) s.kinks.cuts.push_back(slabs[k].upper);
  for (const Slab& slab : slabs) s.kinks.points_along.push_back(static_cast<int>(slab.runs));
  s.kinks.pilot_runs = pilot.cols();
  log->info("gpc split at kinks: {} cuts, {} pilot + {} closed loops in the slabs", s.kinks.cuts.size(), pilot.cols(),
            total);
  if (summary) *summary = s;
  return result;
}

}  // namespace hps::uq
