#pragma once

// The mean and variance over the slabs of a split at a switch
// (slab_split.hpp) with one surrogate of every slab's closed loops as
// control variate: the stratified control variate's answer
// (stratified_control_variate.hpp) and the split at kinks' yardstick
// (kink_regression.hpp).
//
// The surrogate is a sparse expansion in the study's own germs, fitted to
// the closed loops of all the slabs and cross-fitted: run j of each slab is
// in fold j mod kCrossFitFolds, so every fold holds a fifth of every slab.
// The closed loops of fold f and slab k, (k, f), are a random sample of the
// slab, and the surrogate g_f was fitted without them. Per output, with c
// the slabs' mass-weighted plain mean,
//
//   E f        = Σ_f (1/F) [ Σ_k w_k mean_(k,f) (f − β (g_f − E g_f)) ],
//   E (f − c)² = the same with (f − c)² and (g_f − c)² − E (g_f − c)²,
//
// w_k the slab's mass and F the folds: each fold's bracket is a stratified
// estimate over the slabs, unbiased for any β, with E g_f over the whole
// measure exact from the coefficients; no slab's own expectation of g_f is
// needed. β and β₂ are the clipped least-squares slopes over every run
// (control_variate_coefficient.hpp), an O(1/N) bias. The standard errors
// add the cells' (k, f) in squares, weighted (w_k / F)².
//
// Against one expansion per slab, in each slab's own few closed loops,
// this follows the closed loops far better (BENCHMARKS.md, "The strata's
// control variate from one surrogate").

#include <vector>

#include "hps/chaos/germ.hpp"
#include "hps/chaos/sparse_expansion.hpp"
#include "hps/uq/methods/slab_split.hpp"
#include "hps/uq/methods/stratified_moments.hpp"
#include "hps/uq/study/run_options.hpp"

namespace hps::uq {

// samples[k]: slab k's successful closed loops (slab_sample), at least
// kCrossFitFolds · 2 of them; germs: the study's. Throws
// std::invalid_argument otherwise.
StratifiedMoments cross_fitted_strata(const std::vector<Slab>& slabs, const std::vector<SlabSample>& samples,
                                      const std::vector<chaos::Germ>& germs, int quantities,
                                      const GpcOptions& options, const chaos::ParallelFor& parallel_for);

}  // namespace hps::uq
