#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hps/mpc/model.hpp"

namespace hps::mpc {

// Models by the name a scenario file gives in [model] name. The built-in
// ones come from models/registry.hpp; a program embedding hps adds its own.
class ModelRegistry {
 public:
  using Factory = std::function<std::shared_ptr<const Model>()>;

  void add(const std::string& name, Factory factory) { factories_[name] = std::move(factory); }
  // Registers a model under its info().name; every scenario naming it shares
  // this instance (a Model is immutable, so threads may share it).
  // Throws std::invalid_argument for a null model or an empty name.
  void add(std::shared_ptr<const Model> model);
  bool contains(const std::string& name) const { return factories_.count(name) != 0; }
  std::vector<std::string> names() const;

  // Throws std::invalid_argument naming the known models when `name` is unknown.
  std::shared_ptr<const Model> make(const std::string& name) const;

 private:
  std::map<std::string, Factory> factories_;
};

}  // namespace hps::mpc
