#pragma once

#include <vector>

#include "hps/io/toml_section.hpp"
#include "hps/uq/study/event.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::io {

// The [[events]] array of tables of a scenario file (none when absent):
// name (unique), quantity (a state or input of the scenario's model), exactly
// one of above = / below = (a finite level), and window = [t0, t1] (optional,
// 0 ≤ t0 ≤ t1 ≤ the loop's final time) and check = "instants" (the default)
// or "integration" (optional). Throws ScenarioError naming the
// file, line and key (events[i].key) on anything else.
std::vector<uq::Event> read_events(TomlSection& top, const uq::Scenario& scenario);

}  // namespace hps::io
