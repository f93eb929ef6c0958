#pragma once

#include "hps/mpc/model_registry.hpp"

namespace hps::models {

// The built-in models: "cstr" (models/cstr.hpp) and "van_der_pol"
// (models/van_der_pol.hpp).
const mpc::ModelRegistry& builtin_models();

}  // namespace hps::models
