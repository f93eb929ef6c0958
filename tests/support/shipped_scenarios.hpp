#pragma once

// The scenario files hps ships (models/*.toml), loaded as a user would load
// them, for tests that run whole studies.

#include <string>

#include "hps/io/scenario_file.hpp"
#include "hps/uq/study/scenario.hpp"
#include "hps/models/registry.hpp"

namespace hps::testing {

inline uq::Scenario shipped_scenario(const std::string& file) {
  return io::load_scenario(std::string(HPS_SOURCE_DIR) + "/models/" + file, models::builtin_models());
}

}  // namespace hps::testing
