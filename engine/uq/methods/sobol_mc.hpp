#pragma once

// Sobol indices by Monte Carlo (McOptions::sobol), to check a surrogate's
// indices by a method that assumes nothing of the closed loop: the
// pick-freeze design of engine/chaos/pick_freeze_sobol.hpp on random germ
// points, samples × (d + 2) closed loops in one process. A row of the design
// whose closed loops do not all succeed is left out. The moments (mean,
// variance, their standard errors, skewness, kurtosis, minimum, maximum) are
// plain Monte Carlo's over the rows' A and B points, 2 × samples independent
// ones; the samples of a plain Monte Carlo study with the same seed are the
// A points.

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// Called by run() for Monte Carlo with options.mc.sobol set.
Result run_sobol_mc(const Scenario& scenario, const RunOptions& options, RunSummary* summary);

}  // namespace hps::uq
