// solve() must not allocate once the solver is constructed. Every heap
// allocation of the process is counted: malloc itself is interposed (glibc
// supports replacing it), or, under AddressSanitizer, which owns malloc,
// the sanitizer's allocation hook counts instead. This catches Eigen's
// temporaries (std::malloc) as well as operator new.

#include "engine/mpc/qp/qp.hpp"
#include "tests/mpc/qp/mpc_like_qp.hpp"
#include "tests/mpc/qp/reference_qp.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <random>

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
void count_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// From the sanitizer runtime (sanitizer/allocator_interface.h, which GCC's
// packages do not install).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t),
    void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) { count_allocation(); }
void on_free(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t size) {
  count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  count_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  count_allocation();
  return __libc_realloc(pointer, size);
}
void free(void* pointer) { __libc_free(pointer); }
}
#endif

namespace hps::mpc::qp {
namespace {

class CountAllocations {
 public:
  CountAllocations() {
    g_allocations = 0;
    g_counting = true;
  }
  ~CountAllocations() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

TEST(QpAllocation, TheCounterSeesEigenAndNew) {
#if defined(__SANITIZE_ADDRESS__)
  ASSERT_NE(g_hooks_installed, 0);
#endif
  // Guards the test itself: if the counter were blind, the tests below would pass vacuously.
  CountAllocations counter;
  Eigen::VectorXd v(100);
  auto* p = new int[10];
  delete[] p;
  v.resize(1000);
  EXPECT_GE(counter.count(), 2);
}

void expect_no_allocation(const QpProblem& problem, const std::vector<QpProblem>& others) {
  InteriorPointSolver solver(problem.dimensions());
  QpSolution solution(problem.dimensions());
  QpSummary summary;
  for (const bool blocks : {true, false}) {
    for (const WarmStart warm : {WarmStart::None, WarmStart::Primal, WarmStart::PrimalDual}) {
      QpOptions options;
      options.use_block_structure = blocks;
      options.warm_start = WarmStart::None;
      options.validate_input = false;  // validate() builds temporaries; it is a debugging aid
      summary = solver.solve(options, problem, &solution);  // first solve may touch anything
      ASSERT_TRUE(summary.solved()) << summary.full_report();
      options.warm_start = warm;
      long allocations = 0;
      int solved = 0;
      {
        CountAllocations counter;
        for (int repeat = 0; repeat < 3; ++repeat) {
          for (const QpProblem& other : others) {
            summary = solver.solve(options, other, &solution);
            solved += summary.solved() ? 1 : 0;
          }
        }
        allocations = counter.count();
      }
      EXPECT_EQ(allocations, 0) << "blocks " << blocks << " warm " << static_cast<int>(warm);
      EXPECT_EQ(solved, 3 * static_cast<int>(others.size()));
    }
  }
}

TEST(QpAllocation, RepeatedMpcSolvesAllocateNothing) {
  std::mt19937_64 rng(12);
  for (const auto& mpc : {testing::cstr_case(), testing::vdp_case()}) {
    const QpProblem base = testing::mpc_qp(mpc, rng, 0.05);
    std::vector<QpProblem> others;
    for (int i = 0; i < 4; ++i) others.push_back(testing::mpc_qp(mpc, rng, 0.05));
    expect_no_allocation(base, others);
  }
}

TEST(QpAllocation, InfeasibleAndUnboundedSolvesAllocateNothing) {
  QpProblem infeasible(QpDimensions{2, 1, 0, {1, 1}});
  infeasible.H.setIdentity();
  infeasible.A << 1, 1;
  infeasible.b << 3;
  infeasible.lower.setZero();
  infeasible.upper.setOnes();
  QpProblem unbounded(QpDimensions{2, 1, 0, {1, 1}});
  unbounded.H(1, 1) = 1.0;
  unbounded.g << -1, 0;
  unbounded.A << 0, 1;
  unbounded.b << 1;
  InteriorPointSolver solver(infeasible.dimensions());
  QpSolution solution(infeasible.dimensions());
  QpOptions options;
  options.validate_input = false;
  solver.solve(options, infeasible, &solution);
  CountAllocations counter;
  EXPECT_EQ(solver.solve(options, infeasible, &solution).status, QpStatus::Infeasible);
  EXPECT_EQ(solver.solve(options, unbounded, &solution).status, QpStatus::Unbounded);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace hps::mpc::qp
