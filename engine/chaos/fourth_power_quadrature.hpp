#pragma once

// The quadrature behind an expansion's skewness and kurtosis: a rule exact
// for the fourth power of every polynomial in the basis' span (see
// Expansion::higher_moments for the choice), with the basis tabulated at its
// nodes once, so that moments() of many blocks of outputs — from several
// threads at once — share it.

#include <Eigen/Core>
#include <vector>

#include "hps/chaos/basis_samples.hpp"
#include "hps/chaos/expansion.hpp"
#include "hps/chaos/grid.hpp"
#include "hps/chaos/polynomial_basis.hpp"

namespace hps::chaos {

class FourthPowerQuadrature {
 public:
  explicit FourthPowerQuadrature(PolynomialBasis basis);
  // Whether the rule is of a size to build: the tensor rule while it has at
  // most Expansion::max_tensor_moment_nodes nodes, else the Smolyak rule
  // while the total-degree set of its level, C(d + 2P, d), has at most
  // max_sparse_moment_terms members (its node count is a multiple of that;
  // in many dimensions it outgrows any memory). Otherwise the moments are
  // sampled (sampled_moments.hpp).
  static constexpr double max_sparse_moment_terms = 5000;
  static bool fits(const PolynomialBasis& basis);
  // The tabulated blocks refer to basis_: neither copied nor moved.
  FourthPowerQuadrature(const FourthPowerQuadrature&) = delete;
  FourthPowerQuadrature& operator=(const FourthPowerQuadrature&) = delete;

  const Grid& rule() const { return rule_; }

  // Skewness and kurtosis of an expansion on this basis. The surrogate at the
  // nodes is BasisSamples' product and the sums run over the nodes in their
  // order, so each output's moments are the same bits whatever the other
  // outputs of the expansion, the machine or the thread.
  HigherMoments moments(const Expansion& expansion) const;

 private:
  PolynomialBasis basis_;
  Grid rule_;
  bool sparse_ = false;
  std::vector<BasisSamples> blocks_;  // the basis at consecutive blocks of the rule's nodes
};

}  // namespace hps::chaos
