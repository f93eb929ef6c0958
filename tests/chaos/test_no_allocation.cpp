// The per-node path (basis evaluation with a workspace) must not touch the
// heap: the projection and the error estimate call it once per node. Every heap allocation of the process is counted, inside the shared
// engine library too (tests/support/allocation_counter.hpp).

#include <gtest/gtest.h>

#include "hps/chaos/polynomial_basis.hpp"
#include "tests/support/allocation_counter.hpp"

namespace hps::chaos {
namespace {

TEST(NoAllocation, BasisEvaluateWithWorkspace) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::legendre(), Germ::laguerre(1)};
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(3, 6));
  PolynomialBasis::Workspace workspace = basis.make_workspace();
  Eigen::VectorXd phi(basis.size());
  const Eigen::Vector3d xi(0.3, -0.7, 1.9);
  Eigen::MatrixXd nodes = Eigen::MatrixXd::Random(3, 10);

  long allocations = 0;
  {
    const testing::CountAllocations counter;
    basis.evaluate(xi, phi, workspace);
    for (int j = 0; j < nodes.cols(); ++j) {
      basis.evaluate(nodes.col(j), phi, workspace);  // a column binds without a copy
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);

  // The counter sees inside the engine: the convenience overload allocates.
  const testing::CountAllocations counter;
  basis.evaluate(xi, phi);
  EXPECT_GT(counter.count(), 0);
}

}  // namespace
}  // namespace hps::chaos
