#pragma once

// Limit states whose probabilities are known in closed form, for the
// reliability estimators' tests.

#include <cmath>

#include <boost/math/distributions/normal.hpp>

#include "hps/uq/reliability/limit_state.hpp"

namespace hps::testing {

// Φ(−β), the standard normal's upper tail.
inline double phi_upper(double beta) {
  return boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(), beta));
}

// g = (ξ1 + ξ2)/√2 − β: P(g > 0) = Φ(−β), the event a half-plane at distance β.
inline uq::reliability::FunctionLimitState plane(double beta) {
  return uq::reliability::FunctionLimitState(
      2, [beta](const Eigen::Ref<const Eigen::VectorXd>& z) { return (z(0) + z(1)) / std::sqrt(2.0) - beta; });
}

}  // namespace hps::testing
