#pragma once

#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace hps::cli {

// Parses options given by name, as Python's keyword arguments, with a
// command's own option definitions: ("max_runs", "40") is --max-runs 40,
// ("kinks", "true") is --kinks ("false": left out), a list is several values
// separated by spaces. A bad value gets the program's message with the
// keyword's name; throws std::invalid_argument (also for an unknown or
// hidden name, listing the known ones).
void parse_named_options(CLI::App& app, const std::vector<std::pair<std::string, std::string>>& named);

}  // namespace hps::cli
