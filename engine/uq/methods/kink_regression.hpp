#pragma once

// The split at kinks in many dimensions (GpcAlgorithm::KinkSplit with three
// or more uncertain parameters): no 2^d step. Any germs: the study works in
// standard normal coordinates z_i = Φ⁻¹(F_i(ξ_i)), where the switching
// surface is cut by hyperplanes and the rest of the germ stays N(0, I) under
// rotation.
//
//  1. An axial pilot of 2d + 1 closed loops: z = 0 and z = ±√2 e_i. The
//     switch time τ fitted linearly over them (engine/uq/methods/kink_detection.hpp)
//     gives the direction n and the cuts n·z = c_k where τ crosses step k.
//  2. The slabs between the cuts share the rest of max_runs in proportion to
//     the square root of their mass, at least kMinimumSlabRuns each (cuts
//     furthest out are dropped until that fits). In each slab a Latin
//     hypercube in (u, ζ): u uniform on [−1, 1] maps to n·z in the slab by
//     the truncated normal's quantile, ζ ~ N(0, I_{d−1}) spans n's
//     complement.
//  3. Each slab's closed loops get their own sparse expansion in (u, ζ), a
//     smooth function there (engine/uq/methods/sparse_fit.hpp). Mean and
//     variance are the slabs' combined by their masses (the law of total
//     variance). Their errors: the distance to the stratified control
//     variate of the same closed loops (stratified_moments.hpp) plus two of
//     its standard errors.
//
// The surrogate (Sobol indices, skewness, kurtosis, quantiles) is one sparse
// expansion of every run in the original germs. No switch in the pilot: the
// rest of the budget is one sparse regression (regression_gpc.hpp's design
// and fit in the germs). Runs in one process; the same bits for any thread
// count.

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// Called by run() for GpcAlgorithm::KinkSplit with at least
// kKinkRegressionDimension parameters (run_options.hpp; options validated).
Result run_kink_regression_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary);

}  // namespace hps::uq
