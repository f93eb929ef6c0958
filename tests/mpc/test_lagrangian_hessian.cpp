// LglTranscription::lagrangian_hessian against central differences of the
// Lagrangian's gradient, ∇J + ∇cᵀy + μ∇t (each term's own derivatives are
// checked against differences in test_transcription.cpp).

#include <gtest/gtest.h>

#include <random>

#include "hps/mpc/lgl_transcription.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/van_der_pol.hpp"
#include "tests/support/paper_problems.hpp"

namespace hps::mpc {
namespace {

struct Scenario {
  std::shared_ptr<const Model> model;
  MpcProblem problem;
  Eigen::VectorXd theta;
};

Scenario scenario(bool cstr) {
  if (cstr) return {testing::cstr_model(), testing::cstr_problem(), Eigen::Vector2d(7.5e10, -4.9e4)};
  return {testing::vdp_model(), testing::vdp_problem(), Eigen::Vector2d(0.004, 0.3)};
}

class LagrangianHessian : public ::testing::TestWithParam<bool> {};

TEST_P(LagrangianHessian, MatchesCentralDifferencesOfTheLagrangianGradient) {
  const Scenario s = scenario(GetParam());
  LglTranscription nlp(s.model, s.problem);
  nlp.set_parameters(s.theta, design_terminal(*s.model, s.theta, s.problem));
  nlp.set_initial_state(s.problem.initial_state);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  const int n = nlp.variable_count(), m = nlp.defect_count();
  Eigen::VectorXd z(n), y(m);
  for (int i = 0; i < n; ++i) z(i) = unit(rng);
  // Multipliers of the size the SQP sees (the CSTR's reach ~10, VdP's ~1e4).
  for (int i = 0; i < m; ++i) y(i) = (GetParam() ? 20.0 : 2e4) * unit(rng);
  const double mu = 3.7;

  const auto lagrangian_gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd g, tg, c(m);
    Eigen::MatrixXd jac;
    nlp.cost(v, &g);
    nlp.defects(v, c, &jac);
    nlp.terminal_constraint(v, &tg);
    return Eigen::VectorXd(g + jac.transpose() * y + mu * tg);
  };
  Eigen::MatrixXd h(n, n), differences(n, n);
  nlp.lagrangian_hessian(z, y, mu, h);
  const double step = 1e-5;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd zp = z, zm = z;
    zp(j) += step;
    zm(j) -= step;
    differences.col(j) = (lagrangian_gradient(zp) - lagrangian_gradient(zm)) / (2.0 * step);
  }
  const double scale = differences.cwiseAbs().maxCoeff();
  EXPECT_LT((h - differences).cwiseAbs().maxCoeff(), 1e-7 * scale);
  EXPECT_TRUE((h.array() == h.transpose().array()).all());  // exactly symmetric

  // Block diagonal by node: zero outside the blocks, and the blocks tile z.
  Eigen::MatrixXd outside = h;
  int covered = 0;
  for (int k = 0; k < nlp.nodes(); ++k) {
    EXPECT_EQ(nlp.block_offset(k), covered);
    outside.block(nlp.block_offset(k), nlp.block_offset(k), nlp.block_size(k), nlp.block_size(k)).setZero();
    covered += nlp.block_size(k);
  }
  EXPECT_EQ(covered, n);
  EXPECT_EQ(outside.cwiseAbs().maxCoeff(), 0.0);
  // And the model's curvature is really in it: with y = 0 the Hessian changes.
  Eigen::MatrixXd h0(n, n);
  nlp.lagrangian_hessian(z, Eigen::VectorXd::Zero(m), mu, h0);
  EXPECT_GT((h - h0).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

INSTANTIATE_TEST_SUITE_P(BothScenarios, LagrangianHessian, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Cstr" : "VanDerPol"; });

}  // namespace
}  // namespace hps::mpc
