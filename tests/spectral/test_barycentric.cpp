#include "hps/spectral/barycentric.hpp"
#include "hps/spectral/lgl.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hps::spectral {
namespace {

double cubic(double x) { return 2.0 * x * x * x - x * x + 0.5 * x - 3.0; }

TEST(Barycentric, ExactOnPolynomialsOfTheNodeDegree) {
  const LglRule rule = lgl_rule(4);
  const BarycentricInterpolant interpolant(rule.nodes);
  Eigen::VectorXd values(4);
  for (int i = 0; i < 4; ++i) values(i) = cubic(rule.nodes(i));
  for (double x : {-0.9, -0.3, 0.0, 0.123, 0.77, 1.0, 1.4}) {
    EXPECT_NEAR(interpolant(values, x), cubic(x), 1e-13) << x;  // 1.4: extrapolation is exact too
  }
}

TEST(Barycentric, BasisIsKroneckerAtNodesAndPartitionOfUnity) {
  const LglRule rule = lgl_rule(7);
  const BarycentricInterpolant interpolant(rule.nodes);
  for (int j = 0; j < 7; ++j) {
    const Eigen::RowVectorXd l = interpolant.basis(rule.nodes(j));
    for (int k = 0; k < 7; ++k) EXPECT_EQ(l(k), j == k ? 1.0 : 0.0);
  }
  EXPECT_NEAR(interpolant.basis(0.31).sum(), 1.0, 1e-15);
}

TEST(Barycentric, InterpolationMatrixShiftsASmoothFunction) {
  // The MPC warm start: values on LGL nodes of one horizon, evaluated on the
  // nodes of a horizon shifted by 10 % of its length.
  const LglRule rule = lgl_rule(16);
  const Eigen::VectorXd shifted = (rule.nodes.array() + 0.2).cwiseMin(1.0);
  const Eigen::MatrixXd m = interpolation_matrix(rule.nodes, shifted);
  const Eigen::VectorXd f = rule.nodes.array().sin();
  const Eigen::VectorXd exact = shifted.array().sin();
  EXPECT_LT((m * f - exact).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NEAR(m.row(3).sum(), 1.0, 1e-14);
}

TEST(Barycentric, RejectsRepeatedNodes) {
  Eigen::VectorXd nodes(3);
  nodes << 0.0, 0.5, 0.5;
  EXPECT_THROW(BarycentricInterpolant{nodes}, std::invalid_argument);
}

}  // namespace
}  // namespace hps::spectral
