#pragma once

// The spectral projection over a grid: a_k = Σ_j β_j y_j Φ_k(ξ_j) for every
// output at once, as a product of the weighted basis matrix with the node
// values.

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/grid.hpp"
#include "hps/chaos/polynomial_basis.hpp"

namespace hps::chaos {

// The discrete spectrum of outputs over one grid: the weighted basis matrix
// is built once, then of() projects any block of outputs — from several
// threads at once.
class DiscreteSpectrum {
 public:
  DiscreteSpectrum(PolynomialBasis basis, const Grid& grid);

  const PolynomialBasis& basis() const { return basis_; }
  Eigen::Index nodes() const { return weighted_basis_.cols(); }

  // s(k, q) = Σ_j β_j Φ_k(ξ_j) y(q, j), terms × Q; values is Q × M, column j
  // the outputs at grid node j. Each entry is summed over the nodes in their
  // order with a separate multiply and add (multiply_in_term_order), so an
  // output's coefficients are the same bits whatever the other rows of
  // values, the machine or the thread.
  Eigen::MatrixXd of(const Eigen::Ref<const Eigen::MatrixXd>& values) const;

 private:
  PolynomialBasis basis_;
  Eigen::MatrixXd weighted_basis_;  // terms × M, column j = β_j Φ(ξ_j)
};

// The expansion with the coefficients DiscreteSpectrum(basis, grid).of(values).
Expansion project(const PolynomialBasis& basis, const Grid& grid, const Eigen::Ref<const Eigen::MatrixXd>& values);

}  // namespace hps::chaos
