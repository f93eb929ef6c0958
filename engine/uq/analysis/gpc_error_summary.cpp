#include "hps/uq/analysis/gpc_error_summary.hpp"

#include <cmath>
#include <cstdio>

namespace hps::uq {

std::optional<EstimatedErrorSummary> largest_estimated_errors(const Result& r) {
  if (r.mean_error.rows() != r.quantity_count() || r.mean_error.cols() != r.instant_count()) return std::nullopt;
  EstimatedErrorSummary s;
  bool found = false;
  for (int q = 0; q < r.quantity_count(); ++q) {
    double max_var = 0.0;
    for (int k = 0; k < r.instant_count(); ++k)
      if (std::isfinite(r.variance(q, k))) max_var = std::max(max_var, r.variance(q, k));
    if (!(max_var > 0.0)) continue;
    for (int k = 0; k < r.instant_count(); ++k) {
      const double m = r.mean_error(q, k) / std::sqrt(max_var), v = r.variance_error(q, k) / max_var;
      if (!std::isfinite(m) || !std::isfinite(v)) continue;
      if (!found || m > s.mean.relative) s.mean = {r.quantities[q], r.mean_error(q, k), r.times(k), m};
      if (!found || v > s.variance.relative) s.variance = {r.quantities[q], r.variance_error(q, k), r.times(k), v};
      found = true;
    }
  }
  if (!found) return std::nullopt;
  return s;
}

std::string estimated_error_line(const Result& result) {
  const auto s = largest_estimated_errors(result);
  if (!s) return "";
  char line[400];
  std::snprintf(line, sizeof line,
                "largest estimated gPC error: %s mean %.2g at t = %g (%.2g of its largest std); "
                "%s variance %.2g at t = %g (%.2g of its largest variance)",
                s->mean.quantity.c_str(), s->mean.value, s->mean.time, s->mean.relative, s->variance.quantity.c_str(),
                s->variance.value, s->variance.time, s->variance.relative);
  return line;
}

}  // namespace hps::uq
