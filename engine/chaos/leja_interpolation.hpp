#pragma once

// Polynomial interpolation on a downward-closed multi-index set of Leja
// points, the one construction behind every nested hps grid (tensor,
// Smolyak and dimension-adaptive).
//
// The node of multi-index α is (x^{(1)}_{α_1}, …, x^{(d)}_{α_d}), x^{(i)} the
// Leja sequence of germ i. For a downward-closed set I (α ∈ I ⇒ α − e_i ∈ I)
// these |I| nodes are unisolvent for span{Φ_α : α ∈ I}, and the interpolant
// there is exactly the sparse-grid (combination technique) interpolant of
// the nested rules (Narayan & Jakeman 2014): one node per index, so a set
// grown by one index costs one closed loop. The interpolant's coefficients
// are an Expansion in the orthonormal basis over I, whose mean is the sparse
// quadrature and whose variance is that of the interpolant.

#include <Eigen/Core>
#include <map>
#include <vector>

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/germ.hpp"
#include "hps/chaos/multi_index_set.hpp"

namespace hps::chaos {

class LejaInterpolation {
 public:
  explicit LejaInterpolation(std::vector<Germ> germs);

  int dim() const { return static_cast<int>(germs_.size()); }
  const std::vector<Germ>& germs() const { return germs_; }

  // The node of α (α.size() == dim(), α_i < leja_max_points).
  Eigen::VectorXd node(const std::vector<int>& alpha) const;
  // dim × |set|: column k is the node of row k of the set.
  Eigen::MatrixXd nodes(const MultiIndexSet& set) const;
  // The interpolant of values (Q × |set|, column k at the node of row k) in
  // the orthonormal basis over the set, which must be downward closed.
  Expansion interpolate(const MultiIndexSet& set, const Eigen::MatrixXd& values) const;
  // Σ_k w_k y_k is the interpolant's mean: the sparse quadrature's weights
  // (sum 1; negative ones occur), by the combination technique of the 1-D
  // rules (stable where the interpolation's linear system is not).
  Eigen::VectorXd quadrature_weights(const MultiIndexSet& set) const;

 private:
  double point(int i, int level) const;
  Eigen::MatrixXd vandermonde(const MultiIndexSet& set) const;

  std::vector<Germ> germs_;
  // Per dimension, the Leja points computed so far (extended on demand;
  // the sequence does not depend on its length, so extending keeps them).
  mutable std::vector<std::vector<double>> points_;
  // Per dimension, the 1-D interpolatory weights of the first n points, by n.
  mutable std::vector<std::map<int, Eigen::VectorXd>> weights_;
};

}  // namespace hps::chaos
