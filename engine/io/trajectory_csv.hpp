#pragma once

#include <string>
#include <vector>

#include "hps/mpc/closed_loop.hpp"

namespace hps::io {

// One closed loop as `time,quantity,value`, a row per sample instant and
// quantity (states in deviation coordinates, then inputs).
void write_trajectory_csv(const std::string& path, const mpc::ClosedLoopResult& result,
                          const std::vector<std::string>& quantity_names);

}  // namespace hps::io
