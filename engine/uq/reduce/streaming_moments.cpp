#include "hps/uq/reduce/streaming_moments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace hps::uq {

StreamingMoments::StreamingMoments(Eigen::Index rows, Eigen::Index cols)
    : mean_(Eigen::MatrixXd::Zero(rows, cols)),
      m2_(Eigen::MatrixXd::Zero(rows, cols)),
      m3_(Eigen::MatrixXd::Zero(rows, cols)),
      m4_(Eigen::MatrixXd::Zero(rows, cols)),
      min_(Eigen::MatrixXd::Constant(rows, cols, std::numeric_limits<double>::infinity())),
      max_(Eigen::MatrixXd::Constant(rows, cols, -std::numeric_limits<double>::infinity())) {}

void StreamingMoments::add(const Eigen::MatrixXd& x) {
  const double n1 = static_cast<double>(n_);
  ++n_;
  const double n = static_cast<double>(n_);
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const double delta = x(i, j) - mean_(i, j);
      const double delta_n = delta / n;
      const double delta_n2 = delta_n * delta_n;
      const double term = delta * delta_n * n1;
      mean_(i, j) += delta_n;
      m4_(i, j) += term * delta_n2 * (n * n - 3.0 * n + 3.0) + 6.0 * delta_n2 * m2_(i, j) - 4.0 * delta_n * m3_(i, j);
      m3_(i, j) += term * delta_n * (n - 2.0) - 3.0 * delta_n * m2_(i, j);
      m2_(i, j) += term;
      min_(i, j) = std::min(min_(i, j), x(i, j));
      max_(i, j) = std::max(max_(i, j), x(i, j));
    }
  }
}

void StreamingMoments::merge(const StreamingMoments& right) {
  if (right.n_ == 0) return;
  if (n_ == 0) {
    *this = right;
    return;
  }
  const double na = static_cast<double>(n_), nb = static_cast<double>(right.n_), n = na + nb;
  for (Eigen::Index j = 0; j < mean_.cols(); ++j) {
    for (Eigen::Index i = 0; i < mean_.rows(); ++i) {
      const double delta = right.mean_(i, j) - mean_(i, j);
      const double delta2 = delta * delta;
      const double m2a = m2_(i, j), m2b = right.m2_(i, j), m3a = m3_(i, j), m3b = right.m3_(i, j);
      mean_(i, j) += delta * nb / n;
      m4_(i, j) += right.m4_(i, j) + delta2 * delta2 * na * nb * (na * na - na * nb + nb * nb) / (n * n * n) +
                   6.0 * delta2 * (na * na * m2b + nb * nb * m2a) / (n * n) + 4.0 * delta * (na * m3b - nb * m3a) / n;
      m3_(i, j) += m3b + delta2 * delta * na * nb * (na - nb) / (n * n) + 3.0 * delta * (na * m2b - nb * m2a) / n;
      m2_(i, j) += m2b + delta2 * na * nb / n;
      min_(i, j) = std::min(min_(i, j), right.min_(i, j));
      max_(i, j) = std::max(max_(i, j), right.max_(i, j));
    }
  }
  n_ += right.n_;
}

StreamingMoments StreamingMoments::from_raw(Raw raw) {
  StreamingMoments m(raw.mean.rows(), raw.mean.cols());
  m.n_ = raw.n;
  m.mean_ = std::move(raw.mean);
  m.m2_ = std::move(raw.m2);
  m.m3_ = std::move(raw.m3);
  m.m4_ = std::move(raw.m4);
  m.min_ = std::move(raw.min);
  m.max_ = std::move(raw.max);
  return m;
}

Eigen::MatrixXd StreamingMoments::variance() const {
  return n_ > 0 ? Eigen::MatrixXd(m2_ / static_cast<double>(n_))
                : Eigen::MatrixXd::Constant(mean_.rows(), mean_.cols(), std::numeric_limits<double>::quiet_NaN());
}

Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> StreamingMoments::zero_variance() const {
  const Eigen::ArrayXXd var = variance().array();
  const Eigen::ArrayXXd rms = (var + mean_.array().square()).sqrt();
  return var.sqrt() <= zero_variance_tolerance * rms;
}

Eigen::MatrixXd StreamingMoments::skewness() const {
  const double n = static_cast<double>(n_);
  Eigen::ArrayXXd s = std::sqrt(n) * m3_.array() / m2_.array().pow(1.5);
  return zero_variance().select(std::numeric_limits<double>::quiet_NaN(), s).matrix();
}

Eigen::MatrixXd StreamingMoments::kurtosis() const {
  const double n = static_cast<double>(n_);
  Eigen::ArrayXXd k = n * m4_.array() / m2_.array().square();
  return zero_variance().select(std::numeric_limits<double>::quiet_NaN(), k).matrix();
}

Eigen::MatrixXd StreamingMoments::mean_standard_error() const {
  const double n = static_cast<double>(n_);
  return (m2_.array() / (n - 1.0) / n).sqrt().matrix();
}

Eigen::MatrixXd StreamingMoments::variance_standard_error() const {
  const double n = static_cast<double>(n_);
  const Eigen::ArrayXXd sigma2 = m2_.array() / n;
  const Eigen::ArrayXXd mu4 = m4_.array() / n;
  return ((mu4 - sigma2.square() * (n - 3.0) / (n - 1.0)).max(0.0) / n).sqrt().matrix();
}

}  // namespace hps::uq
