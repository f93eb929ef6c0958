#pragma once

#include <stdexcept>
#include <string>

namespace hps::io {

// A scenario file that cannot be used. The message names the file, the line
// (when known), the key and what was expected, e.g.
//   models/cstr_paper.toml:14: mpc.nodes: expected an integer in [2, 64], got 1
// and, for a problem inside an expression, the column too:
//   models/cstr_equations.toml:52:31: model.equations.T: unknown symbol 'Tx'
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, int line, std::string key, std::string expectation);
  ScenarioError(std::string file, int line, int column, std::string key, std::string expectation);

  const std::string& file() const { return file_; }
  int line() const { return line_; }      // 0 when unknown
  int column() const { return column_; }  // 0 when unknown
  const std::string& key() const { return key_; }
  const std::string& expectation() const { return expectation_; }

 private:
  std::string file_;
  int line_;
  int column_ = 0;
  std::string key_;
  std::string expectation_;
};

}  // namespace hps::io
