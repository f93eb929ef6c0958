#include "tools/hps/study_files.hpp"

#include <charconv>
#include <stdexcept>

#include "hps/io/scenario_json.hpp"

namespace hps::cli {

namespace {

// One entry per leaf of the objects' tree (arrays are leaves).
void flatten(const nlohmann::json& value, const std::string& key, uq::StudyIdentity& entries) {
  if (!value.is_object()) {
    entries.push_back({key, value.dump()});
    return;
  }
  for (auto it = value.begin(); it != value.end(); ++it) flatten(it.value(), key + "." + it.key(), entries);
}

}  // namespace

uq::StudyIdentity scenario_identity(const uq::Scenario& scenario) {
  uq::StudyIdentity entries;
  nlohmann::json echo = io::scenario_json(scenario);
  echo.erase("source");  // where the file is, not what it says
  // The study's settings are the run's own (study_identity of the effective
  // RunOptions), not the file's `study` table the command line overrides.
  echo.erase("study");
  flatten(echo, "scenario", entries);
  return entries;
}

uq::ShardOptions parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  uq::ShardOptions shard;
  const auto number = [](std::string_view s, int& out) {
    const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), out);
    return error == std::errc() && end == s.data() + s.size() && !s.empty();
  };
  if (slash == std::string::npos || !number(std::string_view(text).substr(0, slash), shard.index) ||
      !number(std::string_view(text).substr(slash + 1), shard.count) || shard.count < 1 || shard.index < 0 ||
      shard.index >= shard.count) {
    throw std::invalid_argument("--shard: expected i/K with 0 <= i < K (e.g. 0/8 ... 7/8), got '" + text + "'");
  }
  return shard;
}

}  // namespace hps::cli
