#pragma once

// Streaming spectral projection: a_k = Σ_j β_j y_j Φ_k(ξ_j), one sample at a
// time, in call order. The gPC reducer feeds it the collocation runs in
// sample-index order, so the coefficients do not depend on the thread count.

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/grid.hpp"
#include "hps/chaos/polynomial_basis.hpp"

namespace hps::chaos {

class ExpansionProjector {
 public:
  ExpansionProjector(PolynomialBasis basis, int outputs);

  // a_k += weight · y · Φ_k(xi) for every k; xi.size() == basis.dim(),
  // y.size() == outputs. Does not allocate.
  void add(const Eigen::Ref<const Eigen::VectorXd>& xi, double weight,
           const Eigen::Ref<const Eigen::VectorXd>& y);

  int samples() const { return samples_; }           // add() calls so far
  double weight_sum() const { return weight_sum_; }  // Σ β_j so far (1 for a whole grid)
  Expansion expansion() const;

 private:
  PolynomialBasis basis_;
  PolynomialBasis::Workspace workspace_;
  Eigen::VectorXd phi_;
  Eigen::MatrixXd coefficients_;  // L × Q
  int samples_ = 0;
  double weight_sum_ = 0;
};

// The projection over a whole grid; values is Q × M, column j the outputs at
// grid node j. Feeds an ExpansionProjector node by node, so it gives the
// same coefficients bit for bit.
Expansion project(const PolynomialBasis& basis, const Grid& grid, const Eigen::MatrixXd& values);

}  // namespace hps::chaos
