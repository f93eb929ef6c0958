// The per-sample paths (basis evaluation with a workspace, streaming
// projection) must not touch the heap: the gPC reducer calls them once per
// sample. This executable's link wraps malloc, realloc and operator new /
// new[] (-Wl,--wrap=..., see CMakeLists.txt) for every object linked
// statically — the test and libhps_engine.a — so the counter sees Eigen's
// std::malloc and any container's operator new inside the engine. Works
// under ASan too: the __real_ functions are then ASan's.

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "hps/chaos/expansion_projector.hpp"
#include "hps/chaos/polynomial_basis.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __real__Znwm(std::size_t size);  // operator new(std::size_t)
void* __real__Znam(std::size_t size);  // operator new[](std::size_t)
void* __wrap_malloc(std::size_t size) {
  ++allocations;
  return __real_malloc(size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  ++allocations;
  return __real_realloc(p, size);
}
void* __wrap__Znwm(std::size_t size) {
  ++allocations;
  return __real__Znwm(size);
}
void* __wrap__Znam(std::size_t size) {
  ++allocations;
  return __real__Znam(size);
}
}

namespace hps::chaos {
namespace {

TEST(NoAllocation, BasisEvaluateWithWorkspaceAndProjectorAdd) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::legendre(), Germ::laguerre(1)};
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(3, 6));
  PolynomialBasis::Workspace workspace = basis.make_workspace();
  Eigen::VectorXd phi(basis.size());
  const Eigen::Vector3d xi(0.3, -0.7, 1.9);
  Eigen::MatrixXd nodes = Eigen::MatrixXd::Random(3, 10);
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(242, 0, 1);  // a CSTR trajectory's size
  ExpansionProjector projector(basis, static_cast<int>(y.size()));

  const long before = allocations.load();
  basis.evaluate(xi, phi, workspace);
  for (int j = 0; j < nodes.cols(); ++j) {
    basis.evaluate(nodes.col(j), phi, workspace);  // a column binds without a copy
    projector.add(nodes.col(j), 0.1, y);
  }
  EXPECT_EQ(allocations.load() - before, 0);

  // The counter is live: the convenience overload does allocate.
  basis.evaluate(xi, phi);
  EXPECT_GT(allocations.load() - before, 0);
}

}  // namespace
}  // namespace hps::chaos
