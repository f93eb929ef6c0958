#include "hps/chaos/control_variate.hpp"

#include <cmath>
#include <stdexcept>

#include "hps/chaos/control_variate_coefficient.hpp"

namespace hps::chaos {
namespace {

// Per output (row), the standard deviation of the columns of x over √N,
// with `fitted` more degrees of freedom taken for coefficients fitted to x.
Eigen::VectorXd standard_error(const Eigen::MatrixXd& x, int fitted = 0) {
  const double n = static_cast<double>(x.cols());
  const Eigen::MatrixXd centred = x.colwise() - x.rowwise().mean();
  return (centred.rowwise().squaredNorm() / (n - 1.0 - fitted) / n).cwiseSqrt();
}

// Per output (row), the covariance of the columns' means of x and y, with
// the degrees of freedom of standard_error.
Eigen::VectorXd covariance_of_means(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, int fitted) {
  const double n = static_cast<double>(x.cols());
  const Eigen::MatrixXd cx = x.colwise() - x.rowwise().mean(), cy = y.colwise() - y.rowwise().mean();
  return cx.cwiseProduct(cy).rowwise().sum() / (n - 1.0 - fitted) / n;
}

}  // namespace

ControlVariateEstimate control_variate_moments(const std::vector<Expansion>& surrogates, const std::vector<int>& fold,
                                               const Eigen::MatrixXd& xi, const Eigen::MatrixXd& values) {
  const Eigen::Index n = values.cols(), outputs = values.rows();
  if (n < 3 || xi.cols() != n || static_cast<Eigen::Index>(fold.size()) != n) {
    throw std::invalid_argument("control_variate_moments: expected at least 3 runs, one point and one fold each");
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
  const Eigen::MatrixXd squared = (values.colwise() - c).array().square().matrix();
  e.plain_variance = squared.rowwise().sum() / count;
  e.plain_mean_standard_error = standard_error(values);
  e.plain_variance_standard_error = standard_error(squared);

  // The controls at every run, by its fold's surrogate, centred by that
  // surrogate's exact moments: f̂ − E f̂ and (f̂ − c)² − E (f̂ − c)².
  Eigen::MatrixXd control(outputs, n), second_control(outputs, n);
  for (std::size_t k = 0; k < surrogates.size(); ++k) {
    std::vector<Eigen::Index> members;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (fold[static_cast<std::size_t>(j)] == static_cast<int>(k)) members.push_back(j);
    }
    if (members.empty()) continue;
    Eigen::MatrixXd points(xi.rows(), static_cast<Eigen::Index>(members.size()));
    for (std::size_t m = 0; m < members.size(); ++m) points.col(static_cast<Eigen::Index>(m)) = xi.col(members[m]);
    const Eigen::MatrixXd y = surrogates[k].evaluate_batch(points);
    const Eigen::VectorXd a0 = surrogates[k].mean();
    const Eigen::VectorXd exact_second = (a0 - c).array().square().matrix() + surrogates[k].variance();
    for (std::size_t m = 0; m < members.size(); ++m) {
      const auto column = y.col(static_cast<Eigen::Index>(m));
      control.col(members[m]) = column - a0;
      second_control.col(members[m]) = (column - c).array().square().matrix() - exact_second;
    }
  }
  e.mean_coefficient = control_variate_coefficient(values, control);
  e.second_moment_coefficient = control_variate_coefficient(squared, second_control);
  const Eigen::MatrixXd influence = values - (control.array().colwise() * e.mean_coefficient.array()).matrix();
  const Eigen::MatrixXd second_influence =
      squared - (second_control.array().colwise() * e.second_moment_coefficient.array()).matrix();
  e.mean = influence.rowwise().mean();
  const Eigen::VectorXd offset = e.mean - c;
  e.variance = second_influence.rowwise().mean() - offset.cwiseAbs2();
  const Eigen::MatrixXd variance_influence =
      second_influence - (influence.array().colwise() * (2.0 * offset.array())).matrix();
  e.mean_standard_error = standard_error(influence, 1);
  e.variance_standard_error = standard_error(variance_influence, 1);
  e.mean_variance_covariance = covariance_of_means(influence, variance_influence, 1);
  return e;
}

}  // namespace hps::chaos
