// The cart–pole (models/cart_pole.hpp) against closed forms that do not come
// from Florian's (2007) equations: without friction, the Lagrange equations
// of a cart with a uniform rod (mass matrix and right-hand side written out
// below), and at the upright equilibrium the textbook linearization. Then the
// shipped MPC design (models/cart_pole.toml) in closed loop at the nominal θ
// and at every node of the shipped gPC grid.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "hps/mpc/closed_loop.hpp"
#include "hps/mpc/terminal.hpp"
#include "hps/uq/run.hpp"
#include "hps/models/cart_pole.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::mpc {
namespace {

Eigen::VectorXd frictionless(double mp, double mc, double l) {
  Eigen::VectorXd theta(5);
  theta << mp, 0.0, mc, l, 0.0;
  return theta;
}

// A cart of mass mc at x and a uniform rod of mass mp and length 2l hinged on
// it, its centre at (x + l sin φ, l cos φ), moment of inertia mp l²/3 about the
// centre. Kinetic energy ½(mc + mp)ẋ² + mp l cos φ ẋφ̇ + ½(4/3)mp l²φ̇², potential
// mp g l cos φ; Lagrange's equations are M(φ)(ẍ, φ̈) = r with the M and r below.
TEST(CartPole, WithoutFrictionItSolvesTheLagrangeEquations) {
  const models::CartPole model;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const double mp = 0.1 + 0.05 * unit(rng), mc = 1.0 + 0.5 * unit(rng), l = 0.5 + 0.3 * unit(rng);
    const Eigen::Vector4d x(unit(rng), 2.0 * unit(rng), 1.2 * unit(rng), 4.0 * unit(rng));
    const Eigen::Matrix<double, 1, 1> u = Eigen::Matrix<double, 1, 1>::Constant(10.0 * unit(rng));
    const Eigen::Vector4d f = model.dynamics<double>(x, u, frictionless(mp, mc, l));
    const double s = std::sin(x(2)), c = std::cos(x(2)), g = 9.8;
    Eigen::Matrix2d mass;
    mass << mc + mp, mp * l * c, mp * l * c, 4.0 / 3.0 * mp * l * l;
    const Eigen::Vector2d rhs(u(0) + mp * l * x(3) * x(3) * s, mp * g * l * s);
    const Eigen::Vector2d expected = mass.lu().solve(rhs);
    EXPECT_EQ(f(0), x(1));
    EXPECT_EQ(f(2), x(3));
    worst = std::max({worst, std::abs(f(1) - expected(0)) / (1.0 + std::abs(expected(0))),
                      std::abs(f(3) - expected(1)) / (1.0 + std::abs(expected(1)))});
  }
  std::printf("  largest difference from the Lagrange equations: %.1e\n", worst);
  EXPECT_LE(worst, 1e-13);
}

// The textbook linearization of the cart with a pendulum of inertia I about
// its centre: with p = I(M + m) + M m l², M the cart and m the pole,
// ẍ = (−m²gl²/p) φ + ((I + ml²)/p) F and φ̈ = (m g l (M + m)/p) φ − (ml/p) F
// (the signs of φ and F as in the model, φ positive towards +x). Here I = ml²/3.
TEST(CartPole, UprightLinearizationIsTheTextbookOne) {
  const std::shared_ptr<const Model> model = models::builtin_models().make("cart_pole");
  const double m = 0.1, cart = 1.0, l = 0.5, g = 9.8, inertia = m * l * l / 3.0;
  const double p = inertia * (cart + m) + cart * m * l * l;
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 1) = 1.0;
  a(1, 2) = -m * m * g * l * l / p;
  a(2, 3) = 1.0;
  a(3, 2) = m * g * l * (cart + m) / p;
  const Eigen::Vector4d b(0.0, (inertia + m * l * l) / p, 0.0, -m * l / p);
  Eigen::VectorXd f(4);
  Eigen::MatrixXd fx(4, 4), fu(4, 1);
  model->linearize(Eigen::Vector4d::Zero(), Eigen::VectorXd::Zero(1), frictionless(m, cart, l), f, fx, fu);
  EXPECT_EQ(f, Eigen::Vector4d::Zero());
  EXPECT_LE((fx - a).cwiseAbs().maxCoeff(), 1e-13) << fx;
  EXPECT_LE((fu - b).cwiseAbs().maxCoeff(), 1e-14) << fu;
  // Barto et al.'s friction only adds damping on the velocities: the upright
  // stays an equilibrium at F = 0 and the pole's instability is unchanged to
  // the friction's size.
  model->linearize(Eigen::Vector4d::Zero(), Eigen::VectorXd::Zero(1), model->info().nominal_parameters, f, fx, fu);
  EXPECT_EQ(f, Eigen::Vector4d::Zero());
  EXPECT_NEAR(fx(3, 2), a(3, 2), 1e-12);
  EXPECT_LT(fx(1, 1), 0.0);  // the cart's friction brakes it
  EXPECT_LT(fx(3, 3), 0.0);  // the pole's friction brakes it
}

TEST(CartPole, NominalClosedLoopReachesTheTargetWithinTheBounds) {
  const uq::Scenario s = testing::shipped_scenario("cart_pole.toml");
  const TerminalIngredients t = design_terminal(*s.model, s.nominal_theta, s.problem);
  EXPECT_FALSE(t.level_exceeds_max());
  EXPECT_GT(t.level, 0.0);
  ClosedLoop loop(s.model, s.problem, s.mpc);
  const ClosedLoopResult r = loop.run(s.nominal_theta);
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_EQ(r.summary.fallbacks(), 0);
  const Eigen::Index last = r.states.cols() - 1;
  std::printf("  final state (%.1e, %.1e, %.1e, %.1e), largest |F| %.3f N, a = %.4g, a_max = %.4g\n",
              r.states(0, last), r.states(1, last), r.states(2, last), r.states(3, last),
              r.inputs.cwiseAbs().maxCoeff(), t.level, t.max_level);
  const double tolerance = 1e-6;
  for (Eigen::Index k = 0; k <= last; ++k) {
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(r.states(i, k), s.problem.state_lower(i) - tolerance) << "state " << i << " at step " << k;
      EXPECT_LE(r.states(i, k), s.problem.state_upper(i) + tolerance) << "state " << i << " at step " << k;
    }
    EXPECT_GE(r.inputs(0, k), s.problem.input_lower(0) - tolerance) << "step " << k;
    EXPECT_LE(r.inputs(0, k), s.problem.input_upper(0) + tolerance) << "step " << k;
  }
  // Upright, at rest and back at the track's centre by T = 6 s (measured:
  // every state below 1e-4, the force below 1e-3 N).
  EXPECT_LE(r.states.col(last).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LE(std::abs(r.inputs(0, last)), 1e-2);
  // The design uses the input: the first push saturates (|F| = 10 N).
  EXPECT_NEAR(r.inputs.cwiseAbs().maxCoeff(), 10.0, 1e-6);
}

// The shipped 5 × 5 gPC study: every node's loop succeeds with its terminal
// level inside a_max, and every node ends at the target (a mean and a
// standard deviation at T near zero mean every node is near zero: the
// quadrature weights are positive).
TEST(CartPole, EveryNodeOfTheShippedGpcGridIsStabilized) {
  const uq::Scenario s = testing::shipped_scenario("cart_pole.toml");
  uq::RunOptions options = s.study;
  options.threads = 2;
  uq::RunSummary summary;
  const uq::Result r = uq::run(s, options, &summary);
  EXPECT_EQ(summary.samples, 25);
  EXPECT_EQ(summary.failed_samples, 0);
  EXPECT_EQ(summary.fallbacks, 0);
  EXPECT_EQ(summary.samples_level_exceeds_max, 0);
  EXPECT_GT(summary.min_max_level, 0.0);
  const Eigen::Index last = r.mean.cols() - 1;
  for (int q = 0; q < 4; ++q) {
    EXPECT_LE(std::abs(r.mean(q, last)), 1e-3) << s.quantity_names()[q];
    EXPECT_LE(std::sqrt(r.variance(q, last)), 1e-3) << s.quantity_names()[q];
  }
  // The pole mass's spread shows where the force leaves its bound: σ of F
  // at t = 0.1 s is about 0.1 N (0.097 N measured), not rounding noise.
  EXPECT_GT(std::sqrt(r.variance(4, 2)), 0.05);
  EXPECT_LT(std::sqrt(r.variance(4, 2)), 0.2);
}

}  // namespace
}  // namespace hps::mpc
