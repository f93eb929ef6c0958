#include "hps/uq/methods/slab_split.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "hps/uq/methods/regression_gpc.hpp"
#include "hps/uq/study/sample_plan.hpp"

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
                 std::vector<chaos::Germ>(static_cast<std::size_t>(dim), chaos::Germ::hermite()),
                 Eigen::VectorXd(slab.runs)};
  out.germs[0] = chaos::Germ::legendre();
  Eigen::MatrixXd z(dim, slab.runs);
  for (Eigen::Index j = 0; j < slab.runs; ++j) {
    const Eigen::VectorXd u = plan.sample(j).xi;
    const double along = normal_quantile(low + u(0) * (high - low));
    Eigen::VectorXd zeta(dim - 1);
    for (Eigen::Index i = 1; i < dim; ++i) zeta(i - 1) = normal_quantile(u(i));
    out.along(j) = along;
    out.coordinates(0, j) = 2.0 * u(0) - 1.0;
    out.coordinates.col(j).tail(dim - 1) = zeta;
    z.col(j) = along * n + across * zeta;
  }
  out.xi = to_germs(z);
  return out;
}


}  // namespace

SlabRuns run_slabs(const Scenario& scenario, const RunOptions& options, BatchStudy& study, std::int64_t runs) {
  const int dim = scenario.dimension();
  const int states = static_cast<int>(scenario.problem.state_lower.size());
  const std::vector<chaos::Germ> germs = scenario.germs();
  const auto to_germs = [&](const Eigen::MatrixXd& z) {
    Eigen::MatrixXd xi(z.rows(), z.cols());
    for (Eigen::Index j = 0; j < z.cols(); ++j) {
      for (int i = 0; i < dim; ++i) xi(i, j) = germ_from_normal(germs[static_cast<std::size_t>(i)], z(i, j));
    }
    return xi;
  };
  SlabRuns out;
  // 1. The pilot, and the switch it shows (fitted in z).
  const Eigen::MatrixXd pilot = axial_pilot(dim);
  out.pilot_xi = to_germs(pilot);
  out.pilot_values = study.run(out.pilot_xi, Eigen::VectorXd::Zero(pilot.cols()), runs);
  std::vector<SampleResult> pilot_in_z;
  for (Eigen::Index j = 0; j < pilot.cols(); ++j) {
    const SampleResult& r = study.runs()[static_cast<std::size_t>(j)];
    if (r.failed) continue;
    SampleResult copy = r;
    copy.xi = pilot.col(j);
    pilot_in_z.push_back(std::move(copy));
  }
  out.split = detect_kinks(pilot_in_z, states, scenario.problem.input_lower, scenario.problem.input_upper,
                           options.gpc.kink_reach);
  const KinkSplit& split = out.split;
  const Eigen::VectorXd n = split.found ? split.direction : Eigen::VectorXd::Unit(dim, 0);
  const Eigen::MatrixXd across = complement_basis(n);

  // 2. The slabs and their designs, run as one batch.
  out.slabs = allocate_slabs(split.found ? split.cuts : std::vector<double>{}, runs - pilot.cols());
  std::vector<Slab>& slabs = out.slabs;
  Eigen::Index total = 0;
  for (std::size_t k = 0; k < slabs.size(); ++k) {
    slabs[k].first = pilot.cols() + total;
    total += slabs[k].runs;
    if (split.found) {
      out.designs.push_back(slab_design(scenario, options, slabs[k], k, n, across, to_germs));
    } else {
      RunOptions plain = options;
      plain.gpc.max_runs = slabs[k].runs;
      const Eigen::MatrixXd design = regression_design(scenario, plain);
      out.designs.push_back({design, design, germs, Eigen::VectorXd()});
    }
  }
  out.xi.resize(dim, total);
  Eigen::VectorXd weights(total);
  for (std::size_t k = 0; k < slabs.size(); ++k) {
    out.xi.middleCols(slabs[k].first - pilot.cols(), slabs[k].runs) = out.designs[k].xi;
    weights.segment(slabs[k].first - pilot.cols(), slabs[k].runs)
        .setConstant(slabs[k].mass / static_cast<double>(slabs[k].runs));
  }
  out.values = study.run(out.xi, weights, runs);
  return out;
}

std::vector<double> slab_masses(const std::vector<Slab>& slabs) {
  std::vector<double> masses;
  masses.reserve(slabs.size());
  for (const Slab& slab : slabs) masses.push_back(slab.mass);
  return masses;
}

SlabSample slab_sample(const SlabRuns& runs, const std::vector<SampleResult>& study_runs, std::size_t k) {
  const Slab& slab = runs.slabs[k];
  const Eigen::Index pilot_runs = runs.pilot_xi.cols();
  std::vector<Eigen::Index> kept;
  for (Eigen::Index j = 0; j < slab.runs; ++j) {
    if (completed_finite(study_runs[static_cast<std::size_t>(slab.first + j)])) kept.push_back(j);
  }
  const auto m = static_cast<Eigen::Index>(kept.size());
  SlabSample out{Eigen::MatrixXd(runs.xi.rows(), m), Eigen::MatrixXd(runs.xi.rows(), m),
                 Eigen::MatrixXd(runs.values.rows(), m)};
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Index j = kept[static_cast<std::size_t>(i)];
    out.coordinates.col(i) = runs.designs[k].coordinates.col(j);
    out.xi.col(i) = runs.designs[k].xi.col(j);
    out.values.col(i) = runs.values.col(slab.first - pilot_runs + j);
  }
  return out;
}

SlabColumns side_by_side(const std::vector<SlabSample>& samples) {
  Eigen::Index total = 0;
  for (const SlabSample& sample : samples) total += sample.values.cols();
  const Eigen::Index dim = samples.empty() ? 0 : samples.front().xi.rows();
  const Eigen::Index outputs = samples.empty() ? 0 : samples.front().values.rows();
  SlabColumns out{Eigen::MatrixXd(dim, total), Eigen::MatrixXd(outputs, total)};
  Eigen::Index first = 0;
  for (const SlabSample& sample : samples) {
    out.xi.middleCols(first, sample.xi.cols()) = sample.xi;
    out.values.middleCols(first, sample.values.cols()) = sample.values;
    first += sample.values.cols();
  }
  return out;
}

RunSummary::KinkReport slab_report(const Scenario& scenario, const SlabRuns& runs,
                                   const std::vector<SampleResult>& study_runs) {
  RunSummary::KinkReport report;
  describe_split(runs.split, scenario.model->info(), report);
  report.per_slab_regression = true;
  for (std::size_t k = 0; k + 1 < runs.slabs.size(); ++k) report.cuts.push_back(runs.slabs[k].upper);
  for (const Slab& slab : runs.slabs) report.points_along.push_back(static_cast<int>(slab.runs));
  report.pilot_runs = runs.pilot_xi.cols();
  if (!runs.split.found) return report;
  // Each slab's closed loops are a Latin hypercube of its mass, so the share
  // of them that switch at another step than predicted, times the mass,
  // estimates the mass the cuts put on the wrong side of the switch.
  const int input_row = static_cast<int>(scenario.problem.state_lower.size()) + runs.split.input;
  report.mispredicted_mass = 0.0;
  for (std::size_t k = 0; k < runs.slabs.size(); ++k) {
    const Slab& slab = runs.slabs[k];
    std::map<int, int> runs_by_step;
    int kept = 0, mispredicted = 0;
    for (Eigen::Index j = 0; j < slab.runs; ++j) {
      const SampleResult& r = study_runs[static_cast<std::size_t>(slab.first + j)];
      if (!completed_finite(r)) continue;
      const int step = observed_switch_step(runs.split, r.values.row(input_row).transpose());
      ++runs_by_step[step];
      ++kept;
      mispredicted += step != predicted_switch_step(runs.split, runs.designs[k].along(j));
    }
    std::vector<RunSummary::KinkReport::StepCount>& counts = report.switch_steps.emplace_back();
    for (const auto& [step, count] : runs_by_step) counts.push_back({step, count});
    report.mispredicted_mass += kept > 0 ? slab.mass * mispredicted / kept : std::numeric_limits<double>::quiet_NaN();
  }
  return report;
}

}  // namespace hps::uq
