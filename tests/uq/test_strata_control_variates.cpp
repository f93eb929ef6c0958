// Each slab's control variate from one surrogate of every slab's closed
// loops (engine/uq/methods/strata_control_variates.hpp), combined over the
// slabs: over repetitions of stratified draws of a closed-form function
// with a kink inside one slab, errors of the size of the standard errors,
// and those far below the stratified sample's own.
//
// The draws carry a little noise of their own. Without it the surrogate's
// residual is its misfit, which lies mostly in the outer slabs' far tails
// where few of 60 draws go, and a design's standard errors are then often
// too small (RMS z 1.5–1.7 here, one surrogate per slab 2.0–3.4:
// docs/many-parameters.md, "A standard error from the runs themselves").

#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "hps/uq/methods/sparse_fit.hpp"
#include "hps/uq/methods/strata_control_variates.hpp"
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

TEST(StrataControlVariates, ErrorsOverRepetitionsAreTheSizeOfTheStandardErrors) {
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
      SlabSample sample{Eigen::MatrixXd(4, kDraws), Eigen::MatrixXd(1, kDraws), Eigen::VectorXd(kDraws)};
      const double low = std::isfinite(s.lower) ? boost::math::cdf(normal, s.lower) : 0.0;
      for (int j = 0; j < kDraws; ++j) {
        const double u = std::max(uniform(rng), 1e-12);
        const double along = boost::math::quantile(normal, std::min(low + u * s.mass, 1.0 - 1e-12));
        sample.along(j) = along;
        sample.coordinates(0, j) = 2.0 * u - 1.0;
        for (int i = 1; i < 4; ++i) sample.coordinates(i, j) = gauss(rng);
        const auto x = sample.coordinates.col(j);
        sample.values(0, j) = f(along, x(1), x(2), x(3)) + kNoise * gauss(rng);
      }
      samples.push_back(std::move(sample));
    }
    const StrataControlVariates cv = strata_control_variates(slabs, samples, 1, options, parallel_for);
    ASSERT_EQ(cv.per_slab.size(), slabs.size());
    const StratifiedMoments m = stratified_moments(masses, cv.per_slab);
    // The stratified sample without its control variate, for comparison.
    double plain_mean_se2 = 0.0, plain_variance_se2 = 0.0;
    for (std::size_t k = 0; k < slabs.size(); ++k) {
      plain_mean_se2 += std::pow(masses[k] * cv.per_slab[k].plain_mean_standard_error(0), 2);
      plain_variance_se2 += std::pow(masses[k] * cv.per_slab[k].plain_variance_standard_error(0), 2);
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

TEST(StrataControlVariates, RefusesSamplesThatDoNotMatchTheSlabs) {
  const chaos::ParallelFor parallel_for = parallel_for_on_threads(1);
  const std::vector<Slab> two(2);
  SlabSample no_along{Eigen::MatrixXd::Zero(3, 5), Eigen::MatrixXd::Zero(1, 5), Eigen::VectorXd()};
  EXPECT_THROW(strata_control_variates(two, {no_along}, 1, GpcOptions{}, parallel_for), std::invalid_argument);
  EXPECT_THROW(strata_control_variates(two, {no_along, no_along}, 1, GpcOptions{}, parallel_for),
               std::invalid_argument);
}

}  // namespace
}  // namespace hps::uq
