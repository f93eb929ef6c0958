#pragma once

#include <stdexcept>
#include <string>

namespace hps::mpc {

// A setting that cannot be used, with the scenario key it came from (e.g.
// "mpc.nodes"), so that the file reader can name file, key and expectation.
class InvalidSetting : public std::invalid_argument {
 public:
  InvalidSetting(std::string key, const std::string& expectation)
      : std::invalid_argument(key + ": " + expectation), key_(std::move(key)), expectation_(expectation) {}
  const std::string& key() const { return key_; }
  const std::string& expectation() const { return expectation_; }

 private:
  std::string key_;
  std::string expectation_;
};

}  // namespace hps::mpc
