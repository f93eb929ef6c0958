#pragma once

// A multivariate orthonormal polynomial basis Φ_k(ξ) = Π_i Φ^{(i)}_{α_ki}(ξ_i):
// one germ per dimension and a multi-index set choosing the terms.

#include <Eigen/Core>
#include <vector>

#include "hps/chaos/germ.hpp"
#include "hps/chaos/multi_index_set.hpp"

namespace hps::chaos {

class PolynomialBasis {
 public:
  // Scratch space for evaluate(): the univariate values of every dimension.
  // Make one per thread with make_workspace() and reuse it.
  struct Workspace {
    Eigen::MatrixXd univariate;  // (max degree + 1) × dim
  };

  // germs.size() must equal indices.dim().
  PolynomialBasis(std::vector<Germ> germs, MultiIndexSet indices);

  int size() const { return indices_.size(); }
  int dim() const { return indices_.dim(); }
  const std::vector<Germ>& germs() const { return germs_; }
  const MultiIndexSet& indices() const { return indices_; }

  Workspace make_workspace() const;

  // phi(k) = Φ_k(xi); xi.size() == dim(), phi.size() == size(). Does not
  // allocate (a reducer calls it once per sample).
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> phi,
                Workspace& workspace) const;
  // Convenience form that allocates its own workspace.
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> phi) const;

 private:
  std::vector<Germ> germs_;
  MultiIndexSet indices_;
  std::vector<int> max_degree_;  // per dimension
  int table_rows_ = 0;           // max over max_degree_, plus one
};

}  // namespace hps::chaos
