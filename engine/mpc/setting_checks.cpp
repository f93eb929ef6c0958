#include "hps/mpc/setting_checks.hpp"

#include <cmath>

namespace hps::mpc {

void require_positive(std::vector<SettingProblem>& problems, double value, const std::string& key) {
  if (!(value > 0.0) || !std::isfinite(value)) problems.push_back({key, "expected a positive number"});
}

void require_non_negative(std::vector<SettingProblem>& problems, double value, const std::string& key) {
  if (!(value >= 0.0) || !std::isfinite(value)) problems.push_back({key, "expected a non-negative number"});
}

void require_count(std::vector<SettingProblem>& problems, int value, int largest, const std::string& key) {
  if (value < 1 || value > largest) {
    problems.push_back({key, "expected an integer in [1, " + std::to_string(largest) + "]"});
  }
}

}  // namespace hps::mpc
