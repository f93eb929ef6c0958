#pragma once

// gPC by sparse regression: max_runs closed loops at a design of the germs
// (Latin hypercube by default, or random or Sobol points, seeded by
// McOptions::seed), and the sparse expansion of their trajectories
// (engine/uq/methods/sparse_fit.hpp). Its cost is the closed loops; it does not grow
// with the dimension the way a grid's does, which makes it the gPC method
// for many uncertain parameters.
//
// The moments are the expansion's (mean a_0, variance Σ a_k²), Sobol indices
// from its coefficients, skewness and kurtosis from it at 2^13 Sobol points.
// The error estimate of a moment is |expansion − control variate| + 2 s.e.,
// the control variate being the unbiased cross-fitted estimate from the same
// runs and s.e. its standard error: the first term is the expansion's bias
// as far as the runs can see it, the second the runs' own noise.

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// The points of the design in germ coordinates, dim × max_runs.
Eigen::MatrixXd regression_design(const Scenario& scenario, const RunOptions& options);

// Called by run() for gPC by GpcAlgorithm::Regression (options validated).
Result run_regression_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary);

}  // namespace hps::uq
