#pragma once

#include "hps/uq/reduce/block_state.hpp"
#include "hps/uq/study/result.hpp"

namespace hps::uq {

// Monte Carlo statistics from the reduction of a whole study (the root of
// the merge tree): failed samples were counted and left out; nothing but the
// moments (and the samples, when kept) is stored.
void finish_mc(BlockState&& root, Result& result);

}  // namespace hps::uq
