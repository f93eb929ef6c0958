#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace hps::io {

// One problem of a scenario file, where it is.
struct ScenarioProblem {
  int line = 0;    // 0 when unknown
  int column = 0;  // 0 when unknown
  std::string key;
  std::string expectation;
};

// A scenario file that cannot be used. The message names the file, the line
// (when known), the key and what was expected, e.g.
//   models/cstr_paper.toml:14: mpc.nodes: expected an integer in [2, 64], got 1
// and, for a problem inside an expression, the column too:
//   models/cstr_equations.toml:52:31: model.equations.T: unknown symbol 'Tx'
// When the settings' checks find several problems, one line each, in the
// order the checks found them.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, std::string expectation);
  ScenarioError(std::string file, int line, int column, std::string key, std::string expectation);
  // `problems` is not empty.
  ScenarioError(std::string file, std::vector<ScenarioProblem> problems);

  const std::string& file() const { return file_; }
  // The first problem's place, key and expectation.
  int line() const { return problems_.front().line; }
  int column() const { return problems_.front().column; }
  const std::string& key() const { return problems_.front().key; }
  const std::string& expectation() const { return problems_.front().expectation; }
  const std::vector<ScenarioProblem>& problems() const { return problems_; }

 private:
  std::string file_;
  std::vector<ScenarioProblem> problems_;
};

}  // namespace hps::io
