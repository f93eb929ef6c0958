#include "hps/chaos/control_variate.hpp"

#include <cmath>
#include <stdexcept>

namespace hps::chaos {
namespace {

// Per output (row), the standard deviation of the columns of x over √N.
Eigen::VectorXd standard_error(const Eigen::MatrixXd& x) {
  const double n = static_cast<double>(x.cols());
  const Eigen::MatrixXd centred = x.colwise() - x.rowwise().mean();
  return (centred.rowwise().squaredNorm() / (n - 1.0) / n).cwiseSqrt();
}

// Per output (row), the covariance of the columns' means of x and y.
Eigen::VectorXd covariance_of_means(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  const double n = static_cast<double>(x.cols());
  const Eigen::MatrixXd cx = x.colwise() - x.rowwise().mean(), cy = y.colwise() - y.rowwise().mean();
  return (cx.cwiseProduct(cy).rowwise().sum() / (n - 1.0) / n);
}

}  // namespace

ControlVariateEstimate control_variate_moments(const std::vector<Expansion>& surrogates, const std::vector<int>& fold,
                                               const Eigen::MatrixXd& xi, const Eigen::MatrixXd& values) {
  const Eigen::Index n = values.cols(), outputs = values.rows();
  if (n < 2 || xi.cols() != n || static_cast<Eigen::Index>(fold.size()) != n) {
    throw std::invalid_argument("control_variate_moments: expected at least 2 runs, one point and one fold each");
  }
  for (const int k : fold) {
    if (k < 0 || k >= static_cast<int>(surrogates.size())) {
      throw std::invalid_argument("control_variate_moments: a fold has no surrogate");
    }
  }
  for (const Expansion& s : surrogates) {
    if (s.outputs() != outputs || s.basis().dim() != xi.rows()) {
      throw std::invalid_argument("control_variate_moments: a surrogate does not match the runs' sizes");
    }
  }
  const double count = static_cast<double>(n);
  ControlVariateEstimate e;
  e.plain_mean = values.rowwise().mean();
  const Eigen::VectorXd& c = e.plain_mean;
  const Eigen::MatrixXd shifted = values.colwise() - c;
  e.plain_variance = shifted.rowwise().squaredNorm() / count;
  e.plain_mean_standard_error = standard_error(values);
  e.plain_variance_standard_error = standard_error(shifted.array().square().matrix());

  // f̂ at every run, by its fold's surrogate; the surrogates' exact moments
  // weighted by their folds' shares.
  Eigen::MatrixXd predicted(outputs, n);
  Eigen::VectorXd exact_mean = Eigen::VectorXd::Zero(outputs), exact_second = exact_mean;
  for (std::size_t k = 0; k < surrogates.size(); ++k) {
    std::vector<Eigen::Index> members;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (fold[static_cast<std::size_t>(j)] == static_cast<int>(k)) members.push_back(j);
    }
    if (members.empty()) continue;
    Eigen::MatrixXd points(xi.rows(), static_cast<Eigen::Index>(members.size()));
    for (std::size_t m = 0; m < members.size(); ++m) points.col(static_cast<Eigen::Index>(m)) = xi.col(members[m]);
    const Eigen::MatrixXd y = surrogates[k].evaluate_batch(points);
    for (std::size_t m = 0; m < members.size(); ++m) predicted.col(members[m]) = y.col(static_cast<Eigen::Index>(m));
    const double share = static_cast<double>(members.size()) / count;
    const Eigen::VectorXd a0 = surrogates[k].mean();
    exact_mean += share * a0;
    exact_second += share * ((a0 - c).array().square().matrix() + surrogates[k].variance());
  }
  const Eigen::MatrixXd residual = values - predicted;
  const Eigen::MatrixXd predicted_shifted = predicted.colwise() - c;
  const Eigen::MatrixXd second_residual =
      (shifted.array().square() - predicted_shifted.array().square()).matrix();
  e.mean = exact_mean + residual.rowwise().mean();
  const Eigen::VectorXd offset = e.mean - c;
  e.variance = exact_second + second_residual.rowwise().mean() - offset.cwiseAbs2();
  const Eigen::MatrixXd variance_influence =
      second_residual - (residual.array().colwise() * (2.0 * offset.array())).matrix();
  e.mean_standard_error = standard_error(residual);
  e.variance_standard_error = standard_error(variance_influence);
  e.mean_variance_covariance = covariance_of_means(residual, variance_influence);
  return e;
}

}  // namespace hps::chaos
