#include <gtest/gtest.h>

#include <cmath>

#include "hps/mpc/autodiff_model.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/van_der_pol.hpp"
#include "tests/support/paper_problems.hpp"
#include "tests/support/test_models.hpp"

namespace hps::mpc {
namespace {

struct Case {
  const char* name;
  std::shared_ptr<const Model> model;
  MpcProblem problem;
  Eigen::VectorXd theta;
  Eigen::VectorXd other_theta;  // another plausible sample
};

Case cstr_case() {
  return {"cstr", testing::cstr_model(), testing::cstr_problem(), Eigen::Vector2d(7.2e10, -4.78e4),
          Eigen::Vector2d(7.0e10, -4.9e4)};
}
Case vdp_case() {
  return {"vdp", testing::vdp_model(), testing::vdp_problem(), Eigen::Vector2d(0.0, 0.1),
          Eigen::Vector2d(-0.01, 0.5)};
}

void expect_converged_and_feasible(const Case& c, const ClosedLoopResult& r, const MpcOptions& options) {
  ASSERT_FALSE(r.failed) << c.name << ": " << r.failure;
  const MpcProblem& p = c.problem;
  ASSERT_EQ(r.summary.solves(), p.steps() + 1);
  EXPECT_EQ(r.summary.failures(), 0);
  for (const auto& s : r.summary.steps) EXPECT_LE(s.violation, options.feasibility_tolerance) << c.name << " step " << s.step;
  const double slack = 1e-7;
  for (int k = 0; k <= p.steps(); ++k) {
    for (int i = 0; i < r.states.rows(); ++i) {
      EXPECT_GE(r.states(i, k), p.state_lower(i) - slack);
      EXPECT_LE(r.states(i, k), p.state_upper(i) + slack);
    }
    for (int i = 0; i < r.inputs.rows(); ++i) {
      EXPECT_GE(r.inputs(i, k), p.input_lower(i) - slack);
      EXPECT_LE(r.inputs(i, k), p.input_upper(i) + slack);
    }
  }
  // Converged to the target, inputs at the steady input.
  EXPECT_LT(r.states.col(p.steps()).cwiseQuotient(p.state_scale).cwiseAbs().maxCoeff(), 1e-6) << c.name;
  EXPECT_LT((r.inputs.col(p.steps()) - r.terminal.steady_input).cwiseQuotient(p.input_scale).cwiseAbs().maxCoeff(),
            1e-6)
      << c.name;
}

MpcOptions with_solver(SolverKind solver) {
  MpcOptions options;
  options.solver = solver;
  return options;
}

class BothSolvers : public ::testing::TestWithParam<SolverKind> {};

TEST(ClosedLoop, NominalCstrReachesTargetWithinAllBounds) {
  const Case c = cstr_case();
  const MpcOptions options;
  ClosedLoop loop(c.model, c.problem, options);
  const ClosedLoopResult r = loop.run(c.theta);
  expect_converged_and_feasible(c, r, options);
  // The scenario's behaviour: u1 saturates at −1 for the first steps.
  EXPECT_NEAR(r.inputs(0, 0), -1.0, 1e-6);
  EXPECT_NEAR(r.inputs(0, 1), -1.0, 1e-6);
  // The terminal constraint holds at every step: every solve is feasible
  // within tolerance (checked above), and Vf(x(0)) ≈ 9.96 < a.
  EXPECT_LT(0.5 * c.problem.initial_state.dot(r.terminal.p * c.problem.initial_state), r.terminal.level);
}

TEST(ClosedLoop, NominalVanDerPolReachesTargetWithinAllBounds) {
  const Case c = vdp_case();
  const MpcOptions options;
  ClosedLoop loop(c.model, c.problem, options);
  expect_converged_and_feasible(c, loop.run(c.theta), options);
}

TEST_P(BothSolvers, WarmStartNeedsFewerIterationsThanColdStart) {
  const Case c = cstr_case();
  MpcOptions warm = with_solver(GetParam()), cold = with_solver(GetParam());
  cold.warm_start = false;
  ClosedLoop warm_loop(c.model, c.problem, warm), cold_loop(c.model, c.problem, cold);
  const ClosedLoopResult w = warm_loop.run(c.theta), k = cold_loop.run(c.theta);
  ASSERT_FALSE(w.failed);
  ASSERT_FALSE(k.failed);
  EXPECT_LT(w.summary.mean_iterations(), k.summary.mean_iterations());
  // Both are solutions of the same problems: the loops agree closely.
  EXPECT_LT((w.states - k.states).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_P(BothSolvers, RunsAreBitIdentical) {
  for (Case c : {cstr_case(), vdp_case()}) {
    const MpcOptions options = with_solver(GetParam());
    ClosedLoop loop(c.model, c.problem, options), other(c.model, c.problem, options);
    const ClosedLoopResult first = loop.run(c.theta);
    // Reuse across samples must leave no trace: run another θ in between
    // (the SQP's multipliers and QP warm starts included).
    (void)loop.run(c.other_theta);
    const ClosedLoopResult second = loop.run(c.theta), third = other.run(c.theta);
    ASSERT_FALSE(first.failed) << c.name;
    EXPECT_TRUE((first.states.array() == second.states.array()).all()) << c.name;
    EXPECT_TRUE((first.inputs.array() == second.inputs.array()).all()) << c.name;
    EXPECT_TRUE((first.states.array() == third.states.array()).all()) << c.name;
    EXPECT_TRUE((first.inputs.array() == third.inputs.array()).all()) << c.name;
    for (std::size_t k = 0; k < first.summary.steps.size(); ++k) {
      EXPECT_EQ(first.summary.steps[k].iterations, second.summary.steps[k].iterations) << c.name << " step " << k;
      EXPECT_EQ(first.summary.steps[k].qp_iterations, third.summary.steps[k].qp_iterations) << c.name << " step " << k;
    }
  }
}

TEST_P(BothSolvers, NominalAndOffNominalLoopsReachTheTargetWithinAllBounds) {
  const MpcOptions options = with_solver(GetParam());
  for (const double factor : {0.0, -3.0, 3.0}) {
    Case c = cstr_case();
    c.theta = Eigen::Vector2d(7.2e10 + factor * 3.6e9, -4.78e4 + factor * 2390.0);
    ClosedLoop loop(c.model, c.problem, options);
    const ClosedLoopResult r = loop.run(c.theta);
    expect_converged_and_feasible(c, r, options);
    EXPECT_NEAR(r.inputs(0, 0), -1.0, 1e-6);  // u1 saturates at first
    EXPECT_EQ(r.summary.fallbacks(), 0);
    Case v = vdp_case();
    v.theta = Eigen::Vector2d(0.01 * factor / 3.0, factor > 0 ? 0.6 : (factor < 0 ? 0.0 : 0.1));
    ClosedLoop vloop(v.model, v.problem, options);
    const ClosedLoopResult vr = vloop.run(v.theta);
    expect_converged_and_feasible(v, vr, options);
    EXPECT_EQ(vr.summary.fallbacks(), 0);
    if (GetParam() == SolverKind::Slsqp) {
      EXPECT_EQ(r.summary.total_qp_iterations(), 0);
    } else {
      // The SQP's QP iterations are the active-set method's working-set
      // changes (0 when the guess is right) plus any interior-point ones:
      // the loop's first steps, where u1 saturates, change the working set.
      EXPECT_GT(r.summary.total_qp_iterations(), 0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, BothSolvers, ::testing::Values(SolverKind::Slsqp, SolverKind::Sqp),
                         [](const auto& info) { return std::string(solver_name(info.param)); });

TEST(SolverName, ParsesBackWhatItPrints) {
  for (const SolverKind kind : {SolverKind::Slsqp, SolverKind::Sqp}) EXPECT_EQ(parse_solver(solver_name(kind)), kind);
  EXPECT_EQ(parse_solver("ipopt"), std::nullopt);
  EXPECT_EQ(parse_solver("SQP"), std::nullopt);  // names are exact, as in scenario files
}

TEST_P(BothSolvers, ModelFailuresAreRecordedNotThrown) {
  for (const bool throws : {true, false}) {
    testing::FailingAbove<models::Cstr> failing;
    failing.parameter = 0;
    failing.threshold = 7.5e10;
    failing.throw_instead_of_nan = throws;
    const auto model = make_model(failing);
    ClosedLoop loop(model, testing::cstr_problem(), with_solver(GetParam()));
    const ClosedLoopResult bad = loop.run(Eigen::Vector2d(7.6e10, -4.78e4));
    EXPECT_TRUE(bad.failed);
    EXPECT_EQ(bad.failed_step, 0);
    EXPECT_FALSE(bad.failure.empty());
    if (throws) {
      EXPECT_NE(bad.failure.find("injected model failure"), std::string::npos) << bad.failure;
    }
    EXPECT_TRUE(bad.inputs.array().isNaN().all());
    // The same worker then runs a good θ normally.
    const ClosedLoopResult good = loop.run(Eigen::Vector2d(7.2e10, -4.78e4));
    EXPECT_FALSE(good.failed) << good.failure;
  }
}

TEST(ClosedLoop, InvalidProblemIsRejectedWithItsKey) {
  auto problem = testing::cstr_problem();
  problem.initial_state(0) = 2.0;  // outside |x1| ≤ 1
  try {
    ClosedLoop loop(testing::cstr_model(), problem, MpcOptions{});
    FAIL() << "expected InvalidSetting";
  } catch (const InvalidSetting& e) {
    EXPECT_EQ(e.key(), "mpc.x0");
  }
}

}  // namespace
}  // namespace hps::mpc
