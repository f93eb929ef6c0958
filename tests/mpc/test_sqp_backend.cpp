// The SQP backend in the MPC loop: the same answers as SLSQP, KKT points,
// and its fallback to SLSQP.

#include <gtest/gtest.h>

#include <cstdio>

#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/mpc_controller.hpp"
#include "hps/mpc/plant.hpp"
#include "hps/mpc/slsqp/slsqp_backend.hpp"
#include "hps/mpc/sqp/sqp_backend.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/van_der_pol.hpp"
#include "tests/support/paper_problems.hpp"

namespace hps::mpc {
namespace {

struct Loop {
  const char* name;
  std::shared_ptr<const Model> model;
  MpcProblem problem;
  Eigen::VectorXd theta;
};

// Nominal and ±3σ (CSTR: both parameters; Van der Pol: A at its ends, B at
// 0 and 0.6, beyond the 20-point grid's largest node 0.57).
Loop loop_case(bool cstr, int sigma) {
  if (cstr) {
    return {"cstr", testing::cstr_model(), testing::cstr_problem(),
            Eigen::Vector2d(7.2e10 + sigma * 3.6e9, -4.78e4 + sigma * 2390.0)};
  }
  return {"vdp", testing::vdp_model(), testing::vdp_problem(),
          Eigen::Vector2d(0.01 * sigma / 3.0, sigma > 0 ? 0.6 : (sigma < 0 ? 0.0 : 0.1))};
}

MpcOptions sqp_options() {
  MpcOptions o;
  o.solver = SolverKind::Sqp;
  return o;
}

// SLSQP as tight as it gets on NLopt 2.7.1: its cost test at 1e-14, rows at
// 1e-11, no stall stop. (A whole closed loop at these settings fails near the
// target, where ftol_rel meets rounding; here every step starts afresh.)
MpcOptions slsqp_mpc_options() {
  MpcOptions o;
  o.solver = SolverKind::Slsqp;
  return o;
}

MpcOptions tight_slsqp_options() {
  MpcOptions o = slsqp_mpc_options();
  o.relative_cost_tolerance = 1e-14;
  o.constraint_tolerance = 1e-11;
  o.stall_step_tolerance = 0.0;
  o.max_iterations = 1000;
  return o;
}

// First-order optimality at the controller's accepted point, computed here
// from the NLP's functions (not with the backend's own residuals).
void expect_kkt_point(LglTranscription& nlp, const Eigen::VectorXd& z, const NlpMultipliers& m, const char* name,
                      int step) {
  Eigen::VectorXd gradient, terminal_gradient, defects(nlp.defect_count());
  Eigen::MatrixXd jacobian;
  nlp.cost(z, &gradient);
  nlp.defects(z, defects, &jacobian);
  const double terminal = nlp.terminal_constraint(z, &terminal_gradient);
  const Eigen::VectorXd stationarity = gradient + jacobian.transpose() * m.defects + m.terminal * terminal_gradient -
                                       m.bound_lower + m.bound_upper;
  EXPECT_LT(stationarity.lpNorm<Eigen::Infinity>(), 1e-9 * std::max(1.0, gradient.lpNorm<Eigen::Infinity>()))
      << name << " step " << step;
  EXPECT_LT(defects.lpNorm<Eigen::Infinity>(), 1e-9) << name << " step " << step;
  EXPECT_LT(terminal, 1e-9) << name << " step " << step;
  EXPECT_TRUE((z.array() >= nlp.lower_bounds().array()).all() && (z.array() <= nlp.upper_bounds().array()).all());
  EXPECT_GE(m.terminal, 0.0);
  EXPECT_GE(m.bound_lower.minCoeff(), 0.0);
  EXPECT_GE(m.bound_upper.minCoeff(), 0.0);
  EXPECT_LT(std::abs(m.terminal * terminal), 1e-9) << name << " step " << step;
  EXPECT_LT(m.bound_lower.cwiseProduct(z - nlp.lower_bounds()).cwiseAbs().maxCoeff(), 1e-9) << name << " step " << step;
  EXPECT_LT(m.bound_upper.cwiseProduct(nlp.upper_bounds() - z).cwiseAbs().maxCoeff(), 1e-9) << name << " step " << step;
}

class SqpLoops : public ::testing::TestWithParam<std::tuple<bool, int>> {};

// At every step of the closed loop driven by the SQP, a tight SLSQP solves
// the same problem (same measured x(t), same θ) from the same start (the
// SQP controller's shifted previous solution) and must find the same scaled
// z to 1e-6. The SQP's point must be a KKT point. (At default settings SLSQP
// is only accurate to ~1e-3 in scaled z on the CSTR: its test is on the
// cost, and u1 at the last node has a curvature of only ~3e-4.)
TEST_P(SqpLoops, EveryStepEqualsTightSlsqpAndIsAKktPoint) {
  const auto [cstr, sigma] = GetParam();
  const Loop c = loop_case(cstr, sigma);
  MpcController sqp(c.model, c.problem, sqp_options());
  const TerminalIngredients terminal = design_terminal(*c.model, c.theta, c.problem);
  sqp.reset(c.theta, terminal);
  LglTranscription nlp(c.model, c.problem);
  nlp.set_parameters(c.theta, terminal);
  SlsqpBackend slsqp(nlp, slsqp_options(tight_slsqp_options()));
  NlpMultipliers unused(nlp.defect_count(), nlp.variable_count());
  Plant plant(c.model, 1e-12);
  Eigen::VectorXd x = c.problem.initial_state, z(nlp.variable_count()), previous(nlp.variable_count());
  double largest = 0.0;
  int largest_step = 0, sqp_iterations = 0, slsqp_iterations = 0, slsqp_capped = 0;
  for (int k = 0; k <= c.problem.steps(); ++k) {
    const MpcStepStats a = sqp.solve(k, c.problem.time_of_step(k), x);
    ASSERT_TRUE(a.converged) << c.name << " step " << k << ": " << a.message;
    EXPECT_FALSE(a.fell_back) << c.name << " step " << k;
    expect_kkt_point(sqp.transcription(), sqp.solution(), sqp.multipliers(), c.name, k);
    nlp.set_initial_state(x);
    z = sqp.last_start();
    BackendResult b = slsqp.solve(nlp, z, unused);
    int evaluations = b.iterations;
    // SLSQP stops when its cost stops changing, which along a weakly curved
    // direction can be well short of the optimum, or stalls with its
    // quasi-Newton matrix worn out (roundoff limited): restarted from where
    // it stopped, with a fresh matrix, it goes on. Its answer is where a
    // restart no longer moves it.
    for (int restart = 0; restart < 10 && b.accept_if_feasible; ++restart) {
      previous = z;
      b = slsqp.solve(nlp, z, unused);
      evaluations += b.iterations;
      if ((z - previous).cwiseAbs().maxCoeff() < 1e-9) break;
    }
    // Near the target the cost is ~1e-17 and a relative cost test of 1e-14
    // cannot be met: SLSQP then runs to its cap, at a feasible point.
    slsqp_capped += !b.accept_if_feasible;
    ASSERT_LT(nlp.violation(z).max(), 1e-6) << c.name << " step " << k << ": " << b.message << " evaluations " << evaluations;
    const double difference = (sqp.solution() - z).cwiseAbs().maxCoeff();
    EXPECT_LT(difference, 1e-6) << c.name << " step " << k << " (SLSQP: " << b.message << ")";
    if (difference > largest) largest = difference, largest_step = k;
    sqp_iterations += a.iterations;
    slsqp_iterations += evaluations;
    if (k < c.problem.steps()) plant.advance(x, sqp.first_input(), c.theta, c.problem.sample_time);
  }
  std::printf("  %s %+d sigma: max scaled |z_sqp - z_slsqp| = %.1e (step %d); iterations per step: SQP %.2f, tight "
              "SLSQP %.1f (%d steps at its cap)\n",
              c.name, sigma, largest, largest_step, sqp_iterations / (c.problem.steps() + 1.0),
              slsqp_iterations / (c.problem.steps() + 1.0), slsqp_capped);
}

INSTANTIATE_TEST_SUITE_P(NominalAndThreeSigma, SqpLoops,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(0, -3, 3)), [](const auto& info) {
                           const int sigma = std::get<1>(info.param);
                           return std::string(std::get<0>(info.param) ? "cstr" : "vdp") +
                                  (sigma == 0 ? "_nominal" : sigma < 0 ? "_minus3sigma" : "_plus3sigma");
                         });

TEST(SqpBackend, MultipliersAreKeptPerSampleAndZeroFromSlsqp) {
  const Loop c = loop_case(true, 0);
  MpcController sqp(c.model, c.problem, sqp_options()), slsqp(c.model, c.problem, slsqp_mpc_options());
  const TerminalIngredients terminal = design_terminal(*c.model, c.theta, c.problem);
  for (MpcController* controller : {&sqp, &slsqp}) {
    controller->reset(c.theta, terminal);
    ASSERT_TRUE(controller->solve(0, 0.0, c.problem.initial_state).converged);
  }
  // u1 saturates at step 0: its lower bound carries a multiplier.
  EXPECT_GT(sqp.multipliers().bound_lower(sqp.transcription().input_offset(0)), 0.0);
  EXPECT_GT(sqp.multipliers().defects.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(slsqp.multipliers().defects.cwiseAbs().maxCoeff(), 0.0);
  sqp.reset(c.theta, terminal);
  EXPECT_EQ(sqp.multipliers().defects.cwiseAbs().maxCoeff(), 0.0);
}

TEST(SqpBackend, FailedStepsFallBackToSlsqpAndAreCounted) {
  // One SQP iteration is not enough for the transient steps: those fall back,
  // the rest converge within one.
  const Loop c = loop_case(true, 0);
  MpcOptions options = sqp_options();
  options.sqp.max_iterations = 1;
  ClosedLoop loop(c.model, c.problem, options);
  const ClosedLoopResult r = loop.run(c.theta);
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_GT(r.summary.fallbacks(), 0);
  EXPECT_LT(r.summary.fallbacks(), r.summary.solves());
  for (const MpcStepStats& s : r.summary.steps) {
    if (!s.fell_back) continue;
    EXPECT_TRUE(s.converged);
    EXPECT_GT(s.iterations, 1);  // the SQP iteration and SLSQP's evaluations
    EXPECT_EQ(std::string(s.message).find("KKT"), std::string::npos) << s.message;  // SLSQP's message
  }
  EXPECT_NE(r.summary.brief_report().find("fell back to SLSQP"), std::string::npos);
  // Without the fallback the same steps fail: retried cold, then recorded.
  options.sqp.fall_back_to_slsqp = false;
  ClosedLoop strict(c.model, c.problem, options);
  const ClosedLoopResult f = strict.run(c.theta);
  EXPECT_TRUE(f.failed);
  EXPECT_EQ(f.failed_step, 0);
  EXPECT_TRUE(f.summary.steps.back().retried || !f.summary.steps.back().warm_started);
  EXPECT_NE(f.failure.find("SQP iteration cap reached"), std::string::npos) << f.failure;
}

// At 48 LGL nodes the working-set systems are so conditioned that a step of
// iterative refinement gains only a few digits: the active-set method must
// still reach the SQP's QP tolerance itself, so that no QP of the loop goes
// to the interior-point method. Each step's NLP is solved again by a
// backend of its own from the controller's start (its shifted previous
// solution) and the multipliers the controller accepted one step before.
TEST(SqpBackend, LongHorizonQpsStayWithTheActiveSetMethod) {
  const auto model = testing::vdp_model();
  MpcProblem problem = testing::vdp_problem();
  problem.nodes = 48;
  const Eigen::VectorXd theta = model->info().nominal_parameters;
  const TerminalIngredients terminal = design_terminal(*model, theta, problem);
  MpcController controller(model, problem, sqp_options());
  controller.reset(theta, terminal);
  LglTranscription nlp(model, problem);
  nlp.set_parameters(theta, terminal);
  SqpBackend backend(nlp, sqp_options().sqp);
  NlpMultipliers multipliers(nlp.defect_count(), nlp.variable_count());
  Plant plant(model, 1e-12);
  Eigen::VectorXd x = problem.initial_state;
  int qps = 0, active_set_qps = 0;
  for (int k = 0; k <= problem.steps(); ++k) {
    const MpcStepStats stats = controller.solve(k, problem.time_of_step(k), x);
    ASSERT_TRUE(stats.converged) << k;
    nlp.set_initial_state(x);
    Eigen::VectorXd z = controller.last_start();
    const BackendResult result = backend.solve(nlp, z, multipliers);
    ASSERT_TRUE(result.stopped_normally) << k << ": " << result.message;
    qps += result.iterations;
    active_set_qps += backend.active_set_qps();
    multipliers = controller.multipliers();
    plant.advance(x, controller.first_input(), theta, problem.sample_time);
  }
  EXPECT_GT(qps, problem.steps());
  EXPECT_EQ(active_set_qps, qps);
}

TEST(SolverPlan, FollowsTheSolverAndTheFallbackSetting) {
  MpcOptions options;
  EXPECT_EQ(solver_plan(options), SolverPlan::SqpThenSlsqp);
  options.sqp.fall_back_to_slsqp = false;
  EXPECT_EQ(solver_plan(options), SolverPlan::Sqp);
  options.solver = SolverKind::Slsqp;
  EXPECT_EQ(solver_plan(options), SolverPlan::Slsqp);
  options.sqp.fall_back_to_slsqp = true;
  EXPECT_EQ(solver_plan(options), SolverPlan::Slsqp);
}

TEST(SolverPlan, SlsqpSettingsAreTheControllersOwn) {
  MpcOptions options;
  options.relative_cost_tolerance = 1e-11;
  options.relative_step_tolerance = 1e-6;
  options.constraint_tolerance = 1e-8;
  options.stall_step_tolerance = 2e-8;
  options.max_iterations = 77;
  const SlsqpOptions s = slsqp_options(options);
  EXPECT_EQ(s.relative_cost_tolerance, 1e-11);
  EXPECT_EQ(s.relative_step_tolerance, 1e-6);
  EXPECT_EQ(s.constraint_tolerance, 1e-8);
  EXPECT_EQ(s.stall_step_tolerance, 2e-8);
  EXPECT_EQ(s.max_iterations, 77);
}

}  // namespace
}  // namespace hps::mpc
