// An expansion's mean and second moment with its first (Hermite) germ
// restricted to an interval, against brute force: a composite Simpson rule
// of the normal density along the interval, the others' Gauss rules across.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/quadrature.hpp"
#include "hps/chaos/slab_moments.hpp"

namespace hps::chaos {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Expansion random_expansion(const std::vector<Germ>& germs, int degree, int outputs, unsigned seed) {
  const MultiIndexSet indices = MultiIndexSet::total_degree(static_cast<int>(germs.size()), degree);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(indices.size(), outputs);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = normal(rng) / (1.0 + i / outputs);
  a.row(0).array() += 3.0;  // a mean well away from the centre
  return Expansion(PolynomialBasis(germs, indices), a);
}

// E f and E (f − centre)² on lower < ξ_0 ≤ upper by brute force.
SlabMoments brute_force(const Expansion& e, double lower, double upper, const Eigen::VectorXd& centre) {
  const double a = std::max(lower, -12.0), b = std::min(upper, 12.0);
  const int steps = 4000;  // even, for Simpson
  const double h = (b - a) / steps;
  const QuadratureRule across1 = gauss_rule(e.basis().germs()[1], 8), across2 = gauss_rule(e.basis().germs()[2], 8);
  SlabMoments m{Eigen::VectorXd::Zero(e.outputs()), Eigen::VectorXd::Zero(e.outputs())};
  double mass = 0.0;
  Eigen::VectorXd x(3);
  for (int s = 0; s <= steps; ++s) {
    x(0) = a + s * h;
    const double simpson = (s == 0 || s == steps) ? 1.0 : (s % 2 == 1 ? 4.0 : 2.0);
    const double w0 = simpson * h / 3.0 * std::exp(-0.5 * x(0) * x(0)) / std::sqrt(2.0 * M_PI);
    mass += w0;
    for (Eigen::Index i = 0; i < across1.nodes.size(); ++i) {
      for (Eigen::Index j = 0; j < across2.nodes.size(); ++j) {
        x(1) = across1.nodes(i);
        x(2) = across2.nodes(j);
        const double w = w0 * across1.weights(i) * across2.weights(j);
        const Eigen::VectorXd y = e.evaluate(x);
        m.mean += w * y;
        m.centred_second_moment += w * (y - centre).cwiseAbs2();
      }
    }
  }
  m.mean /= mass;
  m.centred_second_moment /= mass;
  return m;
}

TEST(SlabMoments, MatchBruteForceInsideAndInTheTails) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::legendre(), Germ::hermite()};
  const Expansion e = random_expansion(germs, 5, 3, 7);
  const Eigen::Vector3d centre(2.5, 3.5, -1.0);
  for (const auto& [lower, upper] : std::vector<std::pair<double, double>>{
           {-0.7, 0.4}, {-kInf, -1.3}, {1.9, kInf}, {2.4, 3.1}}) {
    const SlabMoments exact = slab_moments(e, lower, upper, centre);
    const SlabMoments brute = brute_force(e, lower, upper, centre);
    for (int q = 0; q < 3; ++q) {
      EXPECT_NEAR(exact.mean(q), brute.mean(q), 1e-9 * (1.0 + std::abs(brute.mean(q)))) << lower << " " << upper;
      EXPECT_NEAR(exact.centred_second_moment(q), brute.centred_second_moment(q),
                  1e-9 * brute.centred_second_moment(q))
          << lower << " " << upper;
    }
  }
}

TEST(SlabMoments, OnTheWholeLineTheExpansionsOwnMoments) {
  const std::vector<Germ> germs{Germ::hermite(), Germ::legendre(), Germ::hermite()};
  const Expansion e = random_expansion(germs, 4, 2, 11);
  const Eigen::Vector2d centre(1.0, -2.0);
  const SlabMoments m = slab_moments(e, -kInf, kInf, centre);
  const Eigen::VectorXd second = e.variance() + (e.mean() - centre).cwiseAbs2();
  for (int q = 0; q < 2; ++q) {
    EXPECT_NEAR(m.mean(q), e.mean()(q), 1e-12 * std::abs(e.mean()(q)));
    EXPECT_NEAR(m.centred_second_moment(q), second(q), 1e-12 * second(q));
  }
}

TEST(SlabMoments, RefusesAFirstGermThatIsNotNormalAndAnEmptyInterval) {
  const Expansion legendre_first = random_expansion({Germ::legendre(), Germ::hermite(), Germ::hermite()}, 2, 1, 3);
  EXPECT_THROW(slab_moments(legendre_first, -1.0, 1.0, Eigen::VectorXd::Zero(1)), std::invalid_argument);
  const Expansion e = random_expansion({Germ::hermite(), Germ::hermite(), Germ::hermite()}, 2, 1, 3);
  EXPECT_THROW(slab_moments(e, 1.0, 1.0, Eigen::VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(slab_moments(e, -1.0, 1.0, Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

}  // namespace
}  // namespace hps::chaos
