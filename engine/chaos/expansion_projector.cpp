#include "hps/chaos/expansion_projector.hpp"

#include <string>

#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {

ExpansionProjector::ExpansionProjector(PolynomialBasis basis, int outputs)
    : basis_(std::move(basis)),
      workspace_(basis_.make_workspace()),
      phi_(basis_.size()),
      coefficients_(Eigen::MatrixXd::Zero(basis_.size(), outputs)) {
  detail::require(outputs >= 1, "ExpansionProjector", "outputs", ">= 1", outputs);
}

void ExpansionProjector::add(const Eigen::Ref<const Eigen::VectorXd>& xi, double weight,
                             const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (y.size() != coefficients_.cols())
    detail::throw_invalid("ExpansionProjector::add", "y.size()",
                          "equal to outputs = " + std::to_string(coefficients_.cols()), y.size());
  basis_.evaluate(xi, phi_, workspace_);
  // Column by column (contiguous axpy): an outer-product expression may
  // evaluate its factor into a temporary, and this must not allocate.
  for (Eigen::Index q = 0; q < coefficients_.cols(); ++q)
    coefficients_.col(q) += (weight * y[q]) * phi_;
  ++samples_;
  weight_sum_ += weight;
}

Expansion ExpansionProjector::expansion() const { return Expansion(basis_, coefficients_); }

Expansion project(const PolynomialBasis& basis, const Grid& grid, const Eigen::MatrixXd& values) {
  detail::require(values.cols() == grid.size(), "project", "values.cols()",
                  "equal to the grid size " + std::to_string(grid.size()), values.cols());
  ExpansionProjector projector(basis, static_cast<int>(values.rows()));
  for (int j = 0; j < grid.size(); ++j)
    projector.add(grid.nodes.col(j), grid.weights[j], values.col(j));
  return projector.expansion();
}

}  // namespace hps::chaos
