#pragma once

// Moments of many outputs from N runs, with a surrogate as control variate:
// E[f] = E[f̂] + E[f − f̂], the first term exact from the surrogate's
// coefficients, the second a sample mean over the runs. The surrogate is
// cross-fitted (run n is corrected by a surrogate fitted without n's fold),
// so the estimate is unbiased whatever the surrogate's quality, and its
// variance is that of f − f̂, (1 − ρ²) of plain Monte Carlo's.
//
// The variance is Var f = E[(f − c)²] − (E f − c)², with the second moment
// estimated the same way, E[(f − c)²] = E[(f̂ − c)²] + E[(f − c)² − (f̂ − c)²],
// c the runs' plain mean (a shift, for rounding). Standard errors come from
// the estimators' influence values, the per-run terms of their linearization.

#include <vector>

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"

namespace hps::chaos {

struct ControlVariateEstimate {
  // Per output.
  Eigen::VectorXd mean, variance, mean_standard_error, variance_standard_error;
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
// std::invalid_argument for mismatched sizes or fewer than 2 runs.
ControlVariateEstimate control_variate_moments(const std::vector<Expansion>& surrogates, const std::vector<int>& fold,
                                               const Eigen::MatrixXd& xi, const Eigen::MatrixXd& values);

}  // namespace hps::chaos
