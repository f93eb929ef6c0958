#pragma once

// Moments of many outputs from N runs, with a surrogate f̂ as control
// variate: E f is estimated by the mean over the runs of
// ψ = f − β (f̂ − E f̂), E f̂ exact from the surrogate's coefficients. The
// surrogate is cross-fitted (run n is corrected by a surrogate fitted
// without n's fold), so f̂ − E f̂ has mean zero at every run whatever the
// surrogate's quality.
//
// β, per output, is the least-squares coefficient of f on f̂ − E f̂ over
// every run's held-out pair, clipped to [0, 1]
// (control_variate_coefficient.hpp): 1 where the surrogate follows the
// runs, towards 0 where it does not, so the estimate's variance is never
// materially above plain Monte Carlo's on the same runs (with β = 1, a
// surrogate that extrapolates wildly at one held-out run makes it many
// times larger). β is estimated on the runs it corrects, every fold's pairs
// together: a fold's β from the other folds alone misses the fold's own
// wild prediction. That biases the estimate by
// O(1/N), far below its O(1/√N) standard error.
//
// The variance is Var f = E[(f − c)²] − (E f − c)², with the second moment
// estimated the same way, with (f̂ − c)² as its control variate and its own
// β, c the runs' plain mean (a shift, for rounding). Standard errors come
// from the estimators' influence values, the per-run terms of their
// linearization, with one degree of freedom taken for β.

#include <vector>

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"

namespace hps::chaos {

struct ControlVariateEstimate {
  // Per output.
  Eigen::VectorXd mean, variance, mean_standard_error, variance_standard_error;
  // The control variates' coefficients β, per output: the mean's and the
  // second moment's.
  Eigen::VectorXd mean_coefficient, second_moment_coefficient;
  // The covariance of the mean's and the variance's estimates (their
  // influence values'), which a combination of such estimates needs: for a
  // skewed output they are far from independent.
  Eigen::VectorXd mean_variance_covariance;
  // Plain Monte Carlo on the same runs (the population variance, 1 / N), for
  // the variance reduction.
  Eigen::VectorXd plain_mean, plain_variance, plain_mean_standard_error, plain_variance_standard_error;
};

// xi: dim × N germ points, values: Q × N; fold[n] in [0, K) the fold of run
// n; surrogates[k] fitted without the runs of fold k. Throws
// std::invalid_argument for mismatched sizes or fewer than 3 runs.
ControlVariateEstimate control_variate_moments(const std::vector<Expansion>& surrogates, const std::vector<int>& fold,
                                               const Eigen::MatrixXd& xi, const Eigen::MatrixXd& values);

}  // namespace hps::chaos
