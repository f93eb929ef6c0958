#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace hps {

// One setting that cannot be used: the scenario key it came from (e.g.
// "mpc.nodes", "study.gpc.points") and what was expected instead.
struct SettingProblem {
  std::string key;
  std::string message;
};

// Settings that cannot be used, every problem found with its key, so that a
// user mends them all at once and the file reader can say where each key
// is (file and line). Every options type lists its problems by a validate()
// beside it; the engine's entry points throw one InvalidSetting with them
// all before any numerics run.
class InvalidSetting : public std::invalid_argument {
 public:
  InvalidSetting(std::string key, std::string expectation)
      : InvalidSetting(std::vector<SettingProblem>{{std::move(key), std::move(expectation)}}) {}
  // `problems` is not empty.
  explicit InvalidSetting(std::vector<SettingProblem> problems)
      : std::invalid_argument(compose(problems)), problems_(std::move(problems)) {}

  // The first problem's key and expectation.
  const std::string& key() const { return problems_.front().key; }
  const std::string& expectation() const { return problems_.front().message; }
  const std::vector<SettingProblem>& problems() const { return problems_; }

 private:
  // "key: expectation", one line per problem.
  static std::string compose(const std::vector<SettingProblem>& problems) {
    std::string text;
    for (const SettingProblem& p : problems) {
      if (!text.empty()) text += "\n";
      text += p.key + ": " + p.message;
    }
    return text;
  }

  std::vector<SettingProblem> problems_;
};

// Throws one InvalidSetting listing `problems` when there are any.
inline void throw_if_any(std::vector<SettingProblem> problems) {
  if (!problems.empty()) throw InvalidSetting(std::move(problems));
}

}  // namespace hps
