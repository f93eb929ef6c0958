#pragma once

// Monte Carlo with the study's own sparse polynomial chaos as a control
// variate (McOptions::control_variate): the plain Monte Carlo study runs
// (the same samples, checkpoints and resume), keeping every sample's
// trajectory; then a sparse expansion is fitted to the samples and the
// means and variances are the cross-fitted control-variate estimates
// (engine/uq/sparse_fit.hpp) with their standard errors, unbiased whatever
// the expansion's quality. Skewness, kurtosis, minimum and maximum stay
// plain Monte Carlo's. The summary gets the variance reduction against plain
// Monte Carlo on the same samples.

#include "hps/uq/result.hpp"
#include "hps/uq/run_options.hpp"
#include "hps/uq/run_summary.hpp"
#include "hps/uq/scenario.hpp"

namespace hps::uq {

// Called by run() for Monte Carlo with options.mc.control_variate set.
Result run_control_variate_mc(const Scenario& scenario, const RunOptions& options, RunSummary* summary);

}  // namespace hps::uq
