#include "hps/spectral/barycentric.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace hps::spectral {

BarycentricInterpolant::BarycentricInterpolant(Eigen::VectorXd nodes) : nodes_(std::move(nodes)) {
  const Eigen::Index n = nodes_.size();
  if (n < 1) throw std::invalid_argument("BarycentricInterpolant: need at least one node");
  weights_.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    double product = 1.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      if (k == j) continue;
      const double gap = nodes_(j) - nodes_(k);
      if (gap == 0.0) throw std::invalid_argument("BarycentricInterpolant: nodes must be distinct");
      product *= gap;
    }
    weights_(j) = 1.0 / product;
  }
  // The formula is invariant to a common factor; normalizing avoids overflow
  // of the products for many nodes.
  weights_ /= weights_.cwiseAbs().maxCoeff();
}

Eigen::RowVectorXd BarycentricInterpolant::basis(double x) const {
  const Eigen::Index n = nodes_.size();
  Eigen::RowVectorXd l(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    if (x == nodes_(j)) {
      l.setZero();
      l(j) = 1.0;
      return l;
    }
    l(j) = weights_(j) / (x - nodes_(j));
  }
  return l / l.sum();
}

Eigen::MatrixXd BarycentricInterpolant::matrix(const Eigen::VectorXd& points) const {
  Eigen::MatrixXd m(points.size(), nodes_.size());
  for (Eigen::Index i = 0; i < points.size(); ++i) m.row(i) = basis(points(i));
  return m;
}

Eigen::MatrixXd interpolation_matrix(const Eigen::VectorXd& from_nodes, const Eigen::VectorXd& to_points) {
  return BarycentricInterpolant(from_nodes).matrix(to_points);
}

}  // namespace hps::spectral
