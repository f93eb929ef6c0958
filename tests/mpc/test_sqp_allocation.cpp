// The SQP's MPC step must not allocate once a worker's controller exists
// (SqpBackend and MpcController::solve with the SQP), with compiled models
// with a model read from equations (models/cstr_equations.toml), and at the
// shipped larger sizes (models/oscillator_chain_nx20.toml: nx = 20;
// models/vdp_nodes32.toml: N = 32). Every
// heap allocation of the process is counted (tests/support/allocation_counter.hpp).

#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/mpc_controller.hpp"
#include "hps/mpc/plant.hpp"
#include "hps/mpc/sqp/sqp_backend.hpp"
#include "hps/mpc/sqp/sqp_qp_polish.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/van_der_pol.hpp"
#include "tests/mpc/degenerate_qp.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/paper_problems.hpp"
#include "tests/support/shipped_scenarios.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hps::mpc {
namespace {

using testing::CountAllocations;

// The terminal design and the result's buffers: about 70, whatever the step
// count; the LQR gain's sign iteration (the long chain) adds a few per
// Newton step, about 280 in all.
constexpr long kClosedLoopAllocationBound = 100;
constexpr long kLqrClosedLoopAllocationBound = 400;

MpcOptions sqp_options() {
  MpcOptions o;
  o.solver = SolverKind::Sqp;
  o.sqp.qp.validate_input = false;  // validate() builds temporaries (on by default without NDEBUG)
  return o;
}

enum class PlantModel { Cstr, VanDerPol, CstrEquations, LongChain, VanDerPol32 };

const char* shipped_file(PlantModel p) {
  switch (p) {
    case PlantModel::CstrEquations: return "cstr_equations.toml";
    case PlantModel::LongChain: return "oscillator_chain_nx20.toml";
    case PlantModel::VanDerPol32: return "vdp_nodes32.toml";
    default: return nullptr;
  }
}
std::shared_ptr<const Model> model_of(PlantModel p) {
  if (const char* file = shipped_file(p)) return testing::shipped_scenario(file).model;
  return p == PlantModel::Cstr ? testing::cstr_model() : testing::vdp_model();
}
MpcProblem problem_of(PlantModel p) {
  if (const char* file = shipped_file(p)) return testing::shipped_scenario(file).problem;
  return p == PlantModel::Cstr ? testing::cstr_problem() : testing::vdp_problem();
}

class SqpAllocation : public ::testing::TestWithParam<PlantModel> {};

TEST_P(SqpAllocation, ClosedLoopStepsAllocateNothing) {
  const auto model = model_of(GetParam());
  const MpcProblem problem = problem_of(GetParam());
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
  const auto model = model_of(GetParam());
  const MpcProblem problem = problem_of(GetParam());
  const Eigen::VectorXd theta = model->info().nominal_parameters;
  LglTranscription nlp(model, problem);
  nlp.set_parameters(theta, design_terminal(*model, theta, problem));
  nlp.set_initial_state(problem.initial_state);
  SqpBackend backend(nlp, sqp_options().sqp);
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
  const qp::QpProblem p = testing::degenerate_qp();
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

// The plant's integration of one sample interval (Boost.Odeint's dopri5 on
// the worker's own buffers) once it has run.
TEST_P(SqpAllocation, PlantIntervalsAllocateNothing) {
  const auto model = model_of(GetParam());
  const MpcProblem problem = problem_of(GetParam());
  const Eigen::VectorXd theta = model->info().nominal_parameters;
  Plant plant(model, 1e-12);
  Eigen::VectorXd x = problem.initial_state;
  const Eigen::MatrixXd inputs = Eigen::MatrixXd::Zero(model->nu(), 3);
  plant.advance(x, inputs.col(0), theta, problem.sample_time);
  CountAllocations counter;
  plant.advance(x, inputs.col(1), theta, problem.sample_time);
  plant.advance(x, inputs.col(2), theta, problem.sample_time);
  EXPECT_EQ(counter.count(), 0);
}

// What one whole sample (ClosedLoop::run: the terminal design for θ, the
// result's buffers, every step) allocates once the worker's loop exists.
// Printed, so that BENCHMARKS.md can quote it, and bounded, so that it does
// not grow unnoticed.
TEST_P(SqpAllocation, ClosedLoopRunAllocatesLittle) {
  const auto model = model_of(GetParam());
  const MpcProblem problem = problem_of(GetParam());
  ClosedLoop loop(model, problem, sqp_options());
  const Eigen::VectorXd theta = model->info().nominal_parameters;
  ASSERT_FALSE(loop.run(theta).failed);
  long allocations = 0;
  {
    CountAllocations counter;
    const ClosedLoopResult r = loop.run(theta);
    allocations = counter.count();
    ASSERT_FALSE(r.failed);
  }
  std::printf("allocations of one closed loop (%d steps): %ld\n", problem.steps() + 1, allocations);
  EXPECT_LE(allocations, problem.terminal.gain == TerminalGain::Lqr ? kLqrClosedLoopAllocationBound
                                                                    : kClosedLoopAllocationBound);
}

INSTANTIATE_TEST_SUITE_P(Plants, SqpAllocation,
                         ::testing::Values(PlantModel::Cstr, PlantModel::VanDerPol, PlantModel::CstrEquations,
                                           PlantModel::LongChain, PlantModel::VanDerPol32),
                         [](const auto& info) {
                           switch (info.param) {
                             case PlantModel::Cstr: return "Cstr";
                             case PlantModel::VanDerPol: return "VanDerPol";
                             case PlantModel::CstrEquations: return "CstrEquations";
                             case PlantModel::LongChain: return "LongChain";
                             case PlantModel::VanDerPol32: return "VanDerPol32";
                           }
                           return "unknown";
                         });

}  // namespace
}  // namespace hps::mpc
