#pragma once

// Monte Carlo with the study's own sparse polynomial chaos as a control
// variate (McOptions::control_variate): run() runs the plain Monte Carlo
// study of control_variate_plain_study (the same samples, checkpoints and
// resume), keeping every sample's trajectory; then a sparse expansion is fitted to the samples and the
// means and variances are the cross-fitted control-variate estimates
// (engine/uq/methods/sparse_fit.hpp) with their standard errors, unbiased whatever
// the expansion's quality. Skewness, kurtosis, minimum and maximum stay
// plain Monte Carlo's. The summary gets the variance reduction against plain
// Monte Carlo on the same samples. With three or more parameters run()
// stratifies the samples instead (stratified_control_variate.hpp).

#include <vector>

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// The plain Monte Carlo study whose samples the control variate refits.
RunOptions control_variate_plain_study(const RunOptions& options);

// The control-variate result from that study's `plain` result and summary
// (the summary gains the variance reduction and the fit's report).
Result apply_control_variate(const Scenario& scenario, const RunOptions& options, Result plain, RunSummary& summary);

// The variance reduction the summary reports: the median over the outputs
// of (plain Monte Carlo's standard error / the estimate's)², 0 for none.
double median_variance_reduction(std::vector<double> ratios);

}  // namespace hps::uq
