#pragma once

#include "hps/uq/result.hpp"
#include "hps/uq/run_options.hpp"
#include "hps/uq/run_summary.hpp"
#include "hps/uq/scenario.hpp"

namespace hps::uq {

// Runs the study: one MPC closed loop per sample (gPC node or Monte Carlo
// draw) on a oneTBB flow graph — a source of sample indices, a bounded number
// in flight, workers with their own controller and optimizer, and a reducer
// that consumes the results in sample-index order, so every output is the
// same bit for bit for any thread count. A failed sample is recorded, never
// thrown; bad options throw mpc::InvalidSetting.
Result run(const Scenario& scenario, const RunOptions& options, RunSummary* summary = nullptr);

}  // namespace hps::uq
