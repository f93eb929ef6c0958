#include <gtest/gtest.h>

#include <cmath>

#include "engine/mpc/autodiff_model.hpp"
#include "engine/mpc/closed_loop.hpp"
#include "engine/mpc/invalid_setting.hpp"
#include "models/cstr.hpp"
#include "models/van_der_pol.hpp"
#include "tests/support/paper_problems.hpp"
#include "tests/support/test_models.hpp"

namespace hps::mpc {
namespace {

struct Case {
  const char* name;
  std::shared_ptr<const Model> model;
  MpcProblem problem;
  Eigen::VectorXd theta;
};

Case cstr_case() {
  return {"cstr", make_model(models::Cstr{}), testing::cstr_problem(), Eigen::Vector2d(7.2e10, -4.78e4)};
}
Case vdp_case() { return {"vdp", make_model(models::VanDerPol{}), testing::vdp_problem(), Eigen::Vector2d(0.0, 0.1)}; }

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

TEST(ClosedLoop, OffNominalParametersStillConverge) {
  const MpcOptions options;
  for (const double factor : {-3.0, 3.0}) {
    Case c = cstr_case();
    c.theta = Eigen::Vector2d(7.2e10 + factor * 3.6e9, -4.78e4 + factor * 2390.0);
    ClosedLoop loop(c.model, c.problem, options);
    expect_converged_and_feasible(c, loop.run(c.theta), options);
    Case v = vdp_case();
    v.theta = Eigen::Vector2d(0.01 * factor / 3.0, factor > 0 ? 0.6 : 0.0);
    ClosedLoop vloop(v.model, v.problem, options);
    expect_converged_and_feasible(v, vloop.run(v.theta), options);
  }
}

TEST(ClosedLoop, WarmStartNeedsFewerIterationsThanColdStart) {
  const Case c = cstr_case();
  MpcOptions warm, cold;
  cold.warm_start = false;
  ClosedLoop warm_loop(c.model, c.problem, warm), cold_loop(c.model, c.problem, cold);
  const ClosedLoopResult w = warm_loop.run(c.theta), k = cold_loop.run(c.theta);
  ASSERT_FALSE(w.failed);
  ASSERT_FALSE(k.failed);
  EXPECT_LT(w.summary.mean_iterations(), k.summary.mean_iterations());
  // Both are solutions of the same problems: the loops agree closely.
  EXPECT_LT((w.states - k.states).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(ClosedLoop, RunsAreBitIdentical) {
  const Case c = cstr_case();
  const MpcOptions options;
  ClosedLoop loop(c.model, c.problem, options), other(c.model, c.problem, options);
  const ClosedLoopResult first = loop.run(c.theta);
  // Reuse across samples must leave no trace: run another θ in between.
  (void)loop.run(Eigen::Vector2d(7.0e10, -4.9e4));
  const ClosedLoopResult second = loop.run(c.theta), third = other.run(c.theta);
  EXPECT_TRUE((first.states.array() == second.states.array()).all());
  EXPECT_TRUE((first.inputs.array() == second.inputs.array()).all());
  EXPECT_TRUE((first.states.array() == third.states.array()).all());
  EXPECT_TRUE((first.inputs.array() == third.inputs.array()).all());
}

TEST(ClosedLoop, ModelFailuresAreRecordedNotThrown) {
  for (const bool throws : {true, false}) {
    testing::FailingAbove<models::Cstr> failing;
    failing.parameter = 0;
    failing.threshold = 7.5e10;
    failing.throw_instead_of_nan = throws;
    const auto model = make_model(failing);
    ClosedLoop loop(model, testing::cstr_problem(), MpcOptions{});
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
    ClosedLoop loop(make_model(models::Cstr{}), problem, MpcOptions{});
    FAIL() << "expected InvalidSetting";
  } catch (const InvalidSetting& e) {
    EXPECT_EQ(e.key(), "mpc.x0");
  }
}

}  // namespace
}  // namespace hps::mpc
