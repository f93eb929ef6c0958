#include "models/registry.hpp"

#include <stdexcept>

#include "engine/mpc/autodiff_model.hpp"
#include "models/cstr.hpp"
#include "models/van_der_pol.hpp"

namespace hps::models {

std::vector<std::string> builtin_model_names() { return {"cstr", "van_der_pol"}; }

std::shared_ptr<const mpc::Model> make_builtin_model(const std::string& name) {
  if (name == "cstr") return mpc::make_model(Cstr{});
  if (name == "van_der_pol") return mpc::make_model(VanDerPol{});
  std::string known;
  for (const auto& n : builtin_model_names()) {
    if (!known.empty()) known += ", ";
    known += n;
  }
  throw std::invalid_argument("unknown model '" + name + "' (built-in models: " + known + ")");
}

}  // namespace hps::models
