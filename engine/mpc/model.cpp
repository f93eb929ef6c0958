#include "hps/mpc/model.hpp"

#include <algorithm>

namespace hps::mpc {

int ModelInfo::parameter_index(const std::string& parameter) const {
  const auto it = std::find(parameter_names.begin(), parameter_names.end(), parameter);
  return it == parameter_names.end() ? -1 : static_cast<int>(it - parameter_names.begin());
}

}  // namespace hps::mpc
