#pragma once

// The control variate of each slab of a split at a switch (slab_split.hpp)
// from one surrogate of every slab's closed loops: the stratified control
// variate's estimate (stratified_control_variate.hpp) and the split at
// kinks' yardstick (kink_regression.hpp). A thin slab's own few closed
// loops fit a poor surrogate; one fitted on all of them follows each slab
// far better (BENCHMARKS.md, "The strata's control variates from one
// surrogate").
//
// The surrogate is a sparse expansion in (n·z, ζ) with Hermite germs,
// cross-fitted over all the slabs' closed loops (run i of them, slab after
// slab, in fold i mod kCrossFitFolds). Each fold's surrogate is centred in
// each slab by its exact expectations there (hps/chaos/slab_moments.hpp),
// so every slab's estimate stays unbiased for any surrogate.

#include <vector>

#include "hps/chaos/control_variate.hpp"
#include "hps/chaos/sparse_expansion.hpp"
#include "hps/uq/methods/slab_split.hpp"
#include "hps/uq/study/run_options.hpp"

namespace hps::uq {

struct StrataControlVariates {
  std::vector<chaos::ControlVariateEstimate> per_slab;
  chaos::SparseExpansionFit fit;  // on every closed loop, for the report
};

// samples[k]: slab k's successful closed loops (slab_sample), with a switch
// (each with its n·z); every slab at least 3 of them.
StrataControlVariates strata_control_variates(const std::vector<Slab>& slabs, const std::vector<SlabSample>& samples,
                                              int quantities, const GpcOptions& options,
                                              const chaos::ParallelFor& parallel_for);

}  // namespace hps::uq
