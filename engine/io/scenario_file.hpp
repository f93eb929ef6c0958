#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "hps/io/scenario_error.hpp"
#include "hps/mpc/model_registry.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::io {

// Reads and validates a scenario file (TOML; the format is documented in
// docs/scenario-files.md). Throws ScenarioError naming file, line, key and
// expectation for any problem: syntax, unknown key, wrong type, missing
// value; the values the model or the method cannot use are the settings'
// own validate()s', every one of them listed with its line. The file must be a regular file of at most
// kMaxScenarioFileBytes (a device such as /dev/zero is refused unread).
inline constexpr std::uint64_t kMaxScenarioFileBytes = std::uint64_t{16} << 20;
uq::Scenario load_scenario(const std::string& path, const mpc::ModelRegistry& models);

// The same from text in memory; `name` stands for the file in messages.
uq::Scenario parse_scenario(std::string_view text, const std::string& name, const mpc::ModelRegistry& models);

}  // namespace hps::io
