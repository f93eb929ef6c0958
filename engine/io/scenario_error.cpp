#include "hps/io/scenario_error.hpp"

#include <utility>

namespace hps::io {
namespace {

std::string compose(const std::string& file, const std::vector<ScenarioProblem>& problems) {
  std::string text;
  for (const ScenarioProblem& p : problems) {
    if (!text.empty()) text += "\n";
    text += file;
    if (p.line > 0) text += ":" + std::to_string(p.line);
    if (p.line > 0 && p.column > 0) text += ":" + std::to_string(p.column);
    text += ": " + (p.key.empty() ? "" : p.key + ": ") + p.expectation;
  }
  return text;
}

}  // namespace

ScenarioError::ScenarioError(std::string file, int line, std::string key, std::string expectation)
    : ScenarioError(std::move(file), line, 0, std::move(key), std::move(expectation)) {}

ScenarioError::ScenarioError(std::string file, int line, int column, std::string key, std::string expectation)
    : ScenarioError(std::move(file), std::vector<ScenarioProblem>{{line, column, std::move(key), std::move(expectation)}}) {}

ScenarioError::ScenarioError(std::string file, std::vector<ScenarioProblem> problems)
    : std::runtime_error(compose(file, problems)), file_(std::move(file)), problems_(std::move(problems)) {}

}  // namespace hps::io
