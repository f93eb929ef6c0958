// Equation models in scenario files: what the reader builds, and every error
// it names, with the line and column inside the expression.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hps/io/scenario_file.hpp"
#include "hps/expression/expression_program.hpp"
#include "hps/mpc/terminal.hpp"
#include "hps/models/registry.hpp"

namespace hps::io {
namespace {

// A draining tank, A dh/dt = q - k sqrt(h): lines 1-10 are the model (the
// tests replace lines by number), the MPC part follows.
const char* const kTankLines[] = {
    "[model]",
    "name = \"tank\"",
    "time_unit = \"s\"",
    "states = [{ name = \"h\", unit = \"m\", target = 1.0, lower = -1.0, upper = 1.0 }]",
    "inputs = [{ name = \"q\", unit = \"m^3/s\", lower = -5.0, upper = 5.0 }]",
    "parameters = [{ name = \"k\", unit = \"m^2.5/s\", nominal = 0.5 }]",
    "[model.constants]",
    "area = 2.0",
    "[model.equations]",
    "h = \"(q - k * sqrt(h)) / area\"",
};
const char* const kMpc =
    "[mpc]\nnodes = 4\nhorizon = 1.0\nsample_time = 0.1\nfinal_time = 1.0\nQ = [1.0]\nR = [1.0]\nx0 = [0.5]\n"
    "[mpc.terminal]\ngain = \"lqr\"\nlevel = 1.0\n"
    "[parameters.k]\ndistribution = \"uniform\"\nlower = 0.4\nupper = 0.6\n";

// The tank with line `line` (1-based) replaced by `text` (which may hold
// several lines); line 0 appends `text` after the model.
std::string tank(int line = 0, const std::string& text = "") {
  std::string out;
  for (int i = 1; i <= 10; ++i) out += (i == line ? text : std::string(kTankLines[i - 1])) + "\n";
  if (line == 0) out += text + "\n";
  return out + kMpc;
}

// `text` with the first `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

uq::Scenario load(const std::string& text) { return parse_scenario(text, "tank.toml", models::builtin_models()); }

std::string error_of(const std::string& text) {
  try {
    load(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

#define EXPECT_ERROR(text, message)                                                   \
  do {                                                                                \
    const std::string what_ = error_of(text);                                         \
    EXPECT_NE(what_.find(message), std::string::npos) << "got: " << what_;            \
  } while (false)

TEST(EquationModelFile, BuildsTheModelTheFileDescribes) {
  const uq::Scenario s = load(tank());
  const mpc::ModelInfo& info = s.model->info();
  EXPECT_EQ(info.name, "tank");
  EXPECT_EQ(info.time_unit, "s");
  EXPECT_EQ(info.state_names, std::vector<std::string>{"h"});
  EXPECT_EQ(info.input_units, std::vector<std::string>{"m^3/s"});
  EXPECT_EQ(info.parameter_names, std::vector<std::string>{"k"});
  EXPECT_EQ(info.nominal_parameters(0), 0.5);
  EXPECT_EQ(info.target_state(0), 1.0);
  EXPECT_EQ(s.problem.state_lower(0), -1.0);
  EXPECT_EQ(s.problem.input_upper(0), 5.0);
  EXPECT_TRUE(s.warnings.empty());
  Eigen::VectorXd f(1);
  s.model->dynamics(Eigen::VectorXd::Constant(1, 4.0), Eigen::VectorXd::Constant(1, 3.0),
                    Eigen::VectorXd::Constant(1, 0.5), f);
  EXPECT_DOUBLE_EQ(f(0), (3.0 - 0.5 * 2.0) / 2.0);
  // No closed form given: u_s(θ) = k sqrt(target) by Newton.
  EXPECT_FALSE(s.model->closed_form_steady_input(info.nominal_parameters).has_value());
  EXPECT_NEAR(mpc::find_steady_input(*s.model, Eigen::VectorXd::Constant(1, 0.8))(0), 0.8, 1e-12);
}

TEST(EquationModelFile, ConstantsAndIntermediatesBuildOnEarlierOnes) {
  const uq::Scenario s = load(replaced(tank(8, "base = 0.5\narea = \"4 * base\"  # m^2\n[model.intermediates]\n"
                                              "outflow = \"k * sqrt(h)\"\nnet = \"q - outflow\"\nalias = \"net\"\n"
                                              "half = \"area / 4\""),
                                       "(q - k * sqrt(h)) / area", "alias / area * half / 0.5"));
  Eigen::VectorXd f(1);
  s.model->dynamics(Eigen::VectorXd::Constant(1, 4.0), Eigen::VectorXd::Constant(1, 3.0),
                    Eigen::VectorXd::Constant(1, 0.5), f);
  EXPECT_DOUBLE_EQ(f(0), (3.0 - 0.5 * 2.0) / 2.0);
}

TEST(EquationModelFile, ClosedFormSteadyInputAndNewtonTarget) {
  // The target found by Newton: q = 0.5 holds h at (q/k)² = 1.
  const uq::Scenario s =
      load(replaced(tank(4, "states = [{ name = \"h\", unit = \"m\", lower = -1.0, upper = 1.0 }]"), "[mpc]\n",
                    "[model.steady_input]\nq = \"k * sqrt(h)\"\n[model.target]\ninput = [0.5]\nstart = [3.0]\n[mpc]\n"));
  const double target = s.model->info().target_state(0);
  EXPECT_NEAR(target, 1.0, 1e-10);
  const auto us = s.model->closed_form_steady_input(Eigen::VectorXd::Constant(1, 0.7));
  ASSERT_TRUE(us.has_value());
  EXPECT_NEAR((*us)(0), 0.7 * std::sqrt(target), 1e-15);
}

TEST(EquationModelFile, NewtonTargetFailureIsAClearError) {
  const std::string text =
      replaced(tank(4, "states = [{ name = \"h\", unit = \"m\", lower = -1.0, upper = 1.0 }]"), "[mpc]\n",
               "[model.target]\ninput = [-1.0]\nstart = [3.0]\n[mpc]\n");
  EXPECT_ERROR(text, "tank.toml:13: model.target.start: Newton's method found no steady state");
  EXPECT_ERROR(tank(0, "[model.target]\ninput = [0.5]\nstart = [3.0]"),
               "tank.toml:4: model.states[1].target: given here and found by [model.target] as well");
  EXPECT_ERROR(tank(4, "states = [{ name = \"h\", unit = \"m\", lower = -1.0, upper = 1.0 }]"),
               "tank.toml:4: model.states[1].target: missing");
}

TEST(EquationModelFile, ExpressionErrorsNameLineAndColumn) {
  EXPECT_ERROR(tank(10, "h = \"(q - k * sqrt(hh)) / area\""),
               "tank.toml:10:20: model.equations.h: unknown symbol 'hh'");
  EXPECT_ERROR(tank(10, "h = '(q - k * sqrt(hh)) / area'"), "tank.toml:10:20: model.equations.h: unknown symbol");
  EXPECT_ERROR(tank(10, "h = \"(q - k * sqrt(h, q)) / area\""),
               "tank.toml:10:15: model.equations.h: function 'sqrt' takes 1 argument, got 2");
  EXPECT_ERROR(tank(10, "h = \"\""), "tank.toml:10:6: model.equations.h: empty expression");
  EXPECT_ERROR(tank(10, "h = \"(q - k * sqrt(h) / area\""), "tank.toml:10:6: model.equations.h: unbalanced");
  EXPECT_ERROR(tank(10, "h = \"(q - k * sqrt(h))) / area\""), "tank.toml:10:23: model.equations.h: unbalanced");
  EXPECT_ERROR(tank(10, "h = \"(q - k * sqrt(h)) / area area\""),
               "tank.toml:10:31: model.equations.h: unexpected 'area' after a complete expression");
  // Inside a multi-line string, and after an escape sequence.
  EXPECT_ERROR(tank(10, "h = \"\"\"\n  (q - k * sqrt(h))\n    / areax\"\"\""),
               "tank.toml:12:7: model.equations.h: unknown symbol 'areax'");
  EXPECT_ERROR(tank(10, "h = \"(q - k * sqrt(h)) / \\u0061reax\""),
               "tank.toml:10:26: model.equations.h: unknown symbol 'areax'");
  EXPECT_ERROR(tank(10, "h = 3.0"), "tank.toml:10: model.equations.h: expected an expression in a string");
  const std::string deep = "h = \"" + std::string(300, '(') + "h" + std::string(300, ')') + "\"";
  EXPECT_ERROR(tank(10, deep), "tank.toml:10:206: model.equations.h: expression nested deeper than 200 levels");
}

TEST(EquationModelFile, DefinitionErrors) {
  // A state with no equation, an equation for no state.
  EXPECT_ERROR(tank(4, "states = [{ name = \"h\", target = 1.0, lower = -1.0, upper = 1.0 },"
                       " { name = \"h2\", target = 1.0, lower = -1.0, upper = 1.0 }]"),
               "tank.toml:9: model.equations: the state 'h2' has no equation");
  EXPECT_ERROR(tank(0, "x = \"q\""), "tank.toml:11: model.equations.x: no state is named 'x'; the states are: h");
  EXPECT_ERROR(tank(0, "q = \"h\""), "model.equations.q: no state is named 'q' ('q' is an input)");
  // A name defined twice, a function's name, a bad name.
  EXPECT_ERROR(tank(8, "k = 2.0"), "tank.toml:8: model.constants.k: 'k' is defined twice: it is already the parameter "
                                   "on line 6");
  EXPECT_ERROR(tank(5, "inputs = [{ name = \"h\", lower = -5.0, upper = 5.0 }]"),
               "tank.toml:5: model.inputs[1].name: 'h' is defined twice: it is already the state on line 4");
  EXPECT_ERROR(tank(8, "exp = 2.0"), "model.constants.exp: 'exp' is the name of a function");
  EXPECT_ERROR(tank(6, "parameters = [{ name = \"k 1\", nominal = 0.5 }]"), "model.parameters[1].name: expected a name");
  // Constants: finite, made of earlier constants only.
  EXPECT_ERROR(tank(8, "area = inf"), "tank.toml:8: model.constants.area: expected a finite number");
  EXPECT_ERROR(tank(8, "area = nan"), "tank.toml:8: model.constants.area: expected a finite number");
  EXPECT_ERROR(tank(8, "area = \"1 / 0\""), "tank.toml:8:11: model.constants.area: this part of the expression");
  EXPECT_ERROR(tank(8, "area = \"2 * base\"\nbase = 1.0"),
               "tank.toml:8:13: model.constants.area: 'base' is not defined before this point (it is defined on line 9)");
  EXPECT_ERROR(tank(8, "area = \"2 * h\""), "tank.toml:8:13: model.constants.area: a constant cannot use the state 'h'");
  // The steady input holds at the target: no input may enter it.
  EXPECT_ERROR(tank(0, "[model.steady_input]\nq = \"k * sqrt(h) + 0 * q\""),
               "tank.toml:12:24: model.steady_input.q: the steady input u_s(theta) cannot depend on the input 'q'");
  EXPECT_ERROR(tank(0, "[model.intermediates]\nnet = \"q - h\"\n[model.steady_input]\nq = \"net + h\""),
               "tank.toml:14:6: model.steady_input.q: the steady input u_s(theta) cannot depend on the intermediate "
               "'net', which involves an input");
  // Unknown keys are errors, as everywhere in a scenario.
  EXPECT_ERROR(tank(3, "time_units = \"s\""), "tank.toml:3: model.time_units: unknown key");
  EXPECT_ERROR(tank(4, "states = [{ name = \"h\", target = 1.0, lower = -1.0, upper = 1.0, scale = 2.0 }]"),
               "model.states[1].scale: unknown key");
}

TEST(EquationModelFile, SizeLimitsAreErrors) {
  // 12 states + 1 input: one more than the AutoDiff vectors hold.
  std::string states = "states = [", equations;
  for (int i = 0; i < expr::kMaxEquationVariables; ++i) {
    states += std::string(i ? ", " : "") + "{ name = \"x" + std::to_string(i) + "\", target = 0.0, lower = -1.0, upper = 1.0 }";
    equations += "x" + std::to_string(i) + " = \"-x" + std::to_string(i) + " + q\"\n";
  }
  EXPECT_ERROR(replaced(tank(4, states + "]"), "h = \"(q - k * sqrt(h)) / area\"", equations),
               "tank.toml:1: model: an equation model may have at most 12 states and inputs together, got 13");
  // More intermediates than registers.
  std::string chain = "[model.intermediates]\nv0 = \"h * q\"\n";
  for (int i = 1; i < expr::kMaxEquationRegisters; ++i) {
    chain += "v" + std::to_string(i) + " = \"v" + std::to_string(i - 1) + " * q\"\n";
  }
  EXPECT_ERROR(tank(0, chain), "evaluation registers, more than 128");
}

TEST(EquationModelFile, NonSmoothFunctionsAreWarnings) {
  const uq::Scenario s = load(tank(10, "h = \"(q - k * sqrt(abs(h))) / max(area, 1)\""));
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_NE(s.warnings[0].find("tank.toml:10:20: model.equations.h: 'abs' is not differentiable everywhere"),
            std::string::npos)
      << s.warnings[0];
  // max of two constants is folded away, but it is still written there.
  EXPECT_NE(s.warnings[1].find("tank.toml:10:31: model.equations.h: 'max'"), std::string::npos) << s.warnings[1];
}

}  // namespace
}  // namespace hps::io
