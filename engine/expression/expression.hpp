#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace hps::expr {

// One right-hand-side expression of an equation model, parsed once into
// postfix (reverse Polish) steps over numbered symbols. Sub-expressions made
// only of numbers and named constants are folded into a single number while
// parsing, so what is left are exactly the operations the compiled C++ model
// performs on its active (differentiated) values, in the same order, each
// with its constant operand as a plain double; that is what lets an equation
// model reproduce a compiled one to the last bit (engine/mpc/equation_model.hpp).
enum class Operation : std::uint8_t {
  Constant,  // the whole expression is the number `constant`
  Push,      // the value of symbol `symbol` (a state, input, parameter or intermediate)
  Negate,
  Add,
  Subtract,
  Multiply,
  Divide,
  Power,
  Min,
  Max,
  Exp,
  Log,
  Sqrt,
  Sin,
  Cos,
  Tan,
  Tanh,
  Abs,
};

// Where a binary operation takes its operands from: both from the stack, or
// one of them is the step's `constant`.
enum class Operands : std::uint8_t { Both, ConstantLeft, ConstantRight };

struct ExpressionStep {
  Operation operation = Operation::Constant;
  Operands operands = Operands::Both;
  int symbol = -1;
  double constant = 0.0;
};

struct Expression {
  std::vector<ExpressionStep> steps;

  // The number, when the expression depends on no symbol.
  std::optional<double> constant() const {
    if (steps.size() == 1 && steps[0].operation == Operation::Constant) return steps[0].constant;
    return std::nullopt;
  }
  // The symbol, when the expression is just one symbol.
  std::optional<int> alias() const {
    if (steps.size() == 1 && steps[0].operation == Operation::Push) return steps[0].symbol;
    return std::nullopt;
  }
};

bool is_binary(Operation operation);
// abs, min and max have kinks where the SQP's smoothness assumption fails.
bool is_smooth(Operation operation);
// The function of this name and its number of arguments, if there is one.
struct FunctionName {
  Operation operation;
  int arguments;
};
std::optional<FunctionName> find_function(std::string_view name);

// The double arithmetic of every operation: the parser folds constants with
// it and the double evaluation runs it, so both agree exactly.
inline double apply(Operation operation, double a, double b = 0.0) {
  switch (operation) {
    case Operation::Negate: return -a;
    case Operation::Add: return a + b;
    case Operation::Subtract: return a - b;
    case Operation::Multiply: return a * b;
    case Operation::Divide: return a / b;
    case Operation::Power: return std::pow(a, b);
    // The same comparisons as Eigen's AutoDiff min/max, so that values and
    // derivatives pick the same branch at ties.
    case Operation::Min: return a < b ? a : b;
    case Operation::Max: return a >= b ? a : b;
    case Operation::Exp: return std::exp(a);
    case Operation::Log: return std::log(a);
    case Operation::Sqrt: return std::sqrt(a);
    case Operation::Sin: return std::sin(a);
    case Operation::Cos: return std::cos(a);
    case Operation::Tan: return std::tan(a);
    case Operation::Tanh: return std::tanh(a);
    case Operation::Abs: return std::abs(a);
    case Operation::Constant:
    case Operation::Push: break;
  }
  return a;
}

}  // namespace hps::expr
