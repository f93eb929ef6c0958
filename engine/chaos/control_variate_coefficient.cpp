#include "hps/chaos/control_variate_coefficient.hpp"

#include <algorithm>
#include <stdexcept>

namespace hps::chaos {

Eigen::VectorXd control_variate_coefficient(const Eigen::MatrixXd& y, const Eigen::MatrixXd& g) {
  if (y.rows() != g.rows() || y.cols() != g.cols() || y.cols() < 2) {
    throw std::invalid_argument(
        "control_variate_coefficient: expected two matrices of the same size, 2 columns or more");
  }
  const Eigen::MatrixXd gc = g.colwise() - g.rowwise().mean();
  const Eigen::MatrixXd yc = y.colwise() - y.rowwise().mean();
  const Eigen::VectorXd cross = (gc.array() * yc.array()).rowwise().sum();
  const Eigen::VectorXd spread = gc.rowwise().squaredNorm();
  Eigen::VectorXd beta(y.rows());
  for (Eigen::Index o = 0; o < y.rows(); ++o) {
    beta(o) = spread(o) > 0.0 ? std::clamp(cross(o) / spread(o), 0.0, 1.0) : 0.0;
  }
  return beta;
}

}  // namespace hps::chaos
