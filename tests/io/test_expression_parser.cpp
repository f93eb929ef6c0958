// The expression language of equation models on closed forms: values,
// first and second derivatives of known functions through EquationModel
// (AutoDiff in the interpreter) against their analytic derivatives, and the
// parser's errors with the offset they point at.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "hps/io/expression_parser.hpp"
#include "hps/mpc/equation_model.hpp"

namespace hps::io {
namespace {

// Symbols of the one-state, one-input test model: x (0), u (1); constants a, b.
std::optional<SymbolMeaning> lookup(std::string_view name) {
  if (name == "x") return SymbolMeaning{std::nullopt, 0, {}};
  if (name == "u") return SymbolMeaning{std::nullopt, 1, {}};
  if (name == "a") return SymbolMeaning{2.0, -1, {}};
  if (name == "b") return SymbolMeaning{0.25, -1, {}};
  return std::nullopt;
}

expr::Expression parse(const std::string& text) { return parse_expression(text, lookup).expression; }

mpc::EquationModel one_state_model(const std::string& rhs) {
  mpc::EquationSystem s;
  s.info.name = "closed_form";
  s.info.state_names = {"x"};
  s.info.state_units = {""};
  s.info.input_names = {"u"};
  s.info.input_units = {""};
  s.info.nominal_parameters.resize(0);
  s.info.target_state = Eigen::VectorXd::Zero(1);
  s.equations.push_back(parse(rhs));
  return mpc::EquationModel(std::move(s));
}

// f and its derivatives by x and u at (x, u).
struct Expected {
  double f, fx, fu, fxx, fxu, fuu;
};

void expect_closed_form(const std::string& rhs, double x, double u, const Expected& e) {
  SCOPED_TRACE(rhs);
  const mpc::EquationModel m = one_state_model(rhs);
  const Eigen::VectorXd xs = Eigen::VectorXd::Constant(1, x), us = Eigen::VectorXd::Constant(1, u), theta(0);
  Eigen::VectorXd f(1), g(1);
  Eigen::MatrixXd fx(1, 1), fu(1, 1), h(2, 2);
  m.dynamics(xs, us, theta, f);
  m.linearize(xs, us, theta, g, fx, fu);
  const double mu = 0.75;  // the Hessian is of μ·f
  m.weighted_hessian(xs, us, theta, Eigen::VectorXd::Constant(1, mu), h);
  const auto near = [](double got, double want) {
    EXPECT_NEAR(got, want, 1e-13 * (1.0 + std::abs(want))) << "got " << got << ", want " << want;
  };
  near(f(0), e.f);
  EXPECT_EQ(f(0), g(0));  // the same arithmetic in double and in AutoDiff
  near(fx(0, 0), e.fx);
  near(fu(0, 0), e.fu);
  near(h(0, 0), mu * e.fxx);
  near(h(0, 1), mu * e.fxu);
  near(h(1, 0), mu * e.fxu);
  near(h(1, 1), mu * e.fuu);
}

TEST(ExpressionClosedForms, ElementaryFunctionsAndTheirDerivatives) {
  const double x = 0.7, u = 1.3;
  const double ex = std::exp(x), t = std::tan(x), th = std::tanh(x), sec2 = 1.0 + t * t;
  expect_closed_form("exp(x)", x, u, {ex, ex, 0, ex, 0, 0});
  expect_closed_form("log(x)", x, u, {std::log(x), 1 / x, 0, -1 / (x * x), 0, 0});
  expect_closed_form("sqrt(x)", x, u,
                     {std::sqrt(x), 0.5 / std::sqrt(x), 0, -0.25 / (x * std::sqrt(x)), 0, 0});
  expect_closed_form("sin(x)", x, u, {std::sin(x), std::cos(x), 0, -std::sin(x), 0, 0});
  expect_closed_form("cos(x)", x, u, {std::cos(x), -std::sin(x), 0, -std::cos(x), 0, 0});
  expect_closed_form("tan(x)", x, u, {t, sec2, 0, 2 * sec2 * t, 0, 0});
  expect_closed_form("tanh(x)", x, u, {th, 1 - th * th, 0, -2 * th * (1 - th * th), 0, 0});
  expect_closed_form("abs(x - 1)", x, u, {0.3, -1, 0, 0, 0, 0});
  expect_closed_form("abs(x)", x, u, {x, 1, 0, 0, 0, 0});
}

TEST(ExpressionClosedForms, PowersInEveryOperandPattern) {
  const double x = 0.7, u = 1.3, l2 = std::log(2.0), lx = std::log(x);
  expect_closed_form("x^3", x, u, {x * x * x, 3 * x * x, 0, 6 * x, 0, 0});
  expect_closed_form("pow(x, 2.5)", x, u,
                     {std::pow(x, 2.5), 2.5 * std::pow(x, 1.5), 0, 3.75 * std::sqrt(x), 0, 0});
  expect_closed_form("2^x", x, u, {std::pow(2, x), l2 * std::pow(2, x), 0, l2 * l2 * std::pow(2, x), 0, 0});
  const double p = std::pow(x, u);
  expect_closed_form("x^u", x, u,
                     {p, u * p / x, lx * p, u * (u - 1) * p / (x * x), p / x + u * lx * p / x, lx * lx * p});
  // ^ binds tighter than unary minus and is right-associative.
  expect_closed_form("-x^2", x, u, {-x * x, -2 * x, 0, -2, 0, 0});
  expect_closed_form("a^3^2 * x", x, u, {512 * x, 512, 0, 0, 0, 0});
  expect_closed_form("x^-1", x, u, {1 / x, -1 / (x * x), 0, 2 / (x * x * x), 0, 0});
}

TEST(ExpressionClosedForms, ArithmeticWithConstantsOnEitherSide) {
  const double x = 0.7, u = 1.3;
  expect_closed_form("a - 3 * x + 4 / x", x, u, {2 - 3 * x + 4 / x, -3 + -4 / (x * x), 0, 8 / (x * x * x), 0, 0});
  expect_closed_form("x / 4 + x - b", x, u, {x / 4 + x - 0.25, 1.25, 0, 0, 0, 0});
  expect_closed_form("x / u", x, u, {x / u, 1 / u, -x / (u * u), 0, -1 / (u * u), 2 * x / (u * u * u)});
  expect_closed_form("x * u - (x - u) * (x + u)", x, u, {x * u - (x * x - u * u), u - 2 * x, x + 2 * u, -2, 1, 2});
  expect_closed_form("-(-x)", x, u, {x, 1, 0, 0, 0, 0});
  expect_closed_form("+x * .5e1 - 1E-1 * u", x, u, {5 * x - 0.1 * u, 5, -0.1, 0, 0, 0});
  expect_closed_form("a * b", x, u, {0.5, 0, 0, 0, 0, 0});  // a constant right-hand side
  expect_closed_form("u", x, u, {u, 0, 1, 0, 0, 0});        // a bare symbol
}

TEST(ExpressionClosedForms, MinAndMaxFollowTheActiveBranch) {
  const double x = 0.7, u = 1.3;
  expect_closed_form("min(x, u)", x, u, {x, 1, 0, 0, 0, 0});
  expect_closed_form("max(x, u) * x", x, u, {u * x, u, x, 0, 1, 0});
  expect_closed_form("max(x, 0.5)", x, u, {x, 1, 0, 0, 0, 0});
  expect_closed_form("max(x, 0.9)", x, u, {0.9, 0, 0, 0, 0, 0});
  expect_closed_form("min(0.5, x^2)", x, u, {0.49, 2 * x, 0, 2, 0, 0});
  expect_closed_form("min(0.1, x^2) + x", x, u, {0.1 + x, 1, 0, 0, 0, 0});
}

TEST(ExpressionParser, FoldsConstantPartsAndWarnsOfKinks) {
  const ParsedExpression p = parse_expression("a * b * x + abs(u) + max(x, u)", lookup);
  // a * b is one number; what remains: x, ×, u, abs, +, x, u, max, +.
  ASSERT_EQ(p.expression.steps.size(), 9u);
  EXPECT_EQ(p.expression.steps[1].operation, expr::Operation::Multiply);
  EXPECT_EQ(p.expression.steps[1].operands, expr::Operands::ConstantLeft);
  EXPECT_EQ(p.expression.steps[1].constant, 0.5);
  ASSERT_EQ(p.warnings.size(), 2u);
  EXPECT_EQ(p.warnings[0].offset, 12u);
  EXPECT_EQ(p.warnings[1].offset, 21u);
  EXPECT_NE(p.warnings[0].message.find("abs"), std::string::npos);
  EXPECT_EQ(parse_expression("exp(a) - a", lookup).expression.constant(), std::exp(2.0) - 2.0);
}

// The message and the offset of the error parsing `text`.
std::pair<std::string, std::size_t> error_of(const std::string& text) {
  try {
    parse_expression(text, lookup);
  } catch (const ExpressionError& e) {
    return {e.what(), e.offset()};
  }
  return {"no error", 0};
}

void expect_error(const std::string& text, const std::string& message, std::size_t offset) {
  const auto [what, at] = error_of(text);
  EXPECT_NE(what.find(message), std::string::npos) << text << ": " << what;
  EXPECT_EQ(at, offset) << text << ": " << what;
}

TEST(ExpressionParser, ErrorsNameWhatAndWhere) {
  expect_error("", "empty expression", 0);
  expect_error("   ", "empty expression", 3);
  expect_error("x + y", "unknown symbol 'y'", 4);
  expect_error("x + foo(u)", "unknown function 'foo'", 4);
  expect_error("x(2)", "'x' is not a function", 0);
  expect_error("2 * exp", "function 'exp' needs its arguments", 4);
  expect_error("u + exp(x, u)", "function 'exp' takes 1 argument, got 2", 4);
  expect_error("pow(x)", "function 'pow' takes 2 arguments, got 1", 0);
  expect_error("min()", "function 'min' takes 2 arguments, got 0", 0);
  expect_error("x * (u + 1", "this '(' is never closed", 4);
  expect_error("exp(x", "this '(' is never closed", 3);
  expect_error("x + 1)", "')' without a matching '('", 5);
  expect_error("x u", "unexpected 'u' after a complete expression", 2);
  expect_error("x + 2 3", "unexpected '3'", 6);
  expect_error("x, u", "',' outside", 1);
  expect_error("2 +", "at the end of the expression", 3);
  expect_error("2 * * x", "got '*'", 4);
  expect_error("()", "empty parentheses", 1);
  expect_error("x + 1e", "malformed number", 4);
  expect_error("x + 2x", "a letter follows it directly", 4);
  expect_error("x + 1e999", "out-of-range number", 4);
  expect_error("x + log(0)", "not finite", 4);
  expect_error("x + a / (b - 0.25)", "not finite", 6);
}

TEST(ExpressionParser, NestingIsBoundedNotAStackOverflow) {
  const int depth = kMaxExpressionDepth;
  // Just inside the bound: parentheses, then signs (each nests once more).
  EXPECT_EQ(parse(std::string(depth - 1, '(') + "x" + std::string(depth - 1, ')')).steps.size(), 1u);
  expect_error(std::string(depth + 5, '(') + "x" + std::string(depth + 5, ')'), "nested deeper than", depth);
  expect_error(std::string(depth + 5, '-') + "x", "nested deeper than", depth);
  std::string tower = "x";
  for (int i = 0; i < 2 * depth; ++i) tower += "^x";
  EXPECT_NE(error_of(tower).first.find("nested deeper than"), std::string::npos);
  // A million nested parentheses: refused by length before any recursion.
  expect_error(std::string(1000000, '(') + "x" + std::string(1000000, ')'), "longer than", 0);
  // Long but flat expressions are fine (the tree is never recursed into).
  std::string sum = "x";
  for (int i = 0; i < 20000; ++i) sum += "+x";
  EXPECT_EQ(parse(sum).steps.size(), 40001u);
}

// Random text from the language's alphabet: the parser either accepts it
// or throws ExpressionError (never anything else, never a crash), and what
// it accepts evaluates, in double and in AutoDiff, to the same value.
TEST(ExpressionParser, RandomTextIsParsedOrRejectedCleanly) {
  const std::string alphabet = "xuab0123456789.eE+-*/^(),  expsqrtlogminmaxabs";
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> length(1, 40);
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string text;
    for (int i = length(rng); i > 0; --i) text += alphabet[pick(rng)];
    expr::Expression e;
    try {
      e = parse(text);
    } catch (const ExpressionError& error) {
      EXPECT_LE(error.offset(), text.size()) << text;
      continue;
    }
    ++accepted;
    mpc::EquationSystem s;
    s.info.state_names = {"x"};
    s.info.input_names = {"u"};
    s.info.target_state = Eigen::VectorXd::Zero(1);
    s.equations.push_back(e);
    const mpc::EquationModel m(std::move(s));
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.7), u = Eigen::VectorXd::Constant(1, 1.3), theta(0);
    Eigen::VectorXd f(1), g(1);
    Eigen::MatrixXd fx(1, 1), fu(1, 1);
    m.dynamics(x, u, theta, f);
    m.linearize(x, u, theta, g, fx, fu);
    if (std::isfinite(f(0))) {
      EXPECT_EQ(f(0), g(0)) << text;
    }
  }
  EXPECT_GT(accepted, 100);
}

}  // namespace
}  // namespace hps::io
