#include "hps/uq/methods/kink_detection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/QR>

namespace hps::uq {
namespace {

Eigen::VectorXd bound_distance(const Eigen::VectorXd& u, double bound, bool upper) {
  return upper ? Eigen::VectorXd(bound - u.array()) : Eigen::VectorXd(u.array() - bound);
}

}  // namespace

int switch_step(const Eigen::VectorXd& d, double tolerance) {
  const auto n = d.size();
  if (n < 2) return -1;
  const bool start_active = d(0) <= tolerance;
  Eigen::Index k = 1;
  while (k < n && (d(k) <= tolerance) == start_active) ++k;
  return k == n ? -1 : static_cast<int>(k);
}

double switch_time(const Eigen::VectorXd& d, double tolerance) {
  const Eigen::Index k = switch_step(d, tolerance);
  if (k < 0) return std::numeric_limits<double>::quiet_NaN();
  const bool start_active = d(0) <= tolerance;
  const auto n = d.size();
  const double step = static_cast<double>(k);
  double fraction = 0.5;  // when the slope gives nothing better
  if (start_active) {
    // Left the bound at k: d grows from zero somewhere in (k − 1, k].
    const double slope = k + 1 < n ? d(k + 1) - d(k) : 0.0;
    if (slope > 0) fraction = std::clamp(d(k) / slope, 0.0, 1.0);
    return step - fraction;
  }
  // Reached the bound at k: d fell to zero somewhere in (k − 1, k].
  const double slope = k >= 2 ? d(k - 2) - d(k - 1) : 0.0;
  if (slope > 0) fraction = std::clamp(1.0 - d(k - 1) / slope, 0.0, 1.0);
  return step - fraction;
}

KinkSplit detect_kinks(const std::vector<SampleResult>& pilot, int states, const Eigen::VectorXd& input_lower,
                       const Eigen::VectorXd& input_upper, double reach) {
  KinkSplit best;
  if (pilot.empty()) return best;
  const auto dim = pilot.front().xi.size();
  const auto runs = static_cast<Eigen::Index>(pilot.size());
  if (runs < dim + 2) return best;  // a linear fit needs a residual to mean anything
  double best_spread = 0;
  for (Eigen::Index j = 0; j < input_lower.size(); ++j) {
    for (const bool upper : {false, true}) {
      const double bound = upper ? input_upper(j) : input_lower(j);
      if (!std::isfinite(bound)) continue;
      // "On the bound": within a millionth of the input's range, far above
      // the solver's own tolerance on an active bound and far below any
      // distance a free input keeps by chance.
      const double range = std::isfinite(input_upper(j) - input_lower(j)) ? input_upper(j) - input_lower(j) : 1.0;
      const double tolerance = 1e-6 * range;
      Eigen::VectorXd tau(runs);
      Eigen::MatrixXd design(runs, dim + 1);
      bool all = true;
      for (Eigen::Index i = 0; i < runs && all; ++i) {
        const SampleResult& r = pilot[static_cast<std::size_t>(i)];
        tau(i) = switch_time(bound_distance(r.values.row(states + j).transpose(), bound, upper), tolerance);
        all = std::isfinite(tau(i)) && !r.failed;
        design(i, 0) = 1.0;
        design.row(i).tail(dim) = r.xi.transpose();
      }
      if (!all) continue;
      const double spread = tau.maxCoeff() - tau.minCoeff();
      if (spread <= best_spread) continue;
      const Eigen::VectorXd fit = design.colPivHouseholderQr().solve(tau);
      const Eigen::VectorXd g = fit.tail(dim);
      if (!(g.norm() > 0) || !fit.allFinite()) continue;
      best_spread = spread;
      best = KinkSplit{};
      best.found = true;
      best.input = static_cast<int>(j);
      best.upper = upper;
      best.offset_and_gradient = fit;
      best.direction = g.normalized();
      best.bound = bound;
      best.tolerance = tolerance;
      // τ = τ_0 + |g| η_1 along n: the kink of step k at η_1 = (k − τ_0)/|g|.
      const double slope = g.norm();
      const double first = std::ceil(fit(0) - reach * slope), last = std::floor(fit(0) + reach * slope);
      for (double k = first; k <= last; k += 1.0) {
        const double eta = (k - fit(0)) / slope;
        if (std::abs(eta) < reach) best.cuts.push_back(eta);
      }
    }
  }
  return best;
}

int observed_switch_step(const KinkSplit& split, const Eigen::VectorXd& input) {
  return switch_step(bound_distance(input, split.bound, split.upper), split.tolerance);
}

int predicted_switch_step(const KinkSplit& split, double along) {
  const double slope = split.offset_and_gradient.tail(split.offset_and_gradient.size() - 1).norm();
  return static_cast<int>(std::ceil(split.offset_and_gradient(0) + slope * along));
}

Eigen::MatrixXd axial_pilot(int dim) {
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(dim, 2 * dim + 1);
  for (int i = 0; i < dim; ++i) {
    z(i, 1 + 2 * i) = -std::sqrt(2.0);
    z(i, 2 + 2 * i) = std::sqrt(2.0);
  }
  return z;
}

void describe_split(const KinkSplit& split, const mpc::ModelInfo& info, RunSummary::KinkReport& report) {
  report.used = true;
  report.found = split.found;
  if (!split.found) return;
  report.input = info.input_names[static_cast<std::size_t>(split.input)];
  report.bound = split.upper ? "upper" : "lower";
  report.switch_step = split.offset_and_gradient(0);
  report.direction.assign(split.direction.data(), split.direction.data() + split.direction.size());
}

}  // namespace hps::uq
