#pragma once

#include "hps/uq/reduce/block_state.hpp"
#include "hps/uq/study/result.hpp"

namespace hps::uq {

// Monte Carlo statistics from the reduction of a whole study (the root of
// the merge tree): failed samples were counted and left out; nothing but the
// moments (and the samples, when kept) is stored.
void finish_mc(BlockState&& root, Result& result);

// The moments of `m` into the result: used samples, mean, variance,
// skewness, kurtosis, their standard errors, minimum and maximum.
void set_monte_carlo_moments(const StreamingMoments& m, Result& result);

}  // namespace hps::uq
