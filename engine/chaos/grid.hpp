#pragma once

// Multi-dimensional quadrature grids in germ coordinates, and their tensor
// product construction. Sparse (Smolyak) grids are in smolyak_grid.hpp.

#include <Eigen/Core>
#include <vector>

#include "hps/chaos/germ.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {

// One column per node: nodes(i, j) is germ coordinate i of node j.
// Weights sum to 1 (they integrate against the product of the germs'
// probability measures); they may be negative for Smolyak grids.
struct Grid {
  Eigen::MatrixXd nodes;
  Eigen::VectorXd weights;

  int dim() const { return static_cast<int>(nodes.rows()); }
  int size() const { return static_cast<int>(nodes.cols()); }
};

// Full tensor product of 1-D rules (one per dimension, sizes may differ).
// Node order: the first dimension varies fastest, so node j has 1-D indices
// j = i_0 + n_0 (i_1 + n_1 (i_2 + ...)).
Grid tensor_grid(const std::vector<QuadratureRule>& rules);

// Tensor product of Gauss rules, points[i] nodes for germ i.
Grid tensor_grid(const std::vector<Germ>& germs, const std::vector<int>& points);

}  // namespace hps::chaos
