#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <unsupported/Eigen/MatrixFunctions>

#include "hps/mpc/autodiff_model.hpp"
#include "hps/mpc/lgl_transcription.hpp"
#include "hps/mpc/plant.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/van_der_pol.hpp"
#include "tests/support/paper_problems.hpp"
#include "tests/support/test_models.hpp"

namespace hps::mpc {
namespace {

// With the input held constant, the zero-defect states of the LGL
// transcription of a linear system are its collocation solution, which
// converges spectrally to the matrix-exponential solution.
double collocation_error(int nodes) {
  const auto model = make_model(testing::LinearOscillator{});
  auto problem = MpcProblem::with_model_defaults(model->info());
  problem.nodes = nodes;
  problem.horizon = 2.0;
  problem.sample_time = 0.5;
  problem.final_time = 1.0;
  problem.state_weight = Eigen::Matrix2d::Identity();
  problem.input_weight = Eigen::MatrixXd::Identity(1, 1);
  problem.state_scale = Eigen::Vector2d(2.0, 0.5);  // scaling must not change the solution
  problem.input_scale = Eigen::VectorXd::Constant(1, 3.0);
  problem.terminal.poles = Eigen::Vector2d(-1, -2);
  LglTranscription nlp(model, problem);
  const Eigen::VectorXd theta = Eigen::VectorXd::Constant(1, 4.0);
  nlp.set_parameters(theta, design_terminal(*model, theta, problem));
  const Eigen::Vector2d x0(1.0, -0.5);
  const double u = 0.7;
  nlp.set_initial_state(x0);
  // The defects are affine in z: solve defects(z) = 0 for the states with
  // the inputs fixed (rows k = 1..N-1 determine X_1..X_{N-1}).
  Eigen::MatrixXd states = Eigen::MatrixXd::Zero(2, nodes), inputs = Eigen::MatrixXd::Constant(1, nodes, u);
  Eigen::VectorXd z(nlp.variable_count());
  nlp.pack(states, inputs, z);
  Eigen::VectorXd c(nlp.defect_count());
  Eigen::MatrixXd jac;
  nlp.defects(z, c, &jac);
  std::vector<int> state_columns;
  for (int k = 1; k < nodes; ++k)
    for (int i = 0; i < 2; ++i) state_columns.push_back(nlp.state_offset(k) + i);
  Eigen::MatrixXd j_states(2 * (nodes - 1), state_columns.size());
  for (std::size_t col = 0; col < state_columns.size(); ++col) j_states.col(col) = jac.col(state_columns[col]).tail(2 * (nodes - 1));
  const Eigen::VectorXd dz = j_states.fullPivLu().solve(-c.tail(2 * (nodes - 1)));
  for (std::size_t col = 0; col < state_columns.size(); ++col) z(state_columns[col]) += dz(col);
  nlp.unpack(z, states, inputs);
  Eigen::Matrix3d augmented = Eigen::Matrix3d::Zero();  // [x; u]' = [[A, B], [0, 0]] [x; u]
  augmented << 0, 1, 0, -4, -0.5, 1, 0, 0, 0;
  double error = 0.0;
  for (int k = 0; k < nodes; ++k) {
    const double t = (nlp.tau()(k) + 1.0) * nlp.half_horizon();
    const Eigen::Vector3d exact = (augmented * t).exp() * Eigen::Vector3d(x0(0), x0(1), u);
    error = std::max(error, (states.col(k) - exact.head<2>()).cwiseAbs().maxCoeff());
  }
  return error;
}

TEST(LglTranscription, LinearSystemConvergesSpectrallyToMatrixExponential) {
  const double e6 = collocation_error(6), e10 = collocation_error(10), e16 = collocation_error(16);
  // Measured: 2.1e-2, 7.4e-6, 2.3e-12 — each step in N gains more digits
  // than the last, as spectral (not algebraic) convergence does.
  EXPECT_LT(e6, 5e-2);
  EXPECT_LT(e10, 2e-5);
  EXPECT_LT(e16, 1e-11);
  EXPECT_GT(e6 / e10, 1e3);
  EXPECT_GT(e10 / e16, 1e6);
}

template <class Fn>
Eigen::MatrixXd central_differences(Fn f, const Eigen::VectorXd& z, int rows, double step) {
  Eigen::MatrixXd jac(rows, z.size());
  for (int j = 0; j < z.size(); ++j) {
    Eigen::VectorXd zp = z, zm = z;
    zp(j) += step;
    zm(j) -= step;
    jac.col(j) = (f(zp) - f(zm)) / (2.0 * step);
  }
  return jac;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

class TranscriptionGradients : public ::testing::TestWithParam<bool> {};

TEST_P(TranscriptionGradients, MatchCentralFiniteDifferences) {
  const bool cstr = GetParam();
  const auto model = cstr ? testing::cstr_model() : testing::vdp_model();
  const auto problem = cstr ? testing::cstr_problem() : testing::vdp_problem();
  const Eigen::VectorXd theta = cstr ? Eigen::VectorXd(Eigen::Vector2d(7.5e10, -4.9e4))
                                     : Eigen::VectorXd(Eigen::Vector2d(0.004, 0.3));
  LglTranscription nlp(model, problem);
  nlp.set_parameters(theta, design_terminal(*model, theta, problem));
  nlp.set_initial_state(problem.initial_state);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  Eigen::VectorXd z(nlp.variable_count());
  for (int i = 0; i < z.size(); ++i) z(i) = unit(rng);

  Eigen::VectorXd gradient;
  nlp.cost(z, &gradient);
  const auto cost = [&](const Eigen::VectorXd& v) { return Eigen::VectorXd::Constant(1, nlp.cost(v, nullptr)); };
  EXPECT_LT(relative(gradient.transpose(), central_differences(cost, z, 1, 1e-6)), 1e-6);

  Eigen::VectorXd c(nlp.defect_count());
  Eigen::MatrixXd jac;
  nlp.defects(z, c, &jac);
  const auto defects = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(nlp.defect_count());
    nlp.defects(v, out, nullptr);
    return out;
  };
  EXPECT_LT(relative(jac, central_differences(defects, z, nlp.defect_count(), 1e-6)), 1e-6);

  Eigen::VectorXd terminal_gradient;
  nlp.terminal_constraint(z, &terminal_gradient);
  const auto terminal = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd::Constant(1, nlp.terminal_constraint(v, nullptr));
  };
  EXPECT_LT(relative(terminal_gradient.transpose(), central_differences(terminal, z, 1, 1e-6)), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(BothScenarios, TranscriptionGradients, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Cstr" : "VanDerPol"; });

TEST(AutoDiffModel, JacobianAndHessianMatchFiniteDifferences) {
  const auto model = testing::cstr_model();
  const Eigen::Vector2d x(0.6, 390.0), u(0.2, -10.0), theta(7.2e10, -4.78e4);
  Eigen::VectorXd f(2);
  Eigen::MatrixXd fx(2, 2), fu(2, 2);
  model->linearize(x, u, theta, f, fx, fu);
  Eigen::VectorXd xu(4);
  xu << x, u;
  // The finite differences call the concrete model, not the Model interface:
  // GCC 12 otherwise devirtualizes the call speculatively to this file's
  // other model (the oscillator, one input) and warns about that never-taken
  // path (-Wstringop-overflow, a false positive).
  const mpc::AutoDiffModel<models::Cstr> cstr;
  const auto rhs = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out(2);
    cstr.dynamics(v.head(2), v.tail(2), theta, out);
    return out;
  };
  Eigen::MatrixXd jac(2, 4);
  jac << fx, fu;
  EXPECT_LT(relative(jac, central_differences(rhs, xu, 2, 1e-6)), 1e-7);
  // Hessian of μᵀF against differences of the AD Jacobian.
  const Eigen::Vector2d mu(0.3, -1.7);
  Eigen::MatrixXd h(4, 4);
  model->weighted_hessian(x, u, theta, mu, h);
  const auto weighted_gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd fv(2);
    Eigen::MatrixXd a(2, 2), b(2, 2);
    model->linearize(v.head(2), v.tail(2), theta, fv, a, b);
    Eigen::MatrixXd j(2, 4);
    j << a, b;
    return Eigen::VectorXd(j.transpose() * mu);
  };
  EXPECT_LT(relative(h, central_differences(weighted_gradient, xu, 4, 1e-5)), 1e-6);
  EXPECT_LT((h - h.transpose()).norm(), 1e-12 * h.norm());
}

TEST(Plant, MatchesMatrixExponentialOverOneInterval) {
  const auto model = make_model(testing::LinearOscillator{});
  Plant plant(model, 1e-12);
  Eigen::VectorXd x = Eigen::Vector2d(1.0, -0.5);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.7), theta = Eigen::VectorXd::Constant(1, 4.0);
  plant.advance(x, u, theta, 0.1);
  Eigen::Matrix3d augmented;
  augmented << 0, 1, 0, -4, -0.5, 1, 0, 0, 0;
  const Eigen::Vector3d exact = (augmented * 0.1).exp() * Eigen::Vector3d(1.0, -0.5, 0.7);
  EXPECT_LT((x - exact.head<2>()).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace hps::mpc
