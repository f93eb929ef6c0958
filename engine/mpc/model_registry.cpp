#include "hps/mpc/model_registry.hpp"

#include <stdexcept>

namespace hps::mpc {

void ModelRegistry::add(std::shared_ptr<const Model> model) {
  if (!model) throw std::invalid_argument("ModelRegistry::add: the model is null");
  const std::string name = model->info().name;
  if (name.empty()) throw std::invalid_argument("ModelRegistry::add: the model's info().name is empty");
  add(name, [model] { return model; });
}

std::vector<std::string> ModelRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& entry : factories_) out.push_back(entry.first);
  return out;
}

std::shared_ptr<const Model> ModelRegistry::make(const std::string& name) const {
  const auto it = factories_.find(name);
  if (it != factories_.end()) return it->second();
  std::string known;
  for (const auto& n : names()) {
    if (!known.empty()) known += ", ";
    known += n;
  }
  throw std::invalid_argument("unknown model '" + name + "' (known models: " + known + ")");
}

}  // namespace hps::mpc
