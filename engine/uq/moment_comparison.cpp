#include "engine/uq/moment_comparison.hpp"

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
  std::vector<QuantityGap> gaps;
  for (int q = 0; q < reference.quantity_count(); ++q) {
    QuantityGap g;
    g.quantity = reference.quantities[q];
    g.max_mean_z = g.max_variance_z = mc ? 0.0 : nan;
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
      }
      if (var_gap > g.max_variance_gap || k == 0) {
        g.max_variance_gap = var_gap;
        g.variance_gap_time = reference.times(k);
        g.variance_standard_error = var_se;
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
