#include "hps/chaos/projection.hpp"

#include <string>

#include "hps/chaos/basis_samples.hpp"
#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {

DiscreteSpectrum::DiscreteSpectrum(PolynomialBasis basis, const Grid& grid)
    : basis_(std::move(basis)), weighted_basis_(basis_.size(), grid.size()) {
  detail::require(grid.dim() == basis_.dim(), "DiscreteSpectrum", "grid.dim()",
                  "equal to the basis dimension " + std::to_string(basis_.dim()), grid.dim());
  PolynomialBasis::Workspace workspace = basis_.make_workspace();
  for (Eigen::Index j = 0; j < grid.size(); ++j) {
    basis_.evaluate(grid.nodes.col(j), weighted_basis_.col(j), workspace);
    weighted_basis_.col(j) *= grid.weights[j];
  }
}

Eigen::MatrixXd DiscreteSpectrum::of(const Eigen::Ref<const Eigen::MatrixXd>& values) const {
  detail::require(values.cols() == nodes(), "DiscreteSpectrum::of", "values.cols()",
                  "equal to the grid size " + std::to_string(nodes()), values.cols());
  const Eigen::MatrixXd node_values = values.transpose();  // M × Q: the product's right factor
  Eigen::MatrixXd spectrum(basis_.size(), values.rows());
  multiply_in_term_order(weighted_basis_, node_values, spectrum);
  return spectrum;
}

Expansion project(const PolynomialBasis& basis, const Grid& grid, const Eigen::Ref<const Eigen::MatrixXd>& values) {
  return Expansion(basis, DiscreteSpectrum(basis, grid).of(values));
}

}  // namespace hps::chaos
