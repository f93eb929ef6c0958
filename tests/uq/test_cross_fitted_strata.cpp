// The stratified control variate from one surrogate of every slab's closed
// loops (engine/uq/methods/cross_fitted_strata.hpp): over repetitions of
// stratified draws of a closed-form function with a kink inside one slab,
// errors of the size of the standard errors, and those far below the
// stratified sample's own.
//
// The draws carry a little noise of their own. Without it the surrogate's
// residual is its misfit, which lies mostly in the outer slabs' far tails
// where few of 60 draws go, and a design's standard errors are then often
// too small (the mean's RMS z 1.5 here: docs/many-parameters.md, "A
// standard error from the runs themselves").

#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "hps/uq/methods/cross_fitted_strata.hpp"
#include "hps/uq/methods/sparse_fit.hpp"
#include "hps/uq/methods/stratified_moments.hpp"

namespace hps::uq {
namespace {

constexpr double kKink = 0.5;
constexpr double kNoise = 0.1;

// f(w) = g(w0) + w1² + 0.2 w0 w2 + 0.1 w3, g(x) = exp(0.3 x) + 0.5 max(0, x − a),
// w ~ N(0, I₄): the terms after g are uncorrelated with g and each other, so
// Var f = Var g + 2 + 0.04 + 0.01, and g's moments are closed forms.
double f(double w0, double w1, double w2, double w3) {
  return std::exp(0.3 * w0) + 0.5 * std::max(0.0, w0 - kKink) + w1 * w1 + 0.2 * w0 * w2 + 0.1 * w3;
}

struct Truth {
  double mean, variance;
};

Truth truth() {
  const boost::math::normal n;
  const double a = kKink, tail = boost::math::cdf(boost::math::complement(n, a));
  const double eg = std::exp(0.045) + 0.5 * (boost::math::pdf(n, a) - a * tail);
  const double cross = std::exp(0.045) * (boost::math::pdf(n, a - 0.3) +
                                          (0.3 - a) * boost::math::cdf(boost::math::complement(n, a - 0.3)));
  const double hinge2 = (1.0 + a * a) * tail - a * boost::math::pdf(n, a);
  const double eg2 = std::exp(0.18) + cross + 0.25 * hinge2;
  return {eg + 1.0, eg2 - eg * eg + 2.05 + kNoise * kNoise};
}

TEST(CrossFittedStrata, ErrorsOverRepetitionsAreTheSizeOfTheStandardErrors) {
  const boost::math::normal normal;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Slab> slabs;
  const std::vector<double> cuts{-inf, -1.0, 0.3, 1.2, inf};  // the kink inside the third slab
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    Slab s;
    s.lower = cuts[k];
    s.upper = cuts[k + 1];
    s.mass = (k + 2 < cuts.size() ? boost::math::cdf(normal, s.upper) : 1.0) -
             (k > 0 ? boost::math::cdf(normal, s.lower) : 0.0);
    slabs.push_back(s);
  }
  const std::vector<double> masses = slab_masses(slabs);
  const Truth exact = truth();
  const chaos::ParallelFor parallel_for = parallel_for_on_threads(1);
  const std::vector<chaos::Germ> germs(4, chaos::Germ::hermite());
  GpcOptions options;

  constexpr int kRepetitions = 80, kDraws = 60;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss;
  double mean_z2 = 0.0, mean_se_ratio = 0.0, variance_se_ratio = 0.0;
  std::vector<double> variance_abs_z;
  int mean_inside = 0, variance_inside = 0;
  for (int r = 0; r < kRepetitions; ++r) {
    std::vector<SlabSample> samples;
    for (const Slab& s : slabs) {
      // The germ points: w itself (standard normal germs, n = e_0).
      SlabSample sample{Eigen::MatrixXd(4, kDraws), Eigen::MatrixXd(4, kDraws), Eigen::MatrixXd(1, kDraws)};
      const double low = std::isfinite(s.lower) ? boost::math::cdf(normal, s.lower) : 0.0;
      for (int j = 0; j < kDraws; ++j) {
        const double u = std::max(uniform(rng), 1e-12);
        sample.xi(0, j) = boost::math::quantile(normal, std::min(low + u * s.mass, 1.0 - 1e-12));
        for (int i = 1; i < 4; ++i) sample.xi(i, j) = gauss(rng);
        const auto w = sample.xi.col(j);
        sample.values(0, j) = f(w(0), w(1), w(2), w(3)) + kNoise * gauss(rng);
      }
      sample.coordinates = sample.xi;
      samples.push_back(std::move(sample));
    }
    const StratifiedMoments m = cross_fitted_strata(slabs, samples, germs, 1, options, parallel_for);
    // The stratified sample without its control variate, for comparison.
    double plain_mean_se2 = 0.0, plain_variance_se2 = 0.0;
    for (std::size_t k = 0; k < slabs.size(); ++k) {
      const Eigen::ArrayXd y = samples[k].values.row(0).transpose().array();
      const Eigen::ArrayXd d2 = (y - exact.mean).square();
      const double n = static_cast<double>(y.size());
      plain_mean_se2 += std::pow(masses[k], 2) * (y - y.mean()).square().sum() / (n - 1.0) / n;
      plain_variance_se2 += std::pow(masses[k], 2) * (d2 - d2.mean()).square().sum() / (n - 1.0) / n;
    }
    const double zm = (m.mean(0) - exact.mean) / m.mean_standard_error(0);
    const double zv = (m.variance(0) - exact.variance) / m.variance_standard_error(0);
    mean_z2 += zm * zm / kRepetitions;
    variance_abs_z.push_back(std::abs(zv));
    mean_inside += std::abs(zm) <= 2.0;
    variance_inside += std::abs(zv) <= 2.0;
    mean_se_ratio += m.mean_standard_error(0) / std::sqrt(plain_mean_se2) / kRepetitions;
    variance_se_ratio += m.variance_standard_error(0) / std::sqrt(plain_variance_se2) / kRepetitions;
  }
  EXPECT_GT(std::sqrt(mean_z2), 0.75);
  EXPECT_LT(std::sqrt(mean_z2), 1.3);
  // The variance's error is skewed at 60 draws a slab, and one design's z
  // can dominate a root mean square: its median |z| (0.674 for a normal z;
  // its standard errors come out some 15 % small at this size).
  std::nth_element(variance_abs_z.begin(), variance_abs_z.begin() + kRepetitions / 2, variance_abs_z.end());
  EXPECT_GT(variance_abs_z[kRepetitions / 2], 0.5);
  EXPECT_LT(variance_abs_z[kRepetitions / 2], 1.0);
  EXPECT_GE(mean_inside, 0.88 * kRepetitions);
  EXPECT_GE(variance_inside, 0.8 * kRepetitions);
  EXPECT_LT(mean_se_ratio, 0.2);
  EXPECT_LT(variance_se_ratio, 0.5);
}

TEST(CrossFittedStrata, RefusesSamplesThatDoNotMatchTheSlabs) {
  const chaos::ParallelFor parallel_for = parallel_for_on_threads(1);
  const std::vector<chaos::Germ> germs(3, chaos::Germ::hermite());
  const std::vector<Slab> two(2);
  const SlabSample enough{Eigen::MatrixXd::Zero(3, 10), Eigen::MatrixXd::Zero(3, 10), Eigen::MatrixXd::Zero(1, 10)};
  const SlabSample few{Eigen::MatrixXd::Zero(3, 9), Eigen::MatrixXd::Zero(3, 9), Eigen::MatrixXd::Zero(1, 9)};
  EXPECT_THROW(cross_fitted_strata(two, {enough}, germs, 1, GpcOptions{}, parallel_for), std::invalid_argument);
  EXPECT_THROW(cross_fitted_strata(two, {enough, few}, germs, 1, GpcOptions{}, parallel_for), std::invalid_argument);
  EXPECT_THROW(cross_fitted_strata(two, {enough, enough}, std::vector<chaos::Germ>(2, chaos::Germ::hermite()), 1,
                                   GpcOptions{}, parallel_for),
               std::invalid_argument);
}

}  // namespace
}  // namespace hps::uq
