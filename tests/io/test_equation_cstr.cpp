// models/cstr_equations.toml (the paper's CSTR written as equations) against
// the compiled model "cstr" (models/cstr.hpp): the same derivatives, the same
// closed loops at the nominal θ and at ±3σ with both solvers, and the same
// gPC moments. The interpreter performs the compiled model's floating-point
// operations in the same order (constants folded exactly as the C++ folds
// them), so agreement is expected to the last bit; the tests allow 1e-9 of
// each quantity's range and print what they measure.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/equation_model.hpp"
#include "hps/uq/run.hpp"
#include "tests/support/equation_twin.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::io {
namespace {

const uq::Scenario& compiled() {
  static const uq::Scenario s = testing::shipped_scenario("cstr_paper.toml");
  return s;
}
const uq::Scenario& equations() {
  static const uq::Scenario s = testing::shipped_scenario("cstr_equations.toml");
  return s;
}

using testing::derivative_gaps;
using testing::relative;
using testing::trajectory_gap;

TEST(EquationCstr, TheFileDescribesTheCompiledModelAndProblem) {
  const mpc::ModelInfo &e = equations().model->info(), &c = compiled().model->info();
  EXPECT_NE(dynamic_cast<const mpc::EquationModel*>(equations().model.get()), nullptr);
  testing::expect_same_model_info(e, c);
  EXPECT_TRUE(equations().warnings.empty());
  const mpc::MpcProblem &pe = equations().problem, &pc = compiled().problem;
  EXPECT_EQ(pe.nodes, pc.nodes);
  EXPECT_EQ(pe.state_scale, pc.state_scale);
  EXPECT_EQ(pe.terminal.poles, pc.terminal.poles);
  EXPECT_EQ(equations().nominal_theta, compiled().nominal_theta);
  EXPECT_EQ(equations().uncertain.size(), 2u);
}

TEST(EquationCstr, ValuesJacobiansAndHessiansEqualTheCompiledModel) {
  const mpc::Model &e = *equations().model, &c = *compiled().model;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  testing::DerivativeGaps worst;
  double worst_us = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d x(0.57 + 0.4 * unit(rng), 395.0 + 60.0 * unit(rng));
    const Eigen::Vector2d u(unit(rng), 92.0 * unit(rng));
    const Eigen::Vector2d theta(7.2e10 * (1.0 + 0.15 * unit(rng)), -4.78e4 * (1.0 + 0.15 * unit(rng)));
    const Eigen::Vector2d mu(10.0 * unit(rng), 10.0 * unit(rng));
    worst.include(derivative_gaps(e, c, x, u, theta, mu));
    worst_us = std::max(worst_us, relative(*e.closed_form_steady_input(theta), *c.closed_form_steady_input(theta)));
  }
  std::printf("  largest relative differences: F %.1e, Jacobians %.1e, Hessian %.1e, u_s %.1e\n", worst.values,
              worst.jacobians, worst.hessian, worst_us);
  EXPECT_LE(worst.values, testing::same_bits_or(1e-14));
  EXPECT_LE(worst.jacobians, testing::same_bits_or(1e-12));
  EXPECT_LE(worst.hessian, testing::same_bits_or(1e-12));
  EXPECT_LE(worst_us, testing::same_bits_or(1e-14));
}

// The same file with the target found by Newton's method from a start near
// the unstable steady state: the paper's (CA_s, T_s), given to 10 digits.
TEST(EquationCstr, NewtonFindsThePapersTarget) {
  std::ifstream file(std::string(HPS_SOURCE_DIR) + "/models/cstr_equations.toml");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  std::string text = buffer.str();
  for (const std::string given : {"target = 0.5733662365, ", "target = 395.3267526968, "}) {
    const auto at = text.find(given);
    ASSERT_NE(at, std::string::npos);
    text.erase(at, given.size());
  }
  const auto at = text.find("[model.constants]");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "[model.target]\ninput = [0.0, 0.0]\nstart = [0.5, 400.0]\n");
  const uq::Scenario s = parse_scenario(text, "cstr_newton.toml", models::builtin_models());
  const Eigen::VectorXd found = s.model->info().target_state;
  EXPECT_NEAR(found(0), 0.5733662365, 1e-10);
  EXPECT_NEAR(found(1), 395.3267526968, 1e-10);
}

class EquationCstrClosedLoop : public ::testing::TestWithParam<mpc::SolverKind> {};

TEST_P(EquationCstrClosedLoop, EqualsTheCompiledModelAtTheNominalAndAtThreeSigma) {
  mpc::MpcOptions options = compiled().mpc;
  options.solver = GetParam();
  mpc::ClosedLoop with_equations(equations().model, equations().problem, options);
  mpc::ClosedLoop with_compiled(compiled().model, compiled().problem, options);
  const Eigen::Vector2d sigma(3.6e9, 2390.0), nominal = compiled().nominal_theta;
  double worst = 0.0;
  for (const Eigen::Vector2d& shift : {Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 3), Eigen::Vector2d(-3, -3),
                                       Eigen::Vector2d(3, -3), Eigen::Vector2d(-3, 3)}) {
    const Eigen::VectorXd theta = nominal + shift.cwiseProduct(sigma);
    const mpc::ClosedLoopResult e = with_equations.run(theta), c = with_compiled.run(theta);
    ASSERT_FALSE(c.failed) << c.failure;
    ASSERT_FALSE(e.failed) << e.failure;
    EXPECT_EQ(e.summary.total_iterations(), c.summary.total_iterations());
    const double gap = trajectory_gap(e, c);
    std::printf("  %s, theta = nominal + (%+g, %+g) sigma: largest difference %.1e of the range\n",
                mpc::solver_name(GetParam()), shift(0), shift(1), gap);
    worst = std::max(worst, gap);
  }
  EXPECT_LE(worst, testing::same_bits_or(1e-9));
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, EquationCstrClosedLoop,
                         ::testing::Values(mpc::SolverKind::Sqp, mpc::SolverKind::Slsqp),
                         [](const auto& info) { return std::string(mpc::solver_name(info.param)); });

TEST(EquationCstr, GpcMomentsEqualTheCompiledModel) {
  uq::RunOptions o = compiled().study;
  o.gpc.points = {3};  // 3 × 3 nodes
  o.gpc.order = 2;
  o.threads = 2;
  for (const mpc::SolverKind solver : {mpc::SolverKind::Sqp, mpc::SolverKind::Slsqp}) {
    uq::Scenario e = equations(), c = compiled();
    e.mpc.solver = c.mpc.solver = solver;
    uq::RunSummary se, sc;
    const uq::Result re = uq::run(e, o, &se), rc = uq::run(c, o, &sc);
    ASSERT_EQ(se.failed_samples, 0);
    ASSERT_EQ(sc.failed_samples, 0);
    double worst = 0.0;
    for (int q = 0; q < rc.quantity_count(); ++q) {
      const double range = rc.mean.row(q).maxCoeff() - rc.mean.row(q).minCoeff();
      worst = std::max({worst, (re.mean.row(q) - rc.mean.row(q)).cwiseAbs().maxCoeff() / range,
                        (re.variance.row(q).cwiseSqrt() - rc.variance.row(q).cwiseSqrt()).cwiseAbs().maxCoeff() / range});
    }
    std::printf("  gPC 3 x 3, %s: largest difference of mean and std %.1e of the range\n", mpc::solver_name(solver),
                worst);
    EXPECT_LE(worst, testing::same_bits_or(1e-9));
  }
}

}  // namespace
}  // namespace hps::io
