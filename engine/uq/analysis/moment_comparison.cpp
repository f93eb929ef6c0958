#include "hps/uq/analysis/moment_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hps::uq {

std::vector<QuantityGap> compare_moments(const Result& reference, const Result& other) {
  if (reference.quantities != other.quantities || reference.instant_count() != other.instant_count()) {
    throw std::invalid_argument("compare_moments: the two results have different quantities or instants");
  }
  const Result* mc = other.method == Method::MonteCarlo ? &other
                     : reference.method == Method::MonteCarlo ? &reference
                                                               : nullptr;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Result* gpc = other.method == Method::Gpc ? &other : reference.method == Method::Gpc ? &reference : nullptr;
  const bool estimates = mc && gpc && gpc->mean_error.rows() == gpc->quantity_count() &&
                         gpc->mean_error.cols() == gpc->instant_count();
  std::vector<QuantityGap> gaps;
  for (int q = 0; q < reference.quantity_count(); ++q) {
    QuantityGap g;
    g.quantity = reference.quantities[q];
    g.max_mean_z = g.max_variance_z = mc ? 0.0 : nan;
    if (!estimates) g.estimated_mean_error = g.estimated_variance_error = g.mean_coverage = g.variance_coverage = nan;
    for (int k = 0; k < reference.instant_count(); ++k) {
      const double mean_gap = std::abs(reference.mean(q, k) - other.mean(q, k));
      const double var_gap = std::abs(reference.variance(q, k) - other.variance(q, k));
      if (!std::isfinite(mean_gap) || !std::isfinite(var_gap)) continue;
      g.reference_max_std = std::max(g.reference_max_std, std::sqrt(reference.variance(q, k)));
      const double mean_se = mc ? mc->mean_standard_error(q, k) : nan;
      const double var_se = mc ? mc->variance_standard_error(q, k) : nan;
      if (mean_gap > g.max_mean_gap || k == 0) {
        g.max_mean_gap = mean_gap;
        g.mean_gap_time = reference.times(k);
        g.mean_standard_error = mean_se;
        if (estimates) g.estimated_mean_error = gpc->mean_error(q, k);
      }
      if (var_gap > g.max_variance_gap || k == 0) {
        g.max_variance_gap = var_gap;
        g.variance_gap_time = reference.times(k);
        g.variance_standard_error = var_se;
        if (estimates) g.estimated_variance_error = gpc->variance_error(q, k);
      }
      if (estimates) {
        // Every instant counts here, resolved or not: below the noise floor
        // the estimate includes the floor itself.
        const auto coverage = [](double gap, double se, double estimate) {
          const double excess = gap - 3.0 * se;
          return excess <= 0.0 ? excess / std::max(estimate, 1e-300) : estimate > 0.0 ? excess / estimate : HUGE_VAL;
        };
        const double cm = coverage(mean_gap, mean_se, gpc->mean_error(q, k));
        const double cv = coverage(var_gap, var_se, gpc->variance_error(q, k));
        if (k == 0 || cm > g.mean_coverage) {
          g.mean_coverage = cm;
          g.mean_coverage_time = reference.times(k);
        }
        if (k == 0 || cv > g.variance_coverage) {
          g.variance_coverage = cv;
          g.variance_coverage_time = reference.times(k);
        }
        g.mean_uncovered_instants += cm > 1.0 ? 1 : 0;
        g.variance_uncovered_instants += cv > 1.0 ? 1 : 0;
      }
      const bool resolved = mc && (mc->resolution.size() == 0 || std::sqrt(mc->variance(q, k)) >= mc->resolution(q));
      if (resolved && mean_se > 0.0 && mean_gap / mean_se > g.max_mean_z) {
        g.max_mean_z = mean_gap / mean_se;
        g.mean_z_time = reference.times(k);
      }
      if (resolved && var_se > 0.0 && var_gap / var_se > g.max_variance_z) {
        g.max_variance_z = var_gap / var_se;
        g.variance_z_time = reference.times(k);
      }
    }
    gaps.push_back(g);
  }
  return gaps;
}

}  // namespace hps::uq
