#pragma once

namespace hps::uq {

// The threads oneTBB runs a study on when asked for `requested`: no more
// than its global limit of parallelism (the cores, unless a
// tbb::global_control lowers it), whatever an arena was created with.
int threads_used(int requested);

}  // namespace hps::uq
