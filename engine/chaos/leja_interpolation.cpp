#include "hps/chaos/leja_interpolation.hpp"

#include <algorithm>
#include <string>

#include <Eigen/QR>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/leja.hpp"
#include "hps/chaos/polynomial_basis.hpp"

namespace hps::chaos {

LejaInterpolation::LejaInterpolation(std::vector<Germ> germs) : germs_(std::move(germs)), points_(germs_.size()) {
  detail::require(!germs_.empty(), "LejaInterpolation", "germs.size()", ">= 1", germs_.size());
  for (const Germ& g : germs_) validate(g);
}

double LejaInterpolation::point(int i, int level) const {
  detail::require(level >= 0 && level < leja_max_points, "LejaInterpolation", "a level",
                  "in [0, " + std::to_string(leja_max_points) + ")", level);
  std::vector<double>& p = points_[static_cast<std::size_t>(i)];
  if (level >= static_cast<int>(p.size())) {
    const int wanted = std::min(leja_max_points, std::max({level + 1, 2 * static_cast<int>(p.size()), 8}));
    p = leja_points(germs_[static_cast<std::size_t>(i)], wanted);
  }
  return p[static_cast<std::size_t>(level)];
}

Eigen::VectorXd LejaInterpolation::node(const std::vector<int>& alpha) const {
  detail::require(static_cast<int>(alpha.size()) == dim(), "LejaInterpolation::node", "alpha.size()",
                  "the dimension " + std::to_string(dim()), alpha.size());
  Eigen::VectorXd x(dim());
  for (int i = 0; i < dim(); ++i) x(i) = point(i, alpha[static_cast<std::size_t>(i)]);
  return x;
}

Eigen::MatrixXd LejaInterpolation::nodes(const MultiIndexSet& set) const {
  detail::require(set.dim() == dim(), "LejaInterpolation::nodes", "set.dim()", "the dimension " + std::to_string(dim()),
                  set.dim());
  Eigen::MatrixXd x(dim(), set.size());
  for (int k = 0; k < set.size(); ++k)
    for (int i = 0; i < dim(); ++i) x(i, k) = point(i, set(k, i));
  return x;
}

Eigen::MatrixXd LejaInterpolation::vandermonde(const MultiIndexSet& set) const {
  detail::require(set.downward_closed(), "LejaInterpolation", "the multi-index set", "downward closed",
                  "a set with a gap");
  const Eigen::MatrixXd x = nodes(set);
  const PolynomialBasis basis(germs_, set);
  // V(j, k) = Φ_k(node j).
  Eigen::MatrixXd v(set.size(), set.size());
  Eigen::VectorXd phi(set.size());
  PolynomialBasis::Workspace workspace = basis.make_workspace();
  for (int j = 0; j < set.size(); ++j) {
    basis.evaluate(x.col(j), phi, workspace);
    v.row(j) = phi.transpose();
  }
  return v;
}

Expansion LejaInterpolation::interpolate(const MultiIndexSet& set, const Eigen::MatrixXd& values) const {
  detail::require(values.cols() == set.size(), "LejaInterpolation::interpolate", "values.cols()",
                  "the set's size " + std::to_string(set.size()), values.cols());
  const Eigen::MatrixXd v = vandermonde(set);
  Eigen::MatrixXd coefficients = v.colPivHouseholderQr().solve(values.transpose());
  return Expansion(PolynomialBasis(germs_, set), std::move(coefficients));
}

Eigen::VectorXd LejaInterpolation::quadrature_weights(const MultiIndexSet& set) const {
  // mean = e_0ᵀ V⁻¹ y, so w = V⁻ᵀ e_0.
  const Eigen::MatrixXd v = vandermonde(set);
  return v.transpose().colPivHouseholderQr().solve(Eigen::VectorXd::Unit(set.size(), 0));
}

}  // namespace hps::chaos
