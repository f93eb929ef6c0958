// solve() must not allocate once the solver is constructed (every heap
// allocation of the process is counted: tests/support/allocation_counter.hpp).

#include "hps/qp/qp.hpp"
#include "tests/qp/mpc_like_qp.hpp"
#include "tests/qp/reference_qp.hpp"
#include "tests/support/allocation_counter.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hps::qp {
namespace {

using hps::testing::CountAllocations;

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

TEST(QpAllocation, ActiveSetSolvesAllocateNothing) {
  std::mt19937_64 rng(13);
  for (const auto& mpc : {testing::cstr_case(), testing::vdp_case()}) {
    const QpProblem base = testing::mpc_qp(mpc, rng, 0.05);
    std::vector<QpProblem> others;
    for (int i = 0; i < 4; ++i) others.push_back(testing::mpc_qp(mpc, rng, 0.05));
    ActiveSetSolver solver(base.dimensions());
    QpSolution solution(base.dimensions());
    QpOptions options;
    options.validate_input = false;
    ASSERT_TRUE(solver.solve(options, base, &solution).solved());
    for (const WarmStart warm : {WarmStart::None, WarmStart::PrimalDual}) {
      options.warm_start = warm;
      int solved = 0;
      CountAllocations counter;
      for (int repeat = 0; repeat < 3; ++repeat)
        for (const QpProblem& other : others) solved += solver.solve(options, other, &solution).solved() ? 1 : 0;
      EXPECT_EQ(counter.count(), 0) << "warm " << static_cast<int>(warm);
      EXPECT_EQ(solved, 12);
    }
  }
}

}  // namespace
}  // namespace hps::qp
