#pragma once

// Limit states whose probabilities are known in closed form, for the
// reliability estimators' tests.

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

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

// Two half-planes z0 + z1 > b_k (P = 0.01 and 0.05) evaluated together, as
// the events of one set of closed loops are; the points evaluated counted.
class TwoPlanes final : public uq::reliability::EventLimitStates {
 public:
  static double plane(int k, const Eigen::Ref<const Eigen::VectorXd>& z) {
    return (z(0) + z(1)) / std::sqrt(2.0) - (k == 0 ? 2.326347874040841 : 1.644853626951472);
  }
  int dimension() const override { return 2; }
  int events() const override { return 2; }
  std::vector<uq::reliability::LimitStateValues> evaluate(const Eigen::MatrixXd& z) override {
    std::vector<uq::reliability::LimitStateValues> v(2);
    for (int k = 0; k < 2; ++k) {
      v[k].g.resize(z.cols());
      v[k].time = Eigen::VectorXd::Constant(z.cols(), std::numeric_limits<double>::quiet_NaN());
      for (Eigen::Index i = 0; i < z.cols(); ++i) v[k].g(i) = plane(k, z.col(i));
    }
    evaluated += z.cols();
    return v;
  }
  Eigen::VectorXd parameters(const Eigen::Ref<const Eigen::VectorXd>& z) const override { return z; }
  std::int64_t evaluated = 0;
};

}  // namespace hps::testing
