#include "hps/expression/expression.hpp"

#include <array>

namespace hps::expr {

bool is_binary(Operation operation) {
  switch (operation) {
    case Operation::Add:
    case Operation::Subtract:
    case Operation::Multiply:
    case Operation::Divide:
    case Operation::Power:
    case Operation::Min:
    case Operation::Max: return true;
    default: return false;
  }
}

bool is_smooth(Operation operation) {
  return operation != Operation::Abs && operation != Operation::Min && operation != Operation::Max;
}

std::optional<FunctionName> find_function(std::string_view name) {
  struct Entry {
    std::string_view name;
    FunctionName function;
  };
  static constexpr std::array<Entry, 11> kFunctions{{
      {"exp", {Operation::Exp, 1}},
      {"log", {Operation::Log, 1}},
      {"sqrt", {Operation::Sqrt, 1}},
      {"pow", {Operation::Power, 2}},
      {"sin", {Operation::Sin, 1}},
      {"cos", {Operation::Cos, 1}},
      {"tan", {Operation::Tan, 1}},
      {"tanh", {Operation::Tanh, 1}},
      {"abs", {Operation::Abs, 1}},
      {"min", {Operation::Min, 2}},
      {"max", {Operation::Max, 2}},
  }};
  for (const Entry& e : kFunctions) {
    if (e.name == name) return e.function;
  }
  return std::nullopt;
}

}  // namespace hps::expr
