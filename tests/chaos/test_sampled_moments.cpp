// Skewness and kurtosis of an expansion from its values at Sobol points,
// against an independent evaluation at the same points and closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <thread>
#include <vector>

#include <boost/random/sobol.hpp>

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/germ.hpp"
#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/polynomial_basis.hpp"
#include "hps/chaos/sampled_moments.hpp"

namespace hps::chaos {
namespace {

// Two outputs on different terms of a total-degree-3 basis in 8 normal
// germs, as a sparse regression leaves them (each quantity its own few
// terms, zero elsewhere), and a third that uses every term.
Expansion sparse_expansion() {
  const std::vector<Germ> germs(8, Germ::hermite());
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(8, 3));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(basis.size(), 3);
  for (int k = 0; k < basis.size(); ++k) {
    if (k % 7 == 0) c(k, 0) = 1.0 / (1.0 + k);
    if (k % 5 == 1) c(k, 1) = std::sin(1.0 + k);
    c(k, 2) = 0.3 * std::cos(0.5 * k);
  }
  c(0, 1) = 2.0;
  return Expansion(basis, c);
}

// The same moments by another route: the expansion at the same points by
// Expansion::evaluate_batch, the central sums in long double.
void independent_moments(const Expansion& e, int samples, Eigen::VectorXd& skewness, Eigen::VectorXd& kurtosis) {
  const int dim = e.basis().dim();
  boost::random::sobol sequence(static_cast<unsigned>(dim));
  Eigen::MatrixXd xi(dim, samples);
  for (int s = 0; s < samples; ++s) {
    for (int i = 0; i < dim; ++i) {
      const double u = (static_cast<double>(static_cast<std::uint64_t>(sequence()) >> 11) + 0.5) * 0x1p-53;
      xi(i, s) = germ_from_unit(e.basis().germs()[static_cast<std::size_t>(i)], u);
    }
  }
  const Eigen::MatrixXd y = e.evaluate_batch(xi);
  const Eigen::VectorXd mean = e.mean();
  skewness.resize(e.outputs());
  kurtosis.resize(e.outputs());
  for (int o = 0; o < e.outputs(); ++o) {
    long double m2 = 0, m3 = 0, m4 = 0;
    for (int s = 0; s < samples; ++s) {
      const long double d = static_cast<long double>(y(o, s)) - mean(o);
      m2 += d * d;
      m3 += d * d * d;
      m4 += d * d * d * d;
    }
    skewness(o) = static_cast<double>((m3 / samples) / std::pow(m2 / samples, 1.5L));
    kurtosis(o) = static_cast<double>((m4 / samples) / ((m2 / samples) * (m2 / samples)));
  }
}

TEST(SampledMoments, EqualAnIndependentEvaluationAtTheSamePoints) {
  const Expansion e = sparse_expansion();
  const int samples = 3000;  // two full chunks of 1024 and a partial one
  const HigherMoments m = sampled_higher_moments(e, samples);
  Eigen::VectorXd skewness, kurtosis;
  independent_moments(e, samples, skewness, kurtosis);
  EXPECT_EQ(m.quadrature_nodes, samples);
  for (int o = 0; o < e.outputs(); ++o) {
    EXPECT_NEAR(m.skewness(o), skewness(o), 1e-12 * std::max(1.0, std::abs(skewness(o)))) << o;
    EXPECT_NEAR(m.kurtosis(o), kurtosis(o), 1e-12 * kurtosis(o)) << o;
  }
}

TEST(SampledMoments, EachOutputItsOwnBitsOnAnyThreads) {
  const Expansion e = sparse_expansion();
  const HigherMoments all = sampled_higher_moments(e, kSampledMomentPoints);
  for (int o = 0; o < e.outputs(); ++o) {
    const HigherMoments one = sampled_higher_moments(Expansion(e.basis(), e.coefficients().col(o)), kSampledMomentPoints);
    EXPECT_EQ(one.skewness(0), all.skewness(o)) << o;
    EXPECT_EQ(one.kurtosis(0), all.kurtosis(o)) << o;
  }
  // The chunks at once on threads of their own, in reverse order.
  const ParallelFor on_threads = [](int n, const std::function<void(int)>& body) {
    std::vector<std::thread> threads;
    for (int i = n - 1; i >= 0; --i) threads.emplace_back(body, i);
    for (std::thread& t : threads) t.join();
  };
  const HigherMoments parallel = sampled_higher_moments(e, kSampledMomentPoints, on_threads);
  EXPECT_EQ(parallel.skewness, all.skewness);
  EXPECT_EQ(parallel.kurtosis, all.kurtosis);
}

TEST(SampledMoments, ClosedFormsOfUniformGerms) {
  // Eight uniform germs on [−1, 1]. y1 = Σ ξ_i (ψ_1 = √3 ξ): skewness 0,
  // kurtosis 3 − 6 / (5 · 8). y2 = ξ_1² (ψ_2 = √5 (3ξ² − 1) / 2, so ξ² =
  // (2ψ_2 / √5 + 1) / 3), whose raw moments are E ξ^{2k} = 1 / (2k + 1).
  // 2^13 points of Boost's (unscrambled) Sobol sequence: y2, of one germ,
  // within 0.5 %; y1, of all eight, within 0.02 (skewness) and 2 %.
  const std::vector<Germ> germs(8, Germ::legendre());
  const PolynomialBasis basis(germs, MultiIndexSet::total_degree(8, 2));
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(basis.size(), 2);
  for (int k = 0; k < basis.size(); ++k) {
    int degree = 0, active = -1;
    for (int i = 0; i < 8; ++i) {
      degree += basis.indices()(k, i);
      if (basis.indices()(k, i) > 0) active = i;
    }
    if (degree == 1) c(k, 0) = 1.0 / std::sqrt(3.0);
    if (degree == 2 && active == 0 && basis.indices()(k, 0) == 2) c(k, 1) = 2.0 / (3.0 * std::sqrt(5.0));
  }
  c(0, 1) = 1.0 / 3.0;
  const Expansion e(basis, c);
  ASSERT_NEAR(e.variance()(0), 8.0 / 3.0, 1e-13);
  const double m1 = 1.0 / 3.0, m2 = 1.0 / 5.0, m3 = 1.0 / 7.0, m4 = 1.0 / 9.0;
  const double var = m2 - m1 * m1;
  ASSERT_NEAR(e.variance()(1), var, 1e-14);
  const double third = m3 - 3 * m1 * m2 + 2 * m1 * m1 * m1;
  const double fourth = m4 - 4 * m1 * m3 + 6 * m1 * m1 * m2 - 3 * m1 * m1 * m1 * m1;
  const HigherMoments m = sampled_higher_moments(e, kSampledMomentPoints);
  EXPECT_NEAR(m.skewness(0), 0.0, 0.02);
  EXPECT_NEAR(m.kurtosis(0), 3.0 - 6.0 / 40.0, 0.02 * 2.85);
  EXPECT_NEAR(m.skewness(1), third / std::pow(var, 1.5), 5e-3 * third / std::pow(var, 1.5));
  EXPECT_NEAR(m.kurtosis(1), fourth / (var * var), 5e-3 * fourth / (var * var));
}

}  // namespace
}  // namespace hps::chaos
