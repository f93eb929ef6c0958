#include "hps/chaos/polynomial_basis.hpp"

#include <algorithm>
#include <string>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/orthonormal_polynomials.hpp"

namespace hps::chaos {

PolynomialBasis::PolynomialBasis(std::vector<Germ> germs, MultiIndexSet indices)
    : germs_(std::move(germs)), indices_(std::move(indices)) {
  detail::require(
      static_cast<int>(germs_.size()) == indices_.dim(), "PolynomialBasis", "germs.size()",
      "equal to the multi-index dimension " + std::to_string(indices_.dim()), germs_.size());
  for (const Germ& g : germs_) validate(g);
  for (int i = 0; i < dim(); ++i) max_degree_.push_back(indices_.max_degree(i));
  table_rows_ = *std::max_element(max_degree_.begin(), max_degree_.end()) + 1;
}

PolynomialBasis::Workspace PolynomialBasis::make_workspace() const {
  return Workspace{Eigen::MatrixXd(table_rows_, dim())};
}

void PolynomialBasis::evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi,
                               Eigen::Ref<Eigen::VectorXd> phi, Workspace& workspace) const {
  // Checked by hand (not with require()) so that no message is built unless
  // something is wrong: this is the per-sample hot path.
  if (xi.size() != dim())
    detail::throw_invalid("PolynomialBasis::evaluate", "xi.size()",
                          "equal to dim() = " + std::to_string(dim()), xi.size());
  if (phi.size() != size())
    detail::throw_invalid("PolynomialBasis::evaluate", "phi.size()",
                          "equal to size() = " + std::to_string(size()), phi.size());
  Eigen::MatrixXd& table = workspace.univariate;
  // A workspace made for another basis is resized once, then reused.
  if (table.rows() < table_rows_ || table.cols() != dim()) table.resize(table_rows_, dim());

  for (int i = 0; i < dim(); ++i) {
    const int p = max_degree_[static_cast<std::size_t>(i)];
    orthonormal_values(germs_[static_cast<std::size_t>(i)], xi[i], p, table.col(i).head(p + 1));
  }
  const MultiIndexSet::IndexMatrix& alpha = indices_.indices();
  for (int k = 0; k < size(); ++k) {
    double value = 1;
    for (int i = 0; i < dim(); ++i) value *= table(alpha(k, i), i);
    phi[k] = value;
  }
}

void PolynomialBasis::evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi,
                               Eigen::Ref<Eigen::VectorXd> phi) const {
  Workspace workspace = make_workspace();
  evaluate(xi, phi, workspace);
}

}  // namespace hps::chaos
