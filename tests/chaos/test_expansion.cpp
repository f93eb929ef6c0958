// Polynomial chaos expansions of functions with known moments and Sobol
// indices.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "hps/chaos/distribution.hpp"
#include "hps/chaos/expansion.hpp"
#include "hps/chaos/fourth_power_quadrature.hpp"
#include "hps/chaos/projection.hpp"
#include "hps/chaos/grid.hpp"
#include "hps/chaos/smolyak_grid.hpp"

namespace hps::chaos {
namespace {

using std::numbers::e;
using std::numbers::pi;

// Values of f at every grid node: a Q × M matrix.
template <class F>
Eigen::MatrixXd sample(const Grid& grid, int outputs, F&& f) {
  Eigen::MatrixXd values(outputs, grid.size());
  for (int j = 0; j < grid.size(); ++j) values.col(j) = f(Eigen::VectorXd(grid.nodes.col(j)));
  return values;
}

// One output, as a fixed-size vector (a dynamic one of size 1 trips GCC 12's
// -Warray-bounds on Eigen's vectorized copy, a known false positive).
Eigen::Matrix<double, 1, 1> scalar(double v) { return Eigen::Matrix<double, 1, 1>(v); }

TEST(Expansion, ExponentialOfAGaussianConvergesToLognormalMoments) {
  // y = e^ξ, ξ ~ N(0, 1): a_k = e^{1/2} / √(k!), mean e^{1/2}, variance
  // e² - e; the order-p variance misses e Σ_{k>p} 1/k!.
  const Grid grid = tensor_grid({Germ::hermite()}, {40});
  const Eigen::MatrixXd y =
      sample(grid, 1, [](const Eigen::VectorXd& xi) { return scalar(std::exp(xi[0])); });
  double previous_error = std::numeric_limits<double>::infinity();
  for (int p = 1; p <= 10; ++p) {
    const Expansion pce =
        project(PolynomialBasis({Germ::hermite()}, MultiIndexSet::total_degree(1, p)), grid, y);
    double factorial = 1, tail = 0;
    for (int k = 1; k <= p; ++k) {
      factorial *= k;
      EXPECT_NEAR(pce.coefficients()(k, 0), std::sqrt(e / factorial), 1e-13) << "k=" << k;
    }
    for (int k = p + 1; k <= 40; ++k) tail += 1.0 / std::tgamma(k + 1.0);
    EXPECT_NEAR(pce.mean()[0], std::sqrt(e), 1e-14);
    EXPECT_NEAR(pce.variance()[0], e * e - e - e * tail, 1e-13) << "p=" << p;
    const double error = std::abs(pce.variance()[0] - (e * e - e));
    EXPECT_LT(error, previous_error) << "p=" << p;
    previous_error = error;
  }
  // At order 10 the relative variance error is e Σ_{k>10} 1/k! / (e² - e) ≈ 1.6e-8.
  EXPECT_LT(previous_error / (e * e - e), 2e-8);
  EXPECT_GT(previous_error / (e * e - e), 1e-8);
}

TEST(Expansion, IshigamiMomentsAndSobolIndices) {
  // f = sin x1 + a sin² x2 + b x3⁴ sin x1 on U[-π, π]³, x = π ξ.
  const double a = 7, b = 0.1;
  const double pi4 = std::pow(pi, 4), pi8 = std::pow(pi, 8);
  const double v1 = 0.5 * std::pow(1 + b * pi4 / 5, 2), v2 = a * a / 8;
  const double v13 = b * b * pi8 * (1.0 / 18 - 1.0 / 50);
  const double v = v1 + v2 + v13;
  ASSERT_NEAR(v, a * a / 8 + b * pi4 / 5 + b * b * pi8 / 18 + 0.5, 1e-12);

  const std::vector<Germ> germs(3, Germ::legendre());
  // sin² x2 = (1 - cos 2 x2)/2 has Legendre coefficients falling like
  // π^k/k!, so the total degree sets the accuracy: observed relative errors
  // of mean, variance and indices 5e-9 at degree 12, ≤ 5e-15 at 16 and 20.
  // The 24-point rule per dimension is exact for Φ_j Φ_k up to degree 47 per
  // variable, and its aliasing error on the transcendental parts is below
  // rounding.
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(3, 20));
  const Grid grid = tensor_grid(germs, {24, 24, 24});
  const Expansion pce = project(basis, grid, sample(grid, 1, [&](const Eigen::VectorXd& xi) {
                                  const Eigen::Vector3d x = pi * xi;
                                  return scalar(std::sin(x[0]) + a * std::pow(std::sin(x[1]), 2) +
                                                b * std::pow(x[2], 4) * std::sin(x[0]));
                                }));

  const double tolerance = 1e-12;  // observed ≤ 5e-15
  EXPECT_NEAR(pce.mean()[0], a / 2, tolerance * a / 2);
  EXPECT_NEAR(pce.variance()[0], v, tolerance * v);
  const Eigen::MatrixXd s1 = pce.first_order_sobol(), st = pce.total_sobol();
  ASSERT_EQ(s1.rows(), 3);
  ASSERT_EQ(s1.cols(), 1);
  EXPECT_NEAR(s1(0, 0), v1 / v, tolerance);
  EXPECT_NEAR(s1(1, 0), v2 / v, tolerance);
  EXPECT_NEAR(s1(2, 0), 0.0, tolerance);
  EXPECT_NEAR(st(0, 0), (v1 + v13) / v, tolerance);
  EXPECT_NEAR(st(1, 0), v2 / v, tolerance);
  EXPECT_NEAR(st(2, 0), v13 / v, tolerance);
  // The commonly quoted rounded values.
  EXPECT_NEAR(s1(0, 0), 0.3139, 1e-4);
  EXPECT_NEAR(s1(1, 0), 0.4424, 1e-4);
  EXPECT_NEAR(st(2, 0), 0.2437, 1e-4);
}

TEST(Expansion, SobolIndicesOfAPolynomialAreExact) {
  // y = ξ1 + 2 ξ2 + ξ1 ξ2 (Hermite): V = 1 + 4 + 1.
  const std::vector<Germ> germs(2, Germ::hermite());
  const Grid grid = tensor_grid(germs, {3, 3});
  const Expansion pce = project(PolynomialBasis(germs, MultiIndexSet::total_degree(2, 2)), grid,
                                sample(grid, 1, [](const Eigen::VectorXd& x) {
                                  return scalar(x[0] + 2 * x[1] + x[0] * x[1]);
                                }));
  EXPECT_NEAR(pce.variance()[0], 6, 1e-14);
  EXPECT_NEAR(pce.first_order_sobol()(0, 0), 1.0 / 6, 1e-15);
  EXPECT_NEAR(pce.first_order_sobol()(1, 0), 4.0 / 6, 1e-15);
  EXPECT_NEAR(pce.total_sobol()(0, 0), 2.0 / 6, 1e-15);
  EXPECT_NEAR(pce.total_sobol()(1, 0), 5.0 / 6, 1e-15);
}

TEST(Expansion, SkewnessAndKurtosisOfKnownChaos) {
  // ξ², ξ ~ N(0, 1), is χ²(1): mean 1, variance 2, skewness √8, kurtosis 15.
  {
    const Grid grid = tensor_grid({Germ::hermite()}, {3});
    const Expansion pce =
        project(PolynomialBasis({Germ::hermite()}, MultiIndexSet::total_degree(1, 2)), grid,
                sample(grid, 1, [](const Eigen::VectorXd& x) { return scalar(x[0] * x[0]); }));
    EXPECT_NEAR(pce.mean()[0], 1, 1e-14);
    EXPECT_NEAR(pce.variance()[0], 2, 1e-14);
    const HigherMoments m = pce.higher_moments();
    EXPECT_FALSE(m.sparse);
    EXPECT_EQ(m.quadrature_nodes, 5);  // 2 p + 1
    EXPECT_NEAR(m.skewness[0], std::sqrt(8.0), 1e-13);
    EXPECT_NEAR(m.kurtosis[0], 15, 1e-12);
    EXPECT_EQ(pce.skewness(), m.skewness);
    EXPECT_EQ(pce.kurtosis(), m.kurtosis);
  }
  // Gamma(k, s) through its Laguerre germ: skewness 2/√k, kurtosis 3 + 6/k.
  // Beta(p, q) through its Jacobi germ: the textbook skewness and kurtosis.
  // Several outputs at once: the germ value itself, mapped by from_germ.
  struct Case {
    Distribution d;
    double skewness, kurtosis;
  };
  const double p = 2, q = 5;
  const std::vector<Case> cases{
      {Distribution::gamma(3, 2), 2 / std::sqrt(3.0), 5},
      {Distribution::beta(p, q, -1, 3),
       2 * (q - p) * std::sqrt(p + q + 1) / ((p + q + 2) * std::sqrt(p * q)),
       3 + 6 * ((p - q) * (p - q) * (p + q + 1) - p * q * (p + q + 2)) /
               (p * q * (p + q + 2) * (p + q + 3))},
      {Distribution::normal(1, 3), 0, 3},
      {Distribution::uniform(-2, 4), 0, 1.8},
  };
  for (const Case& c : cases) {
    const Grid grid = tensor_grid({c.d.germ()}, {2});
    const Expansion pce = project(
        PolynomialBasis({c.d.germ()}, MultiIndexSet::total_degree(1, 1)), grid,
        sample(grid, 1, [&](const Eigen::VectorXd& x) { return scalar(c.d.from_germ(x[0])); }));
    EXPECT_NEAR(pce.mean()[0], c.d.mean(), 1e-13 * std::max(1.0, std::abs(c.d.mean())))
        << c.d.kind_name();
    EXPECT_NEAR(pce.variance()[0], c.d.variance(), 1e-13 * c.d.variance()) << c.d.kind_name();
    EXPECT_NEAR(pce.skewness()[0], c.skewness, 1e-12) << c.d.kind_name();
    EXPECT_NEAR(pce.kurtosis()[0], c.kurtosis, 1e-12) << c.d.kind_name();
  }
}

TEST(Expansion, HigherMomentsUseASmolyakRuleInHighDimension) {
  // 8 inputs, total degree 2: the tensor rule would need 5^8 = 390625 nodes,
  // so the Smolyak grid of level 4 (exact to total degree 9 ≥ 8) is used.
  // Outputs: Σ ξ_i² ~ χ²(8) (skewness 1, kurtosis 4.5) and ξ1 ξ2 (skewness 0,
  // kurtosis E ξ1⁴ E ξ2⁴ = 9).
  const std::vector<Germ> germs(8, Germ::hermite());
  const Grid grid = smolyak_grid(germs, 2);
  const Expansion pce = project(PolynomialBasis(germs, MultiIndexSet::total_degree(8, 2)), grid,
                                sample(grid, 2, [](const Eigen::VectorXd& x) {
                                  return Eigen::Vector2d(x.squaredNorm(), x[0] * x[1]);
                                }));
  EXPECT_NEAR(pce.mean()[0], 8, 1e-12);
  EXPECT_NEAR(pce.variance()[0], 16, 1e-11);
  EXPECT_NEAR(pce.variance()[1], 1, 1e-12);
  const HigherMoments m = pce.higher_moments();
  EXPECT_TRUE(m.sparse);
  EXPECT_EQ(m.quadrature_nodes, smolyak_grid(germs, 4).size());
  EXPECT_NEAR(m.skewness[0], 1, 1e-10);
  EXPECT_NEAR(m.kurtosis[0], 4.5, 1e-10);
  EXPECT_NEAR(m.skewness[1], 0, 1e-10);
  EXPECT_NEAR(m.kurtosis[1], 9, 1e-10);
}

TEST(FourthPowerQuadrature, RuleOfManyBlocksAndEachOutputItsOwnBits) {
  // Degree 12 in each of 2 dimensions: a 25 × 25 = 625-node rule; degree 20:
  // 41 × 41 = 1681 nodes, more than one block of the tabulated basis (1024).
  // ξ1² + ξ2² of two normal germs is χ²(2), an exponential of mean 2:
  // skewness 2, kurtosis 9; ξ1 · ξ2 has skewness 0 and kurtosis 9.
  const std::vector<Germ> germs(2, Germ::hermite());
  for (const int degree : {12, 20}) {
    const Grid grid = tensor_grid(germs, {degree + 1, degree + 1});
    const PolynomialBasis basis(germs, MultiIndexSet::total_degree(2, degree));
    const Expansion pce = project(basis, grid, sample(grid, 3, [](const Eigen::VectorXd& x) {
                                    return Eigen::Vector3d(x.squaredNorm(), x[0] * x[1], std::sin(x[0]) + x[1]);
                                  }));
    const FourthPowerQuadrature quadrature(basis);
    EXPECT_EQ(quadrature.rule().size(), (2 * degree + 1) * (2 * degree + 1));
    const HigherMoments m = quadrature.moments(pce);
    EXPECT_NEAR(m.skewness[0], 2, 1e-10) << degree;
    EXPECT_NEAR(m.kurtosis[0], 9, 1e-9) << degree;
    EXPECT_NEAR(m.skewness[1], 0, 1e-10) << degree;
    EXPECT_NEAR(m.kurtosis[1], 9, 1e-9) << degree;
    EXPECT_EQ(pce.higher_moments().skewness, m.skewness);
    // One output's moments from an expansion of it alone: the same bits.
    const Expansion third(basis, pce.coefficients().rightCols(1));
    EXPECT_EQ(quadrature.moments(third).skewness[0], m.skewness[2]);
    EXPECT_EQ(quadrature.moments(third).kurtosis[0], m.kurtosis[2]);
  }
  const PolynomialBasis other(germs, MultiIndexSet::total_degree(2, 3));
  EXPECT_THROW(FourthPowerQuadrature(PolynomialBasis(germs, MultiIndexSet::total_degree(2, 2)))
                   .moments(Expansion(other, Eigen::MatrixXd::Ones(other.size(), 1))),
               std::invalid_argument);
}

TEST(Expansion, ZeroVarianceGivesNaNShapeAndSobol) {
  // A constant output (like x(t = 0) of every closed loop) next to a varying one.
  const std::vector<Germ> germs(2, Germ::legendre());
  const Grid grid = tensor_grid(germs, {6, 6});
  const Expansion pce = project(PolynomialBasis(germs, MultiIndexSet::total_degree(2, 4)), grid,
                                sample(grid, 2, [](const Eigen::VectorXd& x) {
                                  return Eigen::Vector2d(0.27, x[0] + x[1] * x[1]);
                                }));
  EXPECT_NEAR(pce.mean()[0], 0.27, 1e-15);
  EXPECT_LT(pce.variance()[0], 1e-28);
  EXPECT_TRUE(std::isnan(pce.skewness()[0]));
  EXPECT_TRUE(std::isnan(pce.kurtosis()[0]));
  EXPECT_TRUE(pce.first_order_sobol().col(0).array().isNaN().all());
  EXPECT_TRUE(pce.total_sobol().col(0).array().isNaN().all());
  EXPECT_FALSE(std::isnan(pce.skewness()[1]));
  EXPECT_FALSE(pce.total_sobol().col(1).array().isNaN().any());
  // All-zero output: variance exactly 0, still NaN (not a division warning).
  const Expansion zero(PolynomialBasis(germs, MultiIndexSet::total_degree(2, 1)),
                       Eigen::MatrixXd::Zero(3, 1));
  EXPECT_TRUE(std::isnan(zero.kurtosis()[0]));
}

TEST(Expansion, SurrogateReproducesAPolynomialAtNewPoints) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::laguerre(1), Germ::jacobi(0.5, 0.5)};
  auto f = [](const Eigen::VectorXd& x) {
    return Eigen::Vector2d(1 + x[0] * x[1] - 0.5 * x[2] * x[2] * x[0], x[1] * x[1] * x[1]);
  };
  const Grid grid = tensor_grid(germs, {4, 4, 4});
  const Expansion pce =
      project(PolynomialBasis(germs, MultiIndexSet::total_degree(3, 3)), grid, sample(grid, 2, f));
  Eigen::MatrixXd points(3, 4);
  points << -1.3, 0.2, 2.5, 0.0,  //
      0.1, 3.7, 1.0, 7.0,         //
      -0.9, 0.4, 0.0, 0.99;
  const Eigen::MatrixXd batch = pce.evaluate_batch(points);
  ASSERT_EQ(batch.rows(), 2);
  ASSERT_EQ(batch.cols(), 4);
  for (int s = 0; s < 4; ++s) {
    const Eigen::VectorXd single = pce.evaluate(points.col(s));
    EXPECT_LT((single - f(points.col(s))).cwiseAbs().maxCoeff(), 1e-11) << s;
    // (Batch and single evaluation sum in different orders.)
    EXPECT_LT((batch.col(s) - single).cwiseAbs().maxCoeff(),
              1e-13 * std::max(1.0, single.cwiseAbs().maxCoeff()))
        << s;
  }
}

TEST(Projection, SpectrumIsTheWeightedSumAndEachRowItsOwnBits) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::legendre()};
  const Grid grid = tensor_grid(germs, {5, 5});
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(2, 4));
  const Eigen::MatrixXd y = sample(grid, 3, [](const Eigen::VectorXd& x) {
    return Eigen::Vector3d(std::exp(0.3 * x[0]), x[1] * x[0], std::cos(x[1]));
  });
  const DiscreteSpectrum spectrum(basis, grid);
  const Eigen::MatrixXd a = spectrum.of(y);
  ASSERT_EQ(a.rows(), basis.size());
  ASSERT_EQ(a.cols(), 3);
  EXPECT_EQ(project(basis, grid, y).coefficients(), a);
  // a_k = Σ β y Φ_k written out, for every coefficient.
  Eigen::VectorXd phi(basis.size());
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(basis.size(), 3);
  for (int j = 0; j < grid.size(); ++j) {
    basis.evaluate(grid.nodes.col(j), phi);
    expected += grid.weights[j] * phi * y.col(j).transpose();
  }
  EXPECT_LT((a - expected).cwiseAbs().maxCoeff(), 1e-15);
  // The gPC finish projects blocks of outputs on separate threads: a row's
  // coefficients must not depend on which rows come with it.
  EXPECT_EQ(spectrum.of(y.middleRows(1, 1)), a.col(1));
  EXPECT_EQ(spectrum.of(y.bottomRows(2)), a.rightCols(2));
}

TEST(Projection, ExactOnALargeGrid) {
  // 1600 nodes: the product's tiles must cover every node and term.
  const std::vector<Germ> germs{Germ::legendre(), Germ::legendre()};
  const Grid grid = tensor_grid(germs, {40, 40});
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(2, 3));
  const Eigen::MatrixXd y = sample(grid, 1, [](const Eigen::VectorXd& x) {
    return Eigen::VectorXd::Constant(1, x[0] * x[0] + x[1]);
  });
  const Eigen::MatrixXd a = DiscreteSpectrum(basis, grid).of(y);
  // ξ_1² + ξ_2 on U[-1, 1]²: mean 1/3; P_1(ξ_2) = √3 ξ_2 → a = 1/√3;
  // P_2(ξ_1) = √5 (3ξ² − 1)/2 → a = 2/(3√5).
  EXPECT_NEAR(a(0, 0), 1.0 / 3.0, 1e-14);
  double linear = 0, quadratic = 0;
  for (int k = 0; k < basis.size(); ++k) {
    if (basis.indices()(k, 0) == 0 && basis.indices()(k, 1) == 1) linear = a(k, 0);
    if (basis.indices()(k, 0) == 2 && basis.indices()(k, 1) == 0) quadratic = a(k, 0);
  }
  EXPECT_NEAR(linear, 1.0 / std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(quadratic, 2.0 / (3.0 * std::sqrt(5.0)), 1e-14);
}

TEST(Expansion, BadArgumentsThrow) {
  const PolynomialBasis basis({Germ::hermite(), Germ::legendre()},
                              MultiIndexSet::total_degree(2, 2));
  EXPECT_THROW(PolynomialBasis({Germ::hermite()}, MultiIndexSet::total_degree(2, 2)),
               std::invalid_argument);
  EXPECT_THROW(Expansion(basis, Eigen::MatrixXd::Zero(5, 1)), std::invalid_argument);
  EXPECT_THROW(Expansion(basis, Eigen::MatrixXd::Zero(6, 0)), std::invalid_argument);
  const Grid grid = tensor_grid(basis.germs(), {2, 2});
  EXPECT_THROW(DiscreteSpectrum(basis, grid).of(Eigen::MatrixXd::Zero(1, 3)), std::invalid_argument);
  EXPECT_THROW(DiscreteSpectrum(basis, tensor_grid({Germ::hermite()}, {4})), std::invalid_argument);
  const Expansion pce(basis, Eigen::MatrixXd::Zero(6, 2));
  EXPECT_THROW(pce.evaluate(Eigen::Vector3d(0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(pce.evaluate_batch(Eigen::MatrixXd::Zero(3, 4)), std::invalid_argument);
  try {
    Eigen::VectorXd phi(4);
    basis.evaluate(Eigen::Vector2d(0, 0), phi);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("phi.size()"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hps::chaos
