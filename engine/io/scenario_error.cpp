#include "hps/io/scenario_error.hpp"

#include <utility>

namespace hps::io {
namespace {

std::string compose(const std::string& file, int line, int column, const std::string& key,
                    const std::string& expectation) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  if (line > 0 && column > 0) where += ":" + std::to_string(column);
  return where + ": " + (key.empty() ? "" : key + ": ") + expectation;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key, std::string expectation)
    : ScenarioError(std::move(file), line, 0, std::move(key), std::move(expectation)) {}

ScenarioError::ScenarioError(std::string file, int line, int column, std::string key, std::string expectation)
    : std::runtime_error(compose(file, line, column, key, expectation)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      expectation_(std::move(expectation)) {}

}  // namespace hps::io
