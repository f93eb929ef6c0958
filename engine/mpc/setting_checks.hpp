#pragma once

#include <string>
#include <vector>

#include "hps/invalid_setting.hpp"

namespace hps::mpc {

// The checks the options types' validate() functions share: each adds a
// problem with `key` when the value is out of its range. Every tolerance
// must be a finite number of the right sign: NaN compares false everywhere,
// and a NaN tolerance would make a solver either stop at once or never.
void require_positive(std::vector<SettingProblem>& problems, double value, const std::string& key);
void require_non_negative(std::vector<SettingProblem>& problems, double value, const std::string& key);
void require_count(std::vector<SettingProblem>& problems, int value, int largest, const std::string& key);

}  // namespace hps::mpc
