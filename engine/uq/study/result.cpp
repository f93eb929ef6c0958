#include "hps/uq/study/result.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hps::uq {

int Result::quantity_index(const std::string& name) const {
  const auto it = std::find(quantities.begin(), quantities.end(), name);
  return it == quantities.end() ? -1 : static_cast<int>(it - quantities.begin());
}

std::pair<double, double> Result::band_extremes(int q, double k) const {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (int t = 0; t < instant_count(); ++t) {
    const double m = mean(q, t), s = std::sqrt(variance(q, t));
    if (!std::isfinite(m) || !std::isfinite(s)) continue;
    low = std::min(low, m - k * s);
    high = std::max(high, m + k * s);
  }
  return {low, high};
}

std::vector<int> Result::mask_unresolved() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> masked(quantity_count(), 0);
  for (int q = 0; q < quantity_count(); ++q) {
    for (int k = 0; k < instant_count(); ++k) {
      if (!(std::sqrt(variance(q, k)) < resolution(q))) continue;
      ++masked[q];
      skewness(q, k) = kurtosis(q, k) = nan;
      for (auto& s : first_order_sobol) s(q, k) = nan;
      for (auto& s : total_sobol) s(q, k) = nan;
      for (auto* bounds : {&first_order_sobol_low, &first_order_sobol_high, &total_sobol_low, &total_sobol_high}) {
        for (auto& s : *bounds) s(q, k) = nan;
      }
    }
  }
  return masked;
}

void Result::include_resolution_in_errors() {
  if (mean_error.size() == 0 || resolution.size() != quantity_count()) return;
  for (int q = 0; q < quantity_count(); ++q) {
    const double r = resolution(q);
    for (int k = 0; k < instant_count(); ++k) {
      mean_error(q, k) += r;
      variance_error(q, k) += 2 * std::sqrt(variance(q, k)) * r + r * r;
    }
  }
}

Eigen::MatrixXd Result::surrogate(const Eigen::Ref<const Eigen::VectorXd>& xi) const {
  if (!expansion) throw std::logic_error("Result::surrogate: only a gPC result has a surrogate");
  const Eigen::VectorXd y = expansion->evaluate(xi);
  return Eigen::Map<const Eigen::MatrixXd>(y.data(), quantity_count(), instant_count());
}

Eigen::MatrixXd Result::surrogate_batch(const Eigen::Ref<const Eigen::MatrixXd>& xi) const {
  if (!expansion) throw std::logic_error("Result::surrogate_batch: only a gPC result has a surrogate");
  return expansion->evaluate_batch(xi);
}

}  // namespace hps::uq
