// Leja rules: nested by construction, exact to degree n − 1 on every germ
// (closed-form moments), and the interpolation on downward-closed sets they
// give (exact on its own polynomial space, mean equal to the sparse
// quadrature).

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hps/chaos/leja.hpp"
#include "hps/chaos/adaptive_sparse_grid.hpp"
#include "hps/chaos/leja_interpolation.hpp"

namespace hps::chaos {
namespace {

// E[ξ^k] in closed form for each germ family.
double leja_test_moment(const Germ& g, int k) {
  switch (g.family) {
    case GermFamily::Hermite: {
      if (k % 2 == 1) return 0;
      double m = 1;
      for (int j = k - 1; j > 1; j -= 2) m *= j;
      return m;
    }
    case GermFamily::Laguerre: {
      double m = 1;
      for (int j = 1; j <= k; ++j) m *= g.alpha + j;
      return m;
    }
    case GermFamily::Jacobi: {
      // No short closed form in ξ (the binomial sum over Beta moments
      // cancels to 1e-10): the 40-point Gauss rule, exact to degree 79.
      const QuadratureRule gauss = gauss_rule(g, 40);
      return (gauss.weights.array() * gauss.nodes.array().pow(k)).sum();
    }
    default: return k % 2 == 1 ? 0.0 : 1.0 / (k + 1);
  }
}

const std::vector<Germ>& all_germs() {
  static const std::vector<Germ> germs{Germ::legendre(), Germ::hermite(), Germ::laguerre(0), Germ::laguerre(1.5),
                                       Germ::jacobi(0.5, 2.0), Germ::jacobi(-0.5, -0.5)};
  return germs;
}

TEST(Leja, SequencesAreNestedAndStartAtTheMean) {
  for (const Germ& g : all_germs()) {
    const std::vector<double> short_run = leja_points(g, 7), long_run = leja_points(g, 25);
    for (std::size_t i = 0; i < short_run.size(); ++i) EXPECT_EQ(short_run[i], long_run[i]) << g.name() << " " << i;
    EXPECT_NEAR(long_run[0], germ_mean(g), 1e-14) << g.name();
    for (std::size_t i = 0; i < long_run.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) EXPECT_GT(std::abs(long_run[i] - long_run[j]), 1e-6) << g.name();
  }
}

TEST(Leja, KnownUniformSequenceStaysOffTheEnds) {
  // From 0, the second point maximizes (1 − x²)^{1/4} |x|: x² = 2/3. No
  // point is an end of [−1, 1] (mapped to ±∞ by unbounded distributions).
  const std::vector<double> x = leja_points(Germ::legendre(), 30);
  EXPECT_NEAR(std::abs(x[1]), std::sqrt(2.0 / 3.0), 1e-7);
  EXPECT_LT(x[2] * x[1], 0.0);
  for (const double v : x) EXPECT_LT(std::abs(v), 1.0 - 1e-4);
}

TEST(Leja, RulesAreExactToDegreeNMinusOne) {
  for (const Germ& g : all_germs()) {
    for (int n : {1, 2, 3, 5, 8, 12, 16}) {
      const QuadratureRule rule = leja_rule(g, n);
      EXPECT_NEAR(rule.weights.sum(), 1.0, 1e-12) << g.name() << " n=" << n;
      for (int k = 0; k < n; ++k) {
        const double exact = leja_test_moment(g, k);
        const double q = (rule.weights.array() * rule.nodes.array().pow(k)).sum();
        // Rounding is relative to the terms summed, not to the result.
        const double size = (rule.weights.array().abs() * rule.nodes.array().abs().pow(k)).sum();
        EXPECT_NEAR(q, exact, 1e-10 * size + 1e-12) << g.name() << " n=" << n << " k=" << k;
      }
      // And not beyond: a Leja rule is no Gauss rule (the degree-n moment is
      // missed, except where a symmetric rule happens to catch odd degrees).
      if (n >= 3 && g.family == GermFamily::Hermite) {
        const int k = n % 2 == 0 ? n : n + 1;
        const double q = (rule.weights.array() * rule.nodes.array().pow(k)).sum();
        EXPECT_GT(std::abs(q - leja_test_moment(g, k)), 1e-6) << "n=" << n;
      }
    }
  }
}

TEST(LejaInterpolation, ReproducesPolynomialsOfItsSet) {
  // f = Σ_{α ∈ I} c_α ξ^α on a downward-closed, non-box set is interpolated
  // exactly, so its mean is exact too.
  const std::vector<Germ> germs{Germ::hermite(), Germ::legendre()};
  const MultiIndexSet set = MultiIndexSet::from_indices({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 1}, {1, 1}, {0, 2}});
  const LejaInterpolation leja(germs);
  const Eigen::MatrixXd x = leja.nodes(set);
  const auto f = [](const Eigen::VectorXd& p) {
    return 1 + p(0) - 0.5 * p(0) * p(0) + 0.25 * std::pow(p(0), 3) + p(1) + 2 * p(0) * p(1) + 3 * p(1) * p(1);
  };
  Eigen::MatrixXd values(1, set.size());
  for (int k = 0; k < set.size(); ++k) values(0, k) = f(x.col(k));
  const Expansion e = leja.interpolate(set, values);
  // E[f] = 1 − 0.5 + 3/3 = 1.5; surrogate equals f off the nodes too.
  EXPECT_NEAR(e.mean()(0), 1.5, 1e-12);
  const Eigen::Vector2d probe(0.3, -0.7);
  EXPECT_NEAR(e.evaluate(probe)(0), f(probe), 1e-12);
  EXPECT_NEAR(leja.quadrature_weights(set).dot(values.row(0).transpose()), 1.5, 1e-12);
  EXPECT_NEAR(leja.quadrature_weights(set).sum(), 1.0, 1e-12);
}

TEST(LejaGrid, TensorBoxIsExactPerDimensionAndNested) {
  // A box of 4 × 3 Leja points integrates ξ_1^a ξ_2^b exactly for a ≤ 3,
  // b ≤ 2; its nodes contain those of the 3 × 2 box (nested).
  const std::vector<Germ> germs{Germ::legendre(), Germ::hermite()};
  const LejaInterpolation leja(germs);
  const MultiIndexSet box = MultiIndexSet::tensor({3, 2}), smaller = MultiIndexSet::tensor({2, 1});
  const Eigen::MatrixXd x = leja.nodes(box), xs = leja.nodes(smaller);
  for (int k = 0; k < smaller.size(); ++k) {
    bool found = false;
    for (int j = 0; j < box.size(); ++j) found = found || x.col(j) == xs.col(k);
    EXPECT_TRUE(found) << k;
  }
  const Eigen::VectorXd w = leja.quadrature_weights(box);
  for (int a = 0; a <= 3; ++a) {
    for (int b = 0; b <= 2; ++b) {
      const double exact = leja_test_moment(germs[0], a) * leja_test_moment(germs[1], b);
      const double q = (w.array() * x.row(0).transpose().array().pow(a) * x.row(1).transpose().array().pow(b)).sum();
      EXPECT_NEAR(q, exact, 1e-12) << a << " " << b;
    }
  }
}

TEST(LejaGrid, FixedGridEstimatesByTheGridOneLevelLower) {
  // exp(ξ_1 + 0.5 ξ_2) on U[-1, 1]²: E = sinh(1) · 2 sinh(0.5) / 1 per axis.
  const LejaInterpolation leja({Germ::legendre(), Germ::legendre()});
  const auto f = [](const Eigen::MatrixXd& x) {
    Eigen::MatrixXd y(1, x.cols());
    for (Eigen::Index k = 0; k < x.cols(); ++k) y(0, k) = std::exp(x(0, k) + 0.5 * x(1, k));
    return y;
  };
  const double mean = std::sinh(1.0) * (2 * std::sinh(0.5));
  for (int level : {4, 6, 8}) {
    const MultiIndexSet points = MultiIndexSet::total_degree(2, level);
    std::vector<std::vector<int>> lower;
    for (int k = 0; k < points.size(); ++k)
      if (points.total_degree_of(k) < level) lower.emplace_back(points.indices().row(k).begin(), points.indices().row(k).end());
    const AdaptiveSparseGridResult r = leja_grid(leja, points, lower, f);
    EXPECT_EQ(r.stop, AdaptiveStop::Fixed);
    EXPECT_EQ(r.set.size(), points.size());
    EXPECT_LE(std::abs(r.mean(0) - mean), r.mean_error(0)) << level;
    EXPECT_LT(r.mean_error(0), 1e-2 * std::pow(0.1, level - 4)) << level;
  }
}

TEST(LejaInterpolation, RejectsSetsWithGaps) {
  const LejaInterpolation leja({Germ::legendre(), Germ::legendre()});
  const MultiIndexSet gap = MultiIndexSet::from_indices({{0, 0}, {0, 2}});
  EXPECT_FALSE(gap.downward_closed());
  EXPECT_THROW(leja.interpolate(gap, Eigen::MatrixXd::Ones(1, 2)), std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
