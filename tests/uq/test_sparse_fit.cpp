// The sparse fit of a study's closed loops and its cross-fitted control
// variate (engine/uq/methods/sparse_fit.hpp), on closed-form functions of
// eight germs: over repetitions, the control variate's errors against the
// closed-form means and variances are of the size of its own standard
// errors; on runs that do not depend on the germs, the standard errors of
// plain Monte Carlo.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hps/uq/methods/sparse_fit.hpp"

namespace hps::uq {
namespace {

constexpr int kDim = 8;

// Two quantities at three instants, as a study lays them out (output q +
// 2·k): exp(s_k a_q·ξ), ξ ~ N(0, I): with r² = s_k²|a_q|², mean e^{r²/2} and
// variance e^{r²}(e^{r²} − 1).
struct Lognormals {
  std::vector<Eigen::VectorXd> a{Eigen::VectorXd(kDim), Eigen::VectorXd(kDim)};
  std::vector<double> scale{0.5, 0.75, 1.0};
  Lognormals() {
    a[0] << 0.30, -0.25, 0.20, 0.15, -0.10, 0.10, 0.05, -0.05;
    a[1] << 0.20, 0.35, -0.15, 0.10, 0.25, -0.05, 0.10, 0.05;
  }
  double r2(int o) const {
    const double s = scale[static_cast<std::size_t>(o / 2)];
    return s * s * a[static_cast<std::size_t>(o % 2)].squaredNorm();
  }
  Eigen::VectorXd values(const Eigen::VectorXd& xi) const {
    Eigen::VectorXd y(6);
    for (int o = 0; o < 6; ++o) {
      y(o) = std::exp(scale[static_cast<std::size_t>(o / 2)] * a[static_cast<std::size_t>(o % 2)].dot(xi));
    }
    return y;
  }
  double mean(int o) const { return std::exp(0.5 * r2(o)); }
  double variance(int o) const { return std::exp(r2(o)) * (std::exp(r2(o)) - 1.0); }
};

TEST(SparseFit, ControlVariateErrorsAreTheSizeOfItsStandardErrors) {
  const Lognormals f;
  const std::vector<chaos::Germ> germs(kDim, chaos::Germ::hermite());
  const GpcOptions options;  // a study's defaults: degree up to 6, q = 0.75
  const chaos::ParallelFor parallel_for = parallel_for_on_threads(2);
  const int repetitions = 30, runs = 150;
  double mean_z2 = 0.0, variance_z2 = 0.0;
  int count = 0;
  for (int r = 0; r < repetitions; ++r) {
    std::mt19937_64 rng(1000 + static_cast<unsigned>(r));
    std::normal_distribution<double> normal;
    Eigen::MatrixXd xi(kDim, runs), y(6, runs);
    for (int j = 0; j < runs; ++j) {
      for (int i = 0; i < kDim; ++i) xi(i, j) = normal(rng);
      y.col(j) = f.values(xi.col(j));
    }
    const chaos::ControlVariateEstimate e = fit_closed_loops(germs, xi, y, 2, options, parallel_for).moments;
    for (int o = 0; o < 6; ++o) {
      mean_z2 += std::pow((e.mean(o) - f.mean(o)) / e.mean_standard_error(o), 2);
      variance_z2 += std::pow((e.variance(o) - f.variance(o)) / e.variance_standard_error(o), 2);
      ++count;
    }
  }
  // Honest standard errors give a root mean square z of 1 (the six outputs
  // of a repetition move together: 0.6-1.5 for 30 repetitions). The
  // variance's are optimistic for a lognormal from 150 runs (plain Monte
  // Carlo's own give 1.2-1.6 here, the control variate's 2-3). Surrogates
  // whose terms were chosen on every run, the corrected fold's included,
  // gave 5-7 for the mean and 6-9 for the variance.
  const double mean_rms = std::sqrt(mean_z2 / count), variance_rms = std::sqrt(variance_z2 / count);
  EXPECT_LT(mean_rms, 1.5);
  EXPECT_GT(mean_rms, 0.6);
  EXPECT_LT(variance_rms, 4.0);
  EXPECT_GT(variance_rms, 0.6);
}

// Thin strata as the stratified control variate fits them: 30 runs in ten
// dimensions whose two outputs are noise independent of the germs (one
// normal, one lognormal). Each fold's surrogate, chosen and fitted on 24
// runs, follows their noise and extrapolates at the held-out runs; β keeps
// the estimate at plain Monte Carlo's on the same runs.
TEST(SparseFit, ControlVariateOfNoiseIsPlainMonteCarlo) {
  const std::vector<chaos::Germ> germs(10, chaos::Germ::hermite());
  const GpcOptions options;
  const chaos::ParallelFor parallel_for = parallel_for_on_threads(2);
  const int repetitions = 40, runs = 30;
  double worst_mean = 0.0, worst_variance = 0.0, mean_z2 = 0.0, avg_mean = 0.0, avg_variance = 0.0;
  for (int r = 0; r < repetitions; ++r) {
    std::mt19937_64 rng(5000 + static_cast<unsigned>(r));
    std::normal_distribution<double> normal;
    Eigen::MatrixXd xi(10, runs), y(2, runs);
    for (int j = 0; j < runs; ++j) {
      for (int i = 0; i < 10; ++i) xi(i, j) = normal(rng);
      y(0, j) = normal(rng);
      y(1, j) = std::exp(normal(rng));
    }
    const chaos::ControlVariateEstimate e = fit_closed_loops(germs, xi, y, 2, options, parallel_for).moments;
    for (int o = 0; o < 2; ++o) {
      avg_mean += e.mean_standard_error(o) / e.plain_mean_standard_error(o) / (2 * repetitions);
      avg_variance += e.variance_standard_error(o) / e.plain_variance_standard_error(o) / (2 * repetitions);
      worst_mean = std::max(worst_mean, e.mean_standard_error(o) / e.plain_mean_standard_error(o));
      worst_variance = std::max(worst_variance, e.variance_standard_error(o) / e.plain_variance_standard_error(o));
    }
    mean_z2 += std::pow(e.mean(0) / e.mean_standard_error(0), 2) / repetitions;
  }
  // Within a few % of plain Monte Carlo's on average and never materially
  // above (one degree of freedom for β is 2 % at 30 runs, the variance's
  // offset term a little more), where β = 1 gives several times more on
  // average and up to hundreds of times at worst.
  EXPECT_LT(avg_mean, 1.05);
  EXPECT_GT(avg_mean, 0.97);
  EXPECT_LT(avg_variance, 1.05);
  EXPECT_GT(avg_variance, 0.97);
  EXPECT_LT(worst_mean, 1.2);
  EXPECT_LT(worst_variance, 1.2);
  // The normal output's mean 0 at a root mean square z near 1 (0.6-1.4 for
  // 40 repetitions).
  EXPECT_LT(std::sqrt(mean_z2), 1.4);
  EXPECT_GT(std::sqrt(mean_z2), 0.6);
}

}  // namespace
}  // namespace hps::uq
