#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/mpc/model.hpp"

namespace hps::models {

// The built-in models, by the name a scenario file gives in [model] name.
std::vector<std::string> builtin_model_names();

// Throws std::invalid_argument naming the known models when `name` is unknown.
std::shared_ptr<const mpc::Model> make_builtin_model(const std::string& name);

}  // namespace hps::models
