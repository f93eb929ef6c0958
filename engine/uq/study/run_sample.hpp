#pragma once

#include <Eigen/Core>

#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/study/sample_plan.hpp"
#include "hps/uq/study/sample_result.hpp"

namespace hps::uq {

// One sample's closed loop on a worker's own loop, with its statistics; a
// failed loop is data (failed, failed_step, failure), never thrown.
SampleResult run_sample(mpc::ClosedLoop& loop, const Sample& sample);
// run_sample, where a loop that throws (e.g. out of memory) is still only
// this sample's failure: its values are NaN (quantities × instants).
SampleResult run_sample_safely(mpc::ClosedLoop& loop, const Sample& sample, int quantities, int instants);

// CPU seconds used by this process so far (user + system), for summaries.
double process_cpu_seconds();

// Per quantity, max over time of |a − b|; empty if either has a NaN.
Eigen::VectorXd largest_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace hps::uq
