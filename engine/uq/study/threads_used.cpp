#include "hps/uq/study/threads_used.hpp"

#include <algorithm>

#include <oneapi/tbb/global_control.h>

namespace hps::uq {

int threads_used(int requested) {
  const auto limit = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(requested, 1)), limit));
}

}  // namespace hps::uq
