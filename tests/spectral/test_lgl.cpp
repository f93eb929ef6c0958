#include "hps/spectral/lgl.hpp"
#include "hps/spectral/time_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

namespace hps::spectral {
namespace {

TEST(LglRule, FourPointsMatchClosedForm) {
  const LglRule rule = lgl_rule(4);
  const double s = 1.0 / std::sqrt(5.0);
  const std::vector<double> nodes{-1.0, -s, s, 1.0};
  const std::vector<double> weights{1.0 / 6, 5.0 / 6, 5.0 / 6, 1.0 / 6};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(rule.nodes(i), nodes[i], 1e-15);
    EXPECT_NEAR(rule.weights(i), weights[i], 1e-15);
  }
}

TEST(LglRule, FiveAndSixPointsMatchClosedForm) {
  const LglRule five = lgl_rule(5);
  const double a = std::sqrt(3.0 / 7.0);
  const std::vector<double> n5{-1, -a, 0, a, 1}, w5{0.1, 49.0 / 90, 32.0 / 45, 49.0 / 90, 0.1};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(five.nodes(i), n5[i], 1e-15);
    EXPECT_NEAR(five.weights(i), w5[i], 1e-15);
  }
  const LglRule six = lgl_rule(6);
  const double r7 = std::sqrt(7.0);
  const double inner = std::sqrt(1.0 / 3 - 2 * r7 / 21), outer = std::sqrt(1.0 / 3 + 2 * r7 / 21);
  const std::vector<double> n6{-1, -outer, -inner, inner, outer, 1};
  const std::vector<double> w6{1.0 / 15, (14 - r7) / 30, (14 + r7) / 30, (14 + r7) / 30, (14 - r7) / 30, 1.0 / 15};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(six.nodes(i), n6[i], 1e-15);
    EXPECT_NEAR(six.weights(i), w6[i], 1e-15);
  }
}

// The interior LGL nodes are the zeros of the Jacobi polynomial P^(1,1)_{N-2}:
// an independent computation by Golub–Welsch on its Jacobi matrix.
Eigen::VectorXd interior_nodes_by_golub_welsch(int points) {
  const int m = points - 2;
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(m, m);
  for (int k = 1; k < m; ++k) {
    // P^(1,1) recurrence: off-diagonal sqrt(k(k+2)/((2k+1)(2k+3))).
    const double b = std::sqrt(k * (k + 2.0) / ((2.0 * k + 1.0) * (2.0 * k + 3.0)));
    jacobi(k, k - 1) = jacobi(k - 1, k) = b;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi);
  return solver.eigenvalues();
}

TEST(LglRule, MatchesGolubWelschUpTo64Points) {
  for (int points : {3, 7, 10, 20, 33, 64}) {
    const LglRule rule = lgl_rule(points);
    const Eigen::VectorXd interior = interior_nodes_by_golub_welsch(points);
    for (int i = 0; i < points - 2; ++i) EXPECT_NEAR(rule.nodes(i + 1), interior(i), 1e-14) << points;
    EXPECT_NEAR(rule.weights.sum(), 2.0, 1e-14) << points;
  }
}

TEST(LglRule, IntegratesPolynomialsToDegree2NMinus3) {
  for (int points : {2, 3, 4, 10, 25, 64}) {
    const LglRule rule = lgl_rule(points);
    for (int degree = 0; degree <= 2 * points - 3; ++degree) {
      const double exact = degree % 2 == 1 ? 0.0 : 2.0 / (degree + 1);
      const double quad = rule.weights.dot(rule.nodes.array().pow(degree).matrix());
      EXPECT_NEAR(quad, exact, 1e-14) << "N=" << points << " degree=" << degree;
    }
  }
  // ...and not beyond: degree 2N-2 is where the rule stops being exact.
  const LglRule rule = lgl_rule(4);
  const double quad6 = rule.weights.dot(rule.nodes.array().pow(6).matrix());
  EXPECT_GT(std::abs(quad6 - 2.0 / 7), 1e-3);
}

TEST(LglRule, RejectsTooFewPoints) {
  EXPECT_THROW(lgl_rule(1), std::invalid_argument);
  EXPECT_THROW(lgl_rule(0), std::invalid_argument);
}

TEST(LglDifferentiation, ExactOnPolynomialsUpToDegreeNMinus1) {
  for (int points : {2, 4, 10, 16}) {
    const LglRule rule = lgl_rule(points);
    const Eigen::MatrixXd d = lgl_differentiation_matrix(rule.nodes);
    for (int degree = 0; degree <= points - 1; ++degree) {
      const Eigen::VectorXd f = rule.nodes.array().pow(degree);
      const Eigen::VectorXd exact =
          degree == 0 ? Eigen::VectorXd::Zero(points)
                      : Eigen::VectorXd(degree * rule.nodes.array().pow(degree - 1));
      EXPECT_LT((d * f - exact).cwiseAbs().maxCoeff(), 1e-11) << "N=" << points << " degree=" << degree;
    }
  }
}

TEST(LglDifferentiation, CornerEntriesMatchPaperEquation18) {
  const int points = 10;
  const Eigen::MatrixXd d = lgl_differentiation_matrix(lgl_rule(points).nodes);
  const double corner = (points - 1.0) * points / 4.0;
  EXPECT_NEAR(d(0, 0), -corner, 1e-11);
  EXPECT_NEAR(d(points - 1, points - 1), corner, 1e-11);
}

TEST(LglSpectralConvergence, DerivativeAndQuadratureOfSmoothFunctions) {
  const LglRule rule = lgl_rule(20);
  const Eigen::MatrixXd d = lgl_differentiation_matrix(rule.nodes);
  const Eigen::VectorXd e = rule.nodes.array().exp();
  const Eigen::VectorXd s = rule.nodes.array().sin();
  const Eigen::VectorXd c = rule.nodes.array().cos();
  EXPECT_LT((d * e - e).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((d * s - c).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(rule.weights.dot(e), std::exp(1.0) - std::exp(-1.0), 1e-14);
  EXPECT_NEAR(rule.weights.dot(c), 2.0 * std::sin(1.0), 1e-14);
  // The error falls faster than any power: at 8 points it is still visible.
  const LglRule coarse = lgl_rule(8);
  const Eigen::VectorXd ec = coarse.nodes.array().exp();
  const double coarse_error = (lgl_differentiation_matrix(coarse.nodes) * ec - ec).cwiseAbs().maxCoeff();
  EXPECT_GT(coarse_error, 1e-8);
}

TEST(TimeMap, ScalesDerivativesAndWeights) {
  const TimeMap map(2.0, 2.5);
  EXPECT_DOUBLE_EQ(map.to_time(-1.0), 2.0);
  EXPECT_DOUBLE_EQ(map.to_time(1.0), 2.5);
  EXPECT_NEAR(map.to_tau(map.to_time(0.3)), 0.3, 1e-15);
  const LglRule rule = lgl_rule(12);
  const Eigen::MatrixXd d = lgl_differentiation_matrix(rule.nodes);
  Eigen::VectorXd t(rule.nodes.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) t(i) = map.to_time(rule.nodes(i));
  const Eigen::VectorXd f = t.array().exp();
  // d/dt e^t = e^t on [2, 2.5]; ∫ e^t dt = e^2.5 - e^2.
  EXPECT_LT((map.derivative_scale() * d * f - f).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(map.weight_scale() * rule.weights.dot(f), std::exp(2.5) - std::exp(2.0), 1e-12);
  EXPECT_THROW(TimeMap(1.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace hps::spectral
