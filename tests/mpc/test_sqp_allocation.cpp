// The SQP's MPC step must not allocate once a worker's controller exists
// (SqpBackend and MpcController::solve with the SQP). Every heap allocation
// of the process is counted, as in tests/mpc/qp/test_allocation.cpp: malloc
// is interposed, or under AddressSanitizer its allocation hook counts.

#include "engine/mpc/mpc_controller.hpp"
#include "engine/mpc/plant.hpp"
#include "engine/mpc/sqp_backend.hpp"
#include "engine/mpc/sqp_qp_polish.hpp"
#include "models/cstr.hpp"
#include "models/van_der_pol.hpp"
#include "tests/support/paper_problems.hpp"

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

namespace hps::mpc {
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

TEST(SqpAllocation, TheCounterSeesEigenAndNew) {
#if defined(__SANITIZE_ADDRESS__)
  ASSERT_NE(g_hooks_installed, 0);
#endif
  CountAllocations counter;
  Eigen::VectorXd v(100);
  auto* p = new int[10];
  delete[] p;
  v.resize(1000);
  EXPECT_GE(counter.count(), 2);
}

MpcOptions sqp_options() {
  MpcOptions o;
  o.solver = SolverKind::Sqp;
  o.sqp.qp.validate_input = false;  // validate() builds temporaries (on by default without NDEBUG)
  return o;
}

class SqpAllocation : public ::testing::TestWithParam<bool> {};

TEST_P(SqpAllocation, ClosedLoopStepsAllocateNothing) {
  const bool cstr = GetParam();
  const auto model = cstr ? testing::cstr_model() : testing::vdp_model();
  const MpcProblem problem = cstr ? testing::cstr_problem() : testing::vdp_problem();
  const Eigen::VectorXd theta = model->info().nominal_parameters;
  MpcController controller(model, problem, sqp_options());
  controller.reset(theta, design_terminal(*model, theta, problem));
  Plant plant(model, 1e-12);
  Eigen::VectorXd x = problem.initial_state;
  // The first steps may size what is sized on first use (the tail
  // integrator's buffers); from then on nothing may allocate.
  long allocations = 0;
  int qp_iterations = 0;
  for (int k = 0; k <= problem.steps(); ++k) {
    MpcStepStats stats;
    {
      CountAllocations counter;
      stats = controller.solve(k, problem.time_of_step(k), x);
      if (k >= 2) allocations += counter.count();
    }
    ASSERT_TRUE(stats.converged) << k;
    ASSERT_FALSE(stats.fell_back) << k;  // SLSQP (NLopt) would allocate
    qp_iterations += stats.qp_iterations;
    plant.advance(x, controller.first_input(), theta, problem.sample_time);
  }
  EXPECT_GT(qp_iterations, 0);
  EXPECT_EQ(allocations, 0);
}

TEST_P(SqpAllocation, ColdBackendSolvesAllocateNothing) {
  const bool cstr = GetParam();
  const auto model = cstr ? testing::cstr_model() : testing::vdp_model();
  const MpcProblem problem = cstr ? testing::cstr_problem() : testing::vdp_problem();
  const Eigen::VectorXd theta = model->info().nominal_parameters;
  LglTranscription nlp(model, problem);
  nlp.set_parameters(theta, design_terminal(*model, theta, problem));
  nlp.set_initial_state(problem.initial_state);
  SqpBackend backend(nlp, sqp_options());
  Eigen::VectorXd z = 0.5 * (nlp.lower_bounds() + nlp.upper_bounds()), start = z;
  NlpMultipliers multipliers(nlp.defect_count(), nlp.variable_count());
  BackendResult result;
  {
    CountAllocations counter;
    result = backend.solve(nlp, z, multipliers);
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_TRUE(result.stopped_normally) << result.message;
  EXPECT_FALSE(result.fell_back);
}

TEST(SqpAllocation, QpPolishAllocatesNothing) {
  // A degenerate QP (z0 on its bound with a zero multiplier), as in
  // test_sqp_parts.cpp.
  qp::QpProblem p(qp::QpDimensions{4, 1, 1, {}});
  p.H.setIdentity();
  p.g = -Eigen::Vector4d(-1.0, 0.5, 2.0, 0.0);
  p.A << 0.0, 1.0, 0.0, 1.0;
  p.b << 1.0;
  p.C << 0.0, 1.0, 0.0, 0.0;
  p.d << 0.75;
  p.lower.setConstant(-1.0);
  p.upper.setConstant(1.0);
  qp::InteriorPointSolver solver(p.dimensions());
  qp::QpSolution s(p.dimensions());
  qp::QpOptions options;
  options.validate_input = false;
  ASSERT_TRUE(solver.solve(options, p, &s).usable());
  QpPolish polish(p.dimensions());
  bool polished = false;
  {
    CountAllocations counter;
    polished = polish.polish(p, &s, 1e-9);
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_TRUE(polished);
}

INSTANTIATE_TEST_SUITE_P(BothScenarios, SqpAllocation, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Cstr" : "VanDerPol"; });

}  // namespace
}  // namespace hps::mpc
