#pragma once

// Events of the paper's CSTR (models/cstr_paper.toml) for the risk tests
// that run its closed loops.

#include "hps/uq/study/event.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::testing {

// T above 3.7 K after the initial instant: P ≈ 0.1, so a few hundred loops
// see hits.
inline uq::Event warm_after_start(const uq::Scenario& s) {
  uq::Event e;
  e.name = "warm";
  e.quantity = "T";
  e.quantity_index = 1;
  e.level = 3.7;
  e.window_start = s.problem.sample_time;
  e.window_end = s.problem.final_time;
  return e;
}

}  // namespace hps::testing
