#include "hps/uq/reliability/binomial_interval.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/beta.hpp>

namespace hps::uq::reliability {
namespace {

void check_confidence(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("confidence must lie in (0, 1)");
}

}  // namespace

ProbabilityInterval clopper_pearson(std::int64_t hits, std::int64_t runs, double confidence) {
  check_confidence(confidence);
  if (runs < 1 || hits < 0 || hits > runs) throw std::invalid_argument("expected 0 <= hits <= runs and runs >= 1");
  if (hits == 0) return {0.0, zero_failure_bound(runs, confidence)};
  const double alpha = 1.0 - confidence;
  const auto k = static_cast<double>(hits), n = static_cast<double>(runs);
  ProbabilityInterval interval;
  interval.lower = boost::math::ibeta_inv(k, n - k + 1.0, alpha / 2.0);
  interval.upper = hits == runs ? 1.0 : boost::math::ibeta_inv(k + 1.0, n - k, 1.0 - alpha / 2.0);
  return interval;
}

double zero_failure_bound(std::int64_t runs, double confidence) {
  check_confidence(confidence);
  if (runs < 1) throw std::invalid_argument("expected runs >= 1");
  // 1 − (1 − c)^{1/n} without cancellation for large n.
  return -std::expm1(std::log1p(-confidence) / static_cast<double>(runs));
}

std::int64_t zero_failure_runs(double probability, double confidence) {
  check_confidence(confidence);
  if (!(probability > 0.0 && probability < 1.0)) throw std::invalid_argument("probability must lie in (0, 1)");
  return static_cast<std::int64_t>(std::ceil(std::log1p(-confidence) / std::log1p(-probability)));
}

ProbabilityInterval lognormal_interval(double probability, double cov, double confidence) {
  check_confidence(confidence);
  if (!(probability > 0.0) || !std::isfinite(cov)) return {0.0, std::isfinite(cov) ? 0.0 : 1.0};
  const double z = boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 * (1.0 + confidence));
  const double sigma = std::sqrt(std::log1p(cov * cov));
  return {probability * std::exp(-z * sigma), std::min(1.0, probability * std::exp(z * sigma))};
}

}  // namespace hps::uq::reliability
