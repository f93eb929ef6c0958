// models/cart_pole_equations.toml (the cart–pole written as equations)
// against the compiled model "cart_pole" (models/cart_pole.hpp): the same
// values, Jacobians and Hessians at random points, and the same closed loops
// at the nominal θ and at the corners of the study's range. The file writes
// every expression in the order the C++ computes it, so agreement is expected
// to rounding; the tests allow 1e-9 of each quantity's range and print what
// they measure.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/equation_model.hpp"
#include "tests/support/equation_twin.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::io {
namespace {

const uq::Scenario& compiled() {
  static const uq::Scenario s = testing::shipped_scenario("cart_pole.toml");
  return s;
}
const uq::Scenario& equations() {
  static const uq::Scenario s = testing::shipped_scenario("cart_pole_equations.toml");
  return s;
}

using testing::derivative_gaps;
using testing::relative;
using testing::trajectory_gap;

TEST(EquationCartPole, TheFileDescribesTheCompiledModelAndProblem) {
  const mpc::ModelInfo &e = equations().model->info(), &c = compiled().model->info();
  EXPECT_NE(dynamic_cast<const mpc::EquationModel*>(equations().model.get()), nullptr);
  testing::expect_same_model_info(e, c);
  EXPECT_TRUE(equations().warnings.empty());
  const mpc::MpcProblem &pe = equations().problem, &pc = compiled().problem;
  EXPECT_EQ(pe.nodes, pc.nodes);
  EXPECT_EQ(pe.horizon, pc.horizon);
  EXPECT_EQ(pe.state_weight, pc.state_weight);
  EXPECT_EQ(pe.input_weight, pc.input_weight);
  EXPECT_EQ(pe.initial_state, pc.initial_state);
  EXPECT_EQ(pe.state_scale, pc.state_scale);
  EXPECT_EQ(pe.terminal.level_fraction, pc.terminal.level_fraction);
  EXPECT_EQ(equations().nominal_theta, compiled().nominal_theta);
  ASSERT_EQ(equations().uncertain.size(), 2u);
  EXPECT_EQ(equations().study.gpc.points, compiled().study.gpc.points);
}

TEST(EquationCartPole, ValuesJacobiansAndHessiansEqualTheCompiledModel) {
  const mpc::Model &e = *equations().model, &c = *compiled().model;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  testing::DerivativeGaps worst;
  for (int trial = 0; trial < 200; ++trial) {
    // Velocities from −0.05 to 0.05 m/s cross the friction's smooth sign
    // (ε = 0.01 m/s), the others span the MPC's range.
    const double speed = trial % 2 == 0 ? 0.05 : 2.0;
    const Eigen::Vector4d x(2.0 * unit(rng), speed * unit(rng), 0.5 * unit(rng), 3.0 * unit(rng));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 10.0 * unit(rng));
    Eigen::VectorXd theta(5);
    theta << 0.1 * (1.0 + 0.3 * unit(rng)), 0.0005 * std::exp(2.0 * unit(rng)), 1.0 + 0.3 * unit(rng),
        0.5 + 0.2 * unit(rng), 2e-6 * (1.0 + unit(rng));
    const Eigen::Vector4d mu(10.0 * unit(rng), 10.0 * unit(rng), 10.0 * unit(rng), 10.0 * unit(rng));
    worst.include(derivative_gaps(e, c, x, u, theta, mu));
    EXPECT_EQ(*e.closed_form_steady_input(theta), *c.closed_form_steady_input(theta));
  }
  std::printf("  largest relative differences: F %.1e, Jacobians %.1e, Hessian %.1e\n", worst.values, worst.jacobians,
              worst.hessian);
  EXPECT_LE(worst.values, testing::same_bits_or(1e-14));
  EXPECT_LE(worst.jacobians, testing::same_bits_or(1e-12));
  EXPECT_LE(worst.hessian, testing::same_bits_or(1e-12));
}

// The nominal θ and the four corners of the study's range: the pole mass at
// the ends of its uniform law, the friction at its median · e^{±3σ}.
TEST(EquationCartPole, ClosedLoopsEqualTheCompiledModelAtTheNominalAndAtTheCorners) {
  const mpc::MpcOptions options = compiled().mpc;
  mpc::ClosedLoop with_equations(equations().model, equations().problem, options);
  mpc::ClosedLoop with_compiled(compiled().model, compiled().problem, options);
  const double low_friction = 0.0005 * std::exp(-1.5), high_friction = 0.0005 * std::exp(1.5);
  double worst = 0.0;
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0.1, 0.0005), Eigen::Vector2d(0.08, low_friction),
                                        Eigen::Vector2d(0.08, high_friction), Eigen::Vector2d(0.12, low_friction),
                                        Eigen::Vector2d(0.12, high_friction)}) {
    Eigen::VectorXd theta = compiled().nominal_theta;
    theta.head<2>() = corner;
    const mpc::ClosedLoopResult e = with_equations.run(theta), c = with_compiled.run(theta);
    ASSERT_FALSE(c.failed) << c.failure;
    ASSERT_FALSE(e.failed) << e.failure;
    EXPECT_EQ(e.summary.total_iterations(), c.summary.total_iterations());
    const double gap = trajectory_gap(e, c);
    std::printf("  mp = %g kg, muc = %.3g: largest difference %.1e of the range\n", corner(0), corner(1), gap);
    worst = std::max(worst, gap);
  }
  EXPECT_LE(worst, testing::same_bits_or(1e-9));
}

}  // namespace
}  // namespace hps::io
