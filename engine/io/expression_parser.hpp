#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hps/expression/expression.hpp"

namespace hps::io {

// The text of one equation-model expression, e.g.
//   "F / V * (CA0s + u1 - CA) - k0 * exp(-E / (R * T)) * CA"
// Grammar (recursive descent; ^ binds tighter than unary minus, so -x^2 is
// -(x^2), and is right-associative):
//   sum     := product (('+' | '-') product)*
//   product := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' unary)?
//   primary := number | name | name '(' sum (',' sum)* ')' | '(' sum ')'
// Numbers are decimal with an optional exponent (1, 0.5, .5, 8.314e4, 1E-3).
// Functions: exp log sqrt pow sin cos tan tanh abs min max.

// How deep parentheses, unary signs and powers may nest, and how long an
// expression may be: a bound, so that hostile input is an error message
// rather than a stack overflow.
inline constexpr int kMaxExpressionDepth = 200;
inline constexpr std::size_t kMaxExpressionLength = 100000;

// What a name stands for: a number (a named constant, already folded) or a
// symbol the evaluation provides (state, input, parameter or intermediate),
// or a name that exists but may not be used here (`unavailable` says why,
// e.g. an input in a steady-input expression).
struct SymbolMeaning {
  std::optional<double> constant;
  int symbol = -1;
  std::string unavailable;
};
// nullopt: the name is unknown.
using SymbolLookup = std::function<std::optional<SymbolMeaning>(std::string_view name)>;

// A problem at a character offset of the expression text.
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(std::size_t offset, const std::string& message) : std::runtime_error(message), offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

struct ExpressionWarning {
  std::size_t offset;
  std::string message;
};

struct ParsedExpression {
  expr::Expression expression;
  std::vector<ExpressionWarning> warnings;  // non-smooth functions
};

// Throws ExpressionError for: an empty expression, an unknown name or
// function, a function with the wrong number of arguments, unbalanced
// parentheses, a malformed number, a missing operand, trailing text, a
// constant part that is not finite, and nesting or length beyond the bounds.
ParsedExpression parse_expression(std::string_view text, const SymbolLookup& lookup);

// A name or token as the error messages show it: 'name'.
std::string quoted(std::string_view text);

}  // namespace hps::io
