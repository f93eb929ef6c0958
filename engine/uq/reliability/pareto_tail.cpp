#include "hps/uq/reliability/pareto_tail.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hps::uq::reliability {
namespace {

double mean_log1p(double a, const std::vector<double>& x) {
  double sum = 0.0;
  for (const double v : x) sum += std::log1p(a * v);
  return sum / static_cast<double>(x.size());
}

}  // namespace

double pareto_tail_shape(std::vector<double> values) {
  for (const double v : values) {
    if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument("pareto_tail_shape: values must be finite and positive");
  }
  const auto n = static_cast<double>(values.size());
  const auto tail = static_cast<std::size_t>(std::floor(std::min(n / 5.0, 3.0 * std::sqrt(n))));
  if (tail < 5) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double threshold = values[values.size() - tail - 1];
  std::vector<double> x(values.end() - static_cast<std::ptrdiff_t>(tail), values.end());
  for (double& v : x) v -= threshold;
  if (!(x.back() > 0.0)) return std::numeric_limits<double>::quiet_NaN();

  // Zhang & Stephens: the posterior mean of θ = −k/σ over a grid of m
  // candidates, each weighted by its profile likelihood.
  const double m_tail = static_cast<double>(x.size());
  const int m = 30 + static_cast<int>(std::floor(std::sqrt(m_tail)));
  const double quartile = x[static_cast<std::size_t>(std::floor(m_tail / 4.0 + 0.5)) - 1];
  const double scale = quartile > 0.0 ? quartile : x.back();
  std::vector<double> theta(static_cast<std::size_t>(m)), log_likelihood(static_cast<std::size_t>(m));
  for (int j = 1; j <= m; ++j) {
    const double t = 1.0 / x.back() + (1.0 - std::sqrt(m / (j - 0.5))) / (3.0 * scale);
    const double k = mean_log1p(-t, x);
    theta[static_cast<std::size_t>(j - 1)] = t;
    log_likelihood[static_cast<std::size_t>(j - 1)] = m_tail * (std::log(-t / k) - k - 1.0);
  }
  const double top = *std::max_element(log_likelihood.begin(), log_likelihood.end());
  double weight_sum = 0.0, theta_hat = 0.0;
  for (std::size_t j = 0; j < theta.size(); ++j) {
    const double w = std::exp(log_likelihood[j] - top);
    weight_sum += w;
    theta_hat += w * theta[j];
  }
  theta_hat /= weight_sum;
  const double k = mean_log1p(-theta_hat, x);
  return (m_tail * k + 10.0 * 0.5) / (m_tail + 10.0);
}

}  // namespace hps::uq::reliability
