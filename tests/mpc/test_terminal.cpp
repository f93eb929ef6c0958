#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

#include "hps/mpc/autodiff_model.hpp"
#include "hps/mpc/linear_control.hpp"
#include "hps/mpc/terminal.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/van_der_pol.hpp"
#include "tests/support/paper_problems.hpp"
#include "tests/support/test_models.hpp"

namespace hps::mpc {
namespace {

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// What defines the terminal ingredients (docs/nlp.md, "Terminal
// ingredients"): A − BK has the requested poles, and P solves
// (A − BK)ᵀP + P(A − BK) + 2(Q + KᵀRK) = 0.
void expect_defining_properties(const TerminalIngredients& t, const MpcProblem& problem, Eigen::VectorXd poles) {
  Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(t.a - t.b * t.k).eigenvalues();
  std::vector<double> re;
  for (int i = 0; i < eig.size(); ++i) {
    EXPECT_LT(std::abs(eig(i).imag()), 1e-9);
    re.push_back(eig(i).real());
  }
  std::sort(re.begin(), re.end());
  std::sort(poles.data(), poles.data() + poles.size());
  for (int i = 0; i < poles.size(); ++i) EXPECT_NEAR(re[i], poles(i), 1e-9 * std::abs(poles(i)));
  const Eigen::MatrixXd ak = t.a - t.b * t.k;
  const Eigen::MatrixXd q_star = problem.state_weight + t.k.transpose() * problem.input_weight * t.k;
  const Eigen::MatrixXd residual = ak.transpose() * t.p + t.p * ak + 2.0 * q_star;
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-11 * (q_star.norm() + ak.norm() * t.p.norm()));
  EXPECT_LT((t.p - t.p.transpose()).cwiseAbs().maxCoeff(), 1e-12 * t.p.norm());
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(t.p).info(), Eigen::Success);  // positive definite
}

// The reference values below were computed independently with numpy/scipy
// (Debian's python3-scipy) from the equations of docs/scenarios.md:
//   A = ∂F/∂x at the target, analytically: with e = k0·exp(−E/(R·T_s)),
//       r_CA = e, r_T = e·CA_s·E/(R·T_s²), A = [[−F/V − r_CA, −r_T],
//       [−ΔH/(ρcp)·r_CA, −F/V − ΔH/(ρcp)·r_T]]; B = diag(F/V, 60/(ρ·cp·V));
//   K = B⁻¹(A − diag(−15, −5)) (numpy.linalg.solve);
//   P = scipy.linalg.solve_continuous_lyapunov((A − BK)ᵀ, −2(Q + KᵀRK));
//   a_max = min over the bounds' halfspaces cᵀx ≤ b of b² / (2 cᵀP⁻¹c);
// printed with 13 significant digits.
TEST(Terminal, CstrNominalIsWhatItsDefinitionGives) {
  const auto model = testing::cstr_model();
  const MpcProblem problem = testing::cstr_problem();
  const TerminalIngredients t = design_terminal(*model, model->info().nominal_parameters, problem);
  expect_defining_properties(t, problem, Eigen::Vector2d(-15.0, -5.0));
  Eigen::Matrix2d a, b, k, p;
  a << -1.744085954688, -2.729875319044e-02, 1.488171909376e+02, 4.459750638087;
  b << 1.0, 0.0, 0.0, 2.510460251046;
  k << 13.25591404531, -2.729875319044e-02, 59.27884772348, 3.768134004171;
  p << 24.664673630669, 2.230087719091, 2.230087719091, 0.483991581906;
  EXPECT_LT(relative_error(t.a, a), 1e-9);
  EXPECT_LT(relative_error(t.b, b), 1e-9);
  EXPECT_LT(relative_error(t.k, k), 1e-9);
  EXPECT_LT(relative_error(t.p, p), 1e-9);
  EXPECT_NEAR(t.max_level, 0.0401723666812, 1e-9 * 0.04);  // set by |u1| ≤ 1
  EXPECT_LT(t.steady_input.norm(), 1e-7);  // the target is the nominal steady state at u = 0
  EXPECT_DOUBLE_EQ(t.level, 10.0);
  EXPECT_TRUE(t.level_exceeds_max());
  Eigen::VectorXd open = Eigen::EigenSolver<Eigen::MatrixXd>(t.a).eigenvalues().real();
  std::sort(open.data(), open.data() + 2);
  EXPECT_NEAR(open(0), -1.0, 1e-9);
  EXPECT_NEAR(open(1), 3.715664683399, 1e-9);
  const Eigen::Vector2d x0(0.27, 5.0);
  EXPECT_NEAR(0.5 * x0.dot(t.p * x0), 9.95954054844, 1e-8);  // just inside a = 10
}

// At θ = (0, 0): A = [[0, 1], [−1, 1]], B = (0, 1) from the equations by
// hand; K = (1, 4) by Ackermann's formula for s² + 3s + 2; P and a_max by
// scipy as above (Q = 1000·I, R = 1e-4).
TEST(Terminal, VanDerPolNominalIsWhatItsDefinitionGives) {
  const auto model = testing::vdp_model();
  const MpcProblem problem = testing::vdp_problem();
  const TerminalIngredients t = design_terminal(*model, Eigen::Vector2d::Zero(), problem);
  expect_defining_properties(t, problem, Eigen::Vector2d(-2.0, -1.0));
  EXPECT_LT(relative_error(t.a, (Eigen::Matrix2d() << 0.0, 1.0, -1.0, 1.0).finished()), 1e-12);
  EXPECT_LT(relative_error(t.b, Eigen::Vector2d(0.0, 1.0)), 1e-12);
  EXPECT_LT(relative_error(t.k, Eigen::RowVector2d(1.0, 4.0)), 1e-12);
  Eigen::Matrix2d p;
  p << 2500.00045, 500.00005, 500.00005, 500.00055;
  EXPECT_LT(relative_error(t.p, p), 1e-12);
  EXPECT_NEAR(t.max_level, 136986.48611371, 1e-9 * 136986.0);  // set by |u| ≤ 100
  const Eigen::Vector2d x0(3.0, 3.0);
  EXPECT_NEAR(0.5 * x0.dot(t.p * x0), 18000.00495, 1e-8);
  EXPECT_FALSE(t.level_exceeds_max());
}

TEST(Terminal, NewtonSteadyInputEqualsClosedForm) {
  const auto closed = testing::cstr_model();
  const auto newton = make_model(testing::WithoutClosedFormSteadyInput<models::Cstr>{});
  const Eigen::Vector2d theta(7.2e10 * 1.1, -4.78e4 * 0.9);
  ASSERT_TRUE(closed->closed_form_steady_input(theta).has_value());
  ASSERT_FALSE(newton->closed_form_steady_input(theta).has_value());
  const Eigen::VectorXd a = find_steady_input(*closed, theta), b = find_steady_input(*newton, theta);
  EXPECT_GT(a.norm(), 1e-3);
  EXPECT_LT((a - b).norm(), 1e-9 * a.norm());
  Eigen::VectorXd f(2);
  closed->dynamics(closed->info().target_state, a, theta, f);
  EXPECT_LT(f.norm(), 1e-9);
}

// F(x, u) = (x1, 1 + u²) can never vanish: no steady input exists.
struct NoEquilibrium {
  static constexpr int nx = 2, nu = 1, ntheta = 1;
  ModelInfo info() const {
    auto i = testing::LinearOscillator{}.info();
    i.name = "no_equilibrium";
    return i;
  }
  template <class S>
  Vec<S, 2> dynamics(const Vec<S, 2>& x, const Vec<S, 1>& u, const Vec<S, 1>&) const {
    return Vec<S, 2>(x(0), 1.0 + u(0) * u(0));
  }
};

TEST(Terminal, MissingSteadyInputIsAClearError) {
  const auto model = make_model(NoEquilibrium{});
  try {
    find_steady_input(*model, Eigen::VectorXd::Constant(1, 1.0));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no steady input"), std::string::npos) << e.what();
  }
}

TEST(LinearControl, PolePlacementReproducesPoles) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 3;
    Eigen::MatrixXd a(n, n), b1(n, 1), bn(n, n);
    for (int i = 0; i < a.size(); ++i) a.data()[i] = normal(rng);
    for (int i = 0; i < n; ++i) b1(i) = normal(rng);
    for (int i = 0; i < bn.size(); ++i) bn.data()[i] = normal(rng);
    Eigen::VectorXd poles(n);
    for (int i = 0; i < n; ++i) poles(i) = -1.0 - 1.5 * i;
    for (const Eigen::MatrixXd& b : {b1, bn}) {
      const Eigen::MatrixXd k = place_poles(a, b, poles);
      Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(a - b * k).eigenvalues();
      std::vector<double> re;
      for (int i = 0; i < n; ++i) {
        EXPECT_LT(std::abs(eig(i).imag()), 1e-6);
        re.push_back(eig(i).real());
      }
      std::sort(re.begin(), re.end());
      for (int i = 0; i < n; ++i) EXPECT_NEAR(re[i], poles(n - 1 - i), 1e-6 * (1 + std::abs(poles(i))));
    }
  }
}

TEST(LinearControl, PolePlacementRejectsUnsupportedShapes) {
  EXPECT_THROW(place_poles(Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Ones(3, 2), Eigen::Vector3d(-1, -2, -3)),
               std::invalid_argument);
  // Uncontrollable: B along an eigenvector of a diagonal A.
  EXPECT_THROW(place_poles(Eigen::Matrix2d(Eigen::Vector2d(1, 2).asDiagonal()), Eigen::Vector2d(1, 0),
                           Eigen::Vector2d(-1, -2)),
               std::invalid_argument);
}

TEST(LinearControl, LyapunovResidualIsTiny) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  // n ≤ 4 by the Kronecker system, above by the Schur form; the random
  // matrices have complex eigenvalue pairs.
  for (int n : {2, 3, 5, 12, 40}) {
    Eigen::MatrixXd m(n, n);
    for (int i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
    const Eigen::MatrixXd a = m - (m.norm() + 1.0) * Eigen::MatrixXd::Identity(n, n);  // Hurwitz
    const Eigen::MatrixXd w = m * m.transpose() + Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd p = solve_lyapunov(a, w);
    const Eigen::MatrixXd residual = a.transpose() * p + p * a + w;
    EXPECT_LT(residual.norm() / (w.norm() + 2 * a.norm() * p.norm()), 1e-10);
  }
  EXPECT_THROW(solve_lyapunov(Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity()), std::invalid_argument);
}

TEST(LinearControl, LyapunovOfADiagonalSystemIsTheClosedForm) {
  // A = diag(a_i): P_ij = −W_ij/(a_i + a_j), on both sides of n = 4.
  for (int n : {4, 9}) {
    const Eigen::VectorXd a = -Eigen::VectorXd::LinSpaced(n, 0.5, 3.0);
    Eigen::MatrixXd w = Eigen::MatrixXd::Constant(n, n, 0.25);
    w.diagonal().array() += 1.0;
    const Eigen::MatrixXd p = solve_lyapunov(a.asDiagonal(), w);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) EXPECT_NEAR(p(i, j), -w(i, j) / (a(i) + a(j)), 1e-13) << n << " " << i << " " << j;
    }
  }
}

TEST(LinearControl, LyapunovRejectsAnUnstableLargeSystem) {
  // One eigenvalue in the right half plane among nine stable ones.
  Eigen::VectorXd a = -Eigen::VectorXd::LinSpaced(10, 0.5, 3.0);
  a(4) = 0.3;
  EXPECT_THROW(solve_lyapunov(a.asDiagonal(), Eigen::MatrixXd::Identity(10, 10)), std::invalid_argument);
  // An eigenvalue pair on the imaginary axis: conj(λ) + λ = 0.
  Eigen::MatrixXd b = Eigen::MatrixXd(a.asDiagonal());
  b(4, 4) = 0.0;
  b(4, 5) = 1.0;
  b(5, 4) = -1.0;
  b(5, 5) = 0.0;
  EXPECT_THROW(solve_lyapunov(b, Eigen::MatrixXd::Identity(10, 10)), std::invalid_argument);
}

TEST(LinearControl, LqrMatchesScalarClosedForm) {
  // ẋ = a x + u, cost q x² + r u²: X = r(a + √(a² + q/r)), K = X / r.
  const double a = 0.7, q = 3.0, r = 0.5;
  const Eigen::MatrixXd k = lqr_gain(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, 1.0),
                                     Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
  EXPECT_NEAR(k(0, 0), a + std::sqrt(a * a + q / r), 1e-12);
}

TEST(LinearControl, LqrSolvesTheRiccatiEquationForTheCstr) {
  const auto model = testing::cstr_model();
  auto problem = testing::cstr_problem();
  problem.terminal.gain = TerminalGain::Lqr;
  const TerminalIngredients t = design_terminal(*model, model->info().nominal_parameters, problem);
  // With the LQR gain, P/2 is the Riccati solution X and K = R⁻¹BᵀX.
  const Eigen::MatrixXd x = 0.5 * t.p;
  const Eigen::MatrixXd& q = problem.state_weight;
  const Eigen::MatrixXd& r = problem.input_weight;
  const Eigen::MatrixXd residual =
      t.a.transpose() * x + x * t.a - x * t.b * r.inverse() * t.b.transpose() * x + q;
  EXPECT_LT(residual.norm() / (q.norm() + x.norm() * t.a.norm()), 1e-9);
  EXPECT_LT((t.k - r.inverse() * t.b.transpose() * x).norm(), 1e-9 * t.k.norm());
  EXPECT_TRUE((t.closed_loop_poles.real().array() < 0.0).all());
}

TEST(Terminal, MaxLevelIsTheLargestLevelInsideTheBounds) {
  for (const bool cstr : {true, false}) {
    const auto model = cstr ? testing::cstr_model() : testing::vdp_model();
    const auto problem = cstr ? testing::cstr_problem() : testing::vdp_problem();
    const Eigen::VectorXd theta = cstr ? Eigen::VectorXd(Eigen::Vector2d(7.4e10, -4.6e4))
                                       : Eigen::VectorXd(Eigen::Vector2d(0.005, 0.2));
    const TerminalIngredients t = design_terminal(*model, theta, problem);
    // Walk the boundary ½xᵀPx = a_max: x = √(2a) L⁻ᵀ(cos φ, sin φ), P = LLᵀ.
    const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(t.p).matrixL();
    double worst = -1.0;  // max over the boundary of the largest (constraint / bound) ratio
    for (int i = 0; i < 200000; ++i) {
      const double phi = 2.0 * M_PI * i / 200000;
      const Eigen::Vector2d x = std::sqrt(2.0 * t.max_level) * l.transpose().triangularView<Eigen::Upper>().solve(
                                                                  Eigen::Vector2d(std::cos(phi), std::sin(phi)));
      const Eigen::VectorXd u = t.steady_input - t.k * x;
      for (int j = 0; j < 2; ++j) {
        worst = std::max(worst, x(j) / problem.state_upper(j));
        worst = std::max(worst, x(j) / problem.state_lower(j));
      }
      for (int j = 0; j < u.size(); ++j) {
        worst = std::max(worst, u(j) / problem.input_upper(j));
        worst = std::max(worst, u(j) / problem.input_lower(j));
      }
    }
    // It touches a bound (ratio 1) and never crosses one.
    EXPECT_NEAR(worst, 1.0, 1e-8) << (cstr ? "cstr" : "vdp");
  }
}

}  // namespace
}  // namespace hps::mpc
