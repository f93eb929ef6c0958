#include "hps/uq/reliability/delayed_acceptance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace hps::uq::reliability {

double log_normal_cdf(double x) {
  constexpr double kFloor = -1e6;
  if (!(x >= kFloor)) x = kFloor;  // NaN too
  if (x > -30.0) return std::log(0.5 * std::erfc(-x / std::numbers::sqrt2));
  // Below −30 erfc underflows soon; the asymptotic series is exact to 1e-10 there.
  const double r = 1.0 / (x * x);
  return -0.5 * x * x - std::log(-x) - 0.5 * std::log(2.0 * std::numbers::pi) +
         std::log1p(r * (-1.0 + r * (3.0 - 15.0 * r)));
}

double SurrogateScreen::log_weight(double surrogate_value) const {
  if (std::isinf(spread)) return std::log(0.5);
  return log_normal_cdf((surrogate_value + offset - threshold) / spread + margin);
}

SurrogateScreen fit_surrogate_screen(const Eigen::VectorXd& g, const Eigen::VectorXd& surrogate, double threshold,
                                     std::int64_t count, double spread_scale, double margin) {
  SurrogateScreen screen;
  screen.threshold = threshold;
  screen.margin = margin;
  std::vector<Eigen::Index> usable;
  for (Eigen::Index i = 0; i < g.size(); ++i) {
    if (std::isfinite(g(i)) && std::isfinite(surrogate(i))) usable.push_back(i);
  }
  std::stable_sort(usable.begin(), usable.end(), [&](Eigen::Index a, Eigen::Index b) {
    return std::abs(surrogate(a) - threshold) < std::abs(surrogate(b) - threshold);
  });
  usable.resize(std::min<std::size_t>(usable.size(), static_cast<std::size_t>(std::max<std::int64_t>(0, count))));
  if (usable.size() < 3) {
    screen.spread = std::numeric_limits<double>::infinity();
    return screen;
  }
  double sum = 0.0;
  for (Eigen::Index i : usable) sum += g(i) - surrogate(i);
  const double n = static_cast<double>(usable.size());
  screen.offset = sum / n;
  double sum2 = 0.0;
  for (Eigen::Index i : usable) sum2 += (g(i) - surrogate(i) - screen.offset) * (g(i) - surrogate(i) - screen.offset);
  screen.spread = std::max(spread_scale * std::sqrt(sum2 / (n - 1.0)), 1e-9 * (1.0 + std::abs(threshold)));
  return screen;
}

bool passes_screen(double log_weight_candidate, double log_weight_current, double u) {
  return std::log(u) < log_weight_candidate - log_weight_current;
}

bool accepted_after_screen(double g_candidate, double threshold, double log_weight_candidate,
                           double log_weight_current, double u) {
  return g_candidate > threshold && std::log(u) < log_weight_current - log_weight_candidate;
}

}  // namespace hps::uq::reliability
