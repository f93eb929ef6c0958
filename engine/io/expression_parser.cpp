#include "hps/io/expression_parser.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <system_error>

namespace hps::io {

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

namespace {

using expr::ExpressionStep;
using expr::Operands;
using expr::Operation;

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }


class Parser {
 public:
  Parser(std::string_view text, const SymbolLookup& lookup) : text_(text), lookup_(lookup) {}

  ParsedExpression parse() {
    if (text_.size() > kMaxExpressionLength) {
      fail(0, "expression longer than " + std::to_string(kMaxExpressionLength) + " characters");
    }
    skip_space();
    if (at_end()) fail(position_, "empty expression");
    const Item result = parse_sum();
    skip_space();
    if (!at_end()) {
      if (peek() == ')') fail(position_, "unbalanced parentheses: ')' without a matching '('");
      if (peek() == ',') fail(position_, "',' outside a function's argument list");
      fail(position_, "unexpected " + describe_here() + " after a complete expression");
    }
    if (result.constant) out_.expression.steps = {{Operation::Constant, Operands::Both, -1, result.value}};
    return std::move(out_);
  }

 private:
  // A parsed sub-expression: a folded number (nothing emitted), or steps
  // already emitted that leave its value on the stack.
  struct Item {
    bool constant = false;
    double value = 0.0;
  };

  // Every recursive cycle of the grammar passes through parse_unary, so
  // counting there bounds the recursion.
  class DepthGuard {
   public:
    explicit DepthGuard(Parser& p) : parser_(p) {
      if (++parser_.depth_ > kMaxExpressionDepth) {
        parser_.fail(parser_.position_,
                     "expression nested deeper than " + std::to_string(kMaxExpressionDepth) + " levels");
      }
    }
    ~DepthGuard() { --parser_.depth_; }
    DepthGuard(const DepthGuard&) = delete;
    DepthGuard& operator=(const DepthGuard&) = delete;

   private:
    Parser& parser_;
  };

  [[noreturn]] void fail(std::size_t offset, const std::string& message) const { throw ExpressionError(offset, message); }

  bool at_end() const { return position_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[position_]; }
  void skip_space() {
    while (!at_end() && std::isspace(static_cast<unsigned char>(text_[position_]))) ++position_;
  }
  std::string describe_here() const {
    if (at_end()) return "end of the expression";
    if (is_name_start(peek())) {
      std::size_t end = position_;
      while (end < text_.size() && is_name_char(text_[end])) ++end;
      return io::quoted(text_.substr(position_, end - position_));
    }
    return io::quoted(text_.substr(position_, 1));
  }

  Item combine(Operation op, Item a, Item b, std::size_t offset) {
    if (a.constant && b.constant) return folded(expr::apply(op, a.value, b.value), offset);
    if (a.constant) {
      emit({op, Operands::ConstantLeft, -1, a.value});
    } else if (b.constant) {
      emit({op, Operands::ConstantRight, -1, b.value});
    } else {
      emit({op, Operands::Both, -1, 0.0});
    }
    return {};
  }
  Item unary(Operation op, Item a, std::size_t offset) {
    if (a.constant) return folded(expr::apply(op, a.value), offset);
    emit({op, Operands::Both, -1, 0.0});
    return {};
  }
  Item folded(double value, std::size_t offset) const {
    if (!std::isfinite(value)) fail(offset, "this part of the expression is made of constants only and is not finite");
    return {true, value};
  }
  void emit(const ExpressionStep& step) { out_.expression.steps.push_back(step); }

  Item parse_sum() {
    Item left = parse_product();
    for (;;) {
      skip_space();
      const char c = peek();
      if (c != '+' && c != '-') return left;
      const std::size_t at = position_++;
      const Item right = parse_product();
      left = combine(c == '+' ? Operation::Add : Operation::Subtract, left, right, at);
    }
  }

  Item parse_product() {
    Item left = parse_unary();
    for (;;) {
      skip_space();
      const char c = peek();
      if (c != '*' && c != '/') return left;
      const std::size_t at = position_++;
      const Item right = parse_unary();
      left = combine(c == '*' ? Operation::Multiply : Operation::Divide, left, right, at);
    }
  }

  Item parse_unary() {
    const DepthGuard guard(*this);
    skip_space();
    const char c = peek();
    if (c == '-' || c == '+') {
      const std::size_t at = position_++;
      const Item operand = parse_unary();
      return c == '-' ? unary(Operation::Negate, operand, at) : operand;
    }
    return parse_power();
  }

  Item parse_power() {
    const Item base = parse_primary();
    skip_space();
    if (peek() != '^') return base;
    const std::size_t at = position_++;
    const Item exponent = parse_unary();
    return combine(Operation::Power, base, exponent, at);
  }

  Item parse_primary() {
    skip_space();
    const std::size_t start = position_;
    const char c = peek();
    if (c == '(') {
      ++position_;
      skip_space();
      if (peek() == ')') fail(position_, "empty parentheses");
      const Item inner = parse_sum();
      skip_space();
      if (peek() != ')') {
        if (at_end()) fail(start, "unbalanced parentheses: this '(' is never closed");
        fail(position_, "expected ')' or an operator, got " + describe_here());
      }
      ++position_;
      return inner;
    }
    if (is_digit(c) || (c == '.' && position_ + 1 < text_.size() && is_digit(text_[position_ + 1]))) return number();
    if (is_name_start(c)) return name();
    if (at_end()) fail(position_, "expected a number, a name or '(' at the end of the expression");
    if (c == ')') fail(position_, "expected a number, a name or '(' before ')'");
    fail(position_, "expected a number, a name or '(', got " + describe_here());
  }

  Item number() {
    const std::size_t start = position_;
    while (!at_end() && is_digit(peek())) ++position_;
    if (peek() == '.') {
      ++position_;
      while (!at_end() && is_digit(peek())) ++position_;
    }
    if (peek() == 'e' || peek() == 'E') {
      ++position_;
      if (peek() == '+' || peek() == '-') ++position_;
      if (!is_digit(peek())) fail(start, "malformed number: expected digits after the exponent's 'e'");
      while (!at_end() && is_digit(peek())) ++position_;
    }
    if (is_name_char(peek())) fail(start, "malformed number: a letter follows it directly");
    double value = 0.0;
    const char* first = text_.data() + start;
    const auto [end, error] = std::from_chars(first, text_.data() + position_, value);
    if (error != std::errc() || end != text_.data() + position_ || !std::isfinite(value)) {
      fail(start, "malformed or out-of-range number " + io::quoted(text_.substr(start, position_ - start)));
    }
    return {true, value};
  }

  Item name() {
    const std::size_t start = position_;
    while (!at_end() && is_name_char(peek())) ++position_;
    const std::string_view id = text_.substr(start, position_ - start);
    const std::size_t after_name = position_;
    skip_space();
    if (peek() == '(') return call(id, start);
    position_ = after_name;
    if (const auto meaning = lookup_(id)) {
      if (!meaning->unavailable.empty()) fail(start, meaning->unavailable);
      if (meaning->constant) return {true, *meaning->constant};
      emit({Operation::Push, Operands::Both, meaning->symbol, 0.0});
      return {};
    }
    if (expr::find_function(id)) fail(start, "function " + io::quoted(id) + " needs its arguments in parentheses");
    fail(start, "unknown symbol " + io::quoted(id));
  }

  Item call(std::string_view id, std::size_t start) {
    const auto function = expr::find_function(id);
    if (!function) {
      if (lookup_(id)) fail(start, io::quoted(id) + " is not a function");
      fail(start, "unknown function " + io::quoted(id));
    }
    const std::size_t open = position_++;
    std::vector<Item> arguments;
    skip_space();
    if (peek() != ')') {
      for (;;) {
        arguments.push_back(parse_sum());
        skip_space();
        if (peek() == ',') {
          ++position_;
          continue;
        }
        if (peek() == ')') break;
        if (at_end()) fail(open, "unbalanced parentheses: this '(' is never closed");
        fail(position_, "expected ',' or ')' in the arguments of " + io::quoted(id) + ", got " + describe_here());
      }
    }
    ++position_;
    const int count = static_cast<int>(arguments.size());
    if (count != function->arguments) {
      fail(start, "function " + io::quoted(id) + " takes " + std::to_string(function->arguments) +
                      (function->arguments == 1 ? " argument" : " arguments") + ", got " + std::to_string(count));
    }
    if (!expr::is_smooth(function->operation)) {
      out_.warnings.push_back({start, io::quoted(id) + " is not differentiable everywhere; the SQP assumes smooth dynamics "
                                                   "(its derivatives jump where the kink is)"});
    }
    if (count == 1) return unary(function->operation, arguments[0], start);
    return combine(function->operation, arguments[0], arguments[1], start);
  }

  std::string_view text_;
  const SymbolLookup& lookup_;
  std::size_t position_ = 0;
  int depth_ = 0;
  ParsedExpression out_;
};

}  // namespace

ParsedExpression parse_expression(std::string_view text, const SymbolLookup& lookup) {
  return Parser(text, lookup).parse();
}

}  // namespace hps::io
