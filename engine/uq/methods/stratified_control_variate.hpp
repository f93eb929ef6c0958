#pragma once

// Monte Carlo with a control variate, stratified at the switch of an input
// bound, for three or more uncertain parameters (McOptions::stratified,
// chosen by resolve_algorithm).
//
// A random sample of a few hundred closed loops seldom holds the parameters
// for which an input leaves its bound a step early when they have a mass of
// 1e-3: there the plain control variate's standard errors, estimated from
// the sample, are far too small, since the sample shows no sign of what it
// misses. Stratifying along the switch puts closed loops there by design:
//
//  1. The split at kinks' axial pilot and slabs (slab_split.hpp): 2d + 1
//     pilot runs find the switch; the rest of the samples go to the slabs
//     between the cuts, each with its own design of at least kMinimumSlabRuns:
//     GpcOptions::design, a Latin hypercube by default, as the split at
//     kinks'. (With random draws the strata's standard errors came out
//     several times too small on the eight-parameter CSTR: BENCHMARKS.md.)
//  2. One cross-fitted surrogate of every slab's closed loops as control
//     variate: unbiased mean and variance over the slabs, with standard
//     errors (cross_fitted_strata.hpp).
//
// No switch in the pilot: one slab, the same design of the rest, and the
// cross-fitted control variate of its closed loops (sparse_fit.hpp,
// engine/chaos/control_variate.hpp). The pilot's
// runs are not random and enter no moment; skewness, kurtosis, minimum and
// maximum are the weighted sample's. The variance reduction is against plain
// Monte Carlo with as many closed loops: σ²/N for the mean, (μ₄ − σ⁴)/N for
// the variance, from the weighted sample. Runs in one process; the same bits
// for any thread count.

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// Called by run() for Monte Carlo with a stratified control variate
// (options resolved and validated).
Result run_stratified_control_variate(const Scenario& scenario, const RunOptions& options, RunSummary* summary);

}  // namespace hps::uq
