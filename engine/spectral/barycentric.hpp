#pragma once

#include <Eigen/Dense>

namespace hps::spectral {

// Lagrange interpolation through distinct nodes in the second (true)
// barycentric form: O(N) per point once the weights are known, and stable for
// well-distributed nodes such as LGL.
class BarycentricInterpolant {
 public:
  explicit BarycentricInterpolant(Eigen::VectorXd nodes);

  const Eigen::VectorXd& nodes() const { return nodes_; }
  const Eigen::VectorXd& weights() const { return weights_; }
  int size() const { return static_cast<int>(nodes_.size()); }

  // The Lagrange basis l_j(x), j = 0..N-1 (exactly the unit vector at a node).
  Eigen::RowVectorXd basis(double x) const;

  // The interpolant of the node values at x.
  double operator()(const Eigen::VectorXd& values, double x) const { return basis(x).dot(values); }

  // Rows are basis(points(i)): maps node values to values at the points.
  Eigen::MatrixXd matrix(const Eigen::VectorXd& points) const;

 private:
  Eigen::VectorXd nodes_;
  Eigen::VectorXd weights_;
};

// The matrix that maps values at from_nodes to the interpolant's values at to_points.
Eigen::MatrixXd interpolation_matrix(const Eigen::VectorXd& from_nodes, const Eigen::VectorXd& to_points);

}  // namespace hps::spectral
