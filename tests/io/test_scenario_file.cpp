#include <gtest/gtest.h>

#include <string>

#include "hps/io/scenario_file.hpp"
#include "hps/models/registry.hpp"
#include "tests/support/minimal_scenario.hpp"
#include "tests/support/paper_problems.hpp"
#include "tests/support/shipped_scenarios.hpp"

namespace hps::io {
namespace {

void expect_same_problem(const mpc::MpcProblem& a, const mpc::MpcProblem& b) {
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_DOUBLE_EQ(a.horizon, b.horizon);
  EXPECT_DOUBLE_EQ(a.sample_time, b.sample_time);
  EXPECT_DOUBLE_EQ(a.final_time, b.final_time);
  EXPECT_EQ(a.state_weight, b.state_weight);
  EXPECT_EQ(a.input_weight, b.input_weight);
  EXPECT_EQ(a.initial_state, b.initial_state);
  EXPECT_EQ(a.state_lower, b.state_lower);
  EXPECT_EQ(a.state_upper, b.state_upper);
  EXPECT_EQ(a.input_lower, b.input_lower);
  EXPECT_EQ(a.input_upper, b.input_upper);
  EXPECT_EQ(a.state_scale, b.state_scale);
  EXPECT_EQ(a.input_scale, b.input_scale);
  EXPECT_EQ(a.terminal_scale, b.terminal_scale);
  EXPECT_EQ(a.terminal.poles, b.terminal.poles);
  EXPECT_EQ(a.terminal.level, b.terminal.level);
}

TEST(ScenarioFile, PaperCstrFileIsTheScenarioOfScenariosMd) {
  const uq::Scenario s = testing::shipped_scenario("cstr_paper.toml");
  EXPECT_EQ(s.model->info().name, "cstr");
  expect_same_problem(s.problem, testing::cstr_problem());
  ASSERT_EQ(s.dimension(), 2);
  EXPECT_EQ(s.uncertain[0].name, "k0");  // model order, not file order
  EXPECT_DOUBLE_EQ(s.uncertain[0].distribution.mean(), 7.2e10);
  EXPECT_DOUBLE_EQ(s.uncertain[0].distribution.std(), 3.6e9);
  EXPECT_EQ(s.uncertain[1].name, "dH");
  EXPECT_DOUBLE_EQ(s.uncertain[1].distribution.std(), 2390.0);
  EXPECT_EQ(s.study.gpc.points, std::vector<int>({6, 6}));
  EXPECT_EQ(s.study.gpc.order, 5);
  EXPECT_EQ(s.study.mc.samples, 30000);
  EXPECT_EQ(s.nominal_theta, s.model->info().nominal_parameters);
}

TEST(ScenarioFile, PaperVanDerPolFileIsTheScenarioOfScenariosMd) {
  const uq::Scenario s = testing::shipped_scenario("vdp_paper.toml");
  expect_same_problem(s.problem, testing::vdp_problem());
  ASSERT_EQ(s.dimension(), 2);
  EXPECT_EQ(s.uncertain[1].distribution.kind_name(), "weibull");
  EXPECT_EQ(s.uncertain[1].distribution.germ().family, chaos::GermFamily::Legendre);
  // B = −0.1 ln(1 − b), b = (ξ + 1)/2.
  EXPECT_NEAR(s.uncertain[1].distribution.from_germ(0.5), -0.1 * std::log(1.0 - 0.75), 1e-15);
  EXPECT_NEAR(s.nominal_theta(1), 0.1, 1e-15);
  EXPECT_EQ(s.study.gpc.points, std::vector<int>({20, 20}));
}

// A minimal valid scenario, edited by each bad-input case below.
const std::string valid = hps::testing::kMinimalScenario;

std::string edited(const std::string& from, const std::string& to) {
  std::string text = valid;
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("fixture has no '" + from + "'");
  return text.replace(at, from.size(), to);
}

TEST(ScenarioFile, ReadsTheSqpSolverSection) {
  const uq::Scenario s = parse_scenario(valid + R"(
[solver]
name = "sqp"
[solver.sqp]
max_iterations = 12
stationarity_tolerance = 1e-9
fall_back_to_slsqp = false
qp_solver = "interior_point"
)",
                                        "sqp.toml", models::builtin_models());
  EXPECT_EQ(s.mpc.solver, mpc::SolverKind::Sqp);
  EXPECT_EQ(s.mpc.sqp.max_iterations, 12);
  EXPECT_EQ(s.mpc.sqp.stationarity_tolerance, 1e-9);
  EXPECT_FALSE(s.mpc.sqp.fall_back_to_slsqp);
  EXPECT_EQ(s.mpc.sqp.qp_solver, mpc::SqpQpSolver::InteriorPoint);
  EXPECT_EQ(mpc::SqpOptions{}.qp_solver, mpc::SqpQpSolver::ActiveSet);  // the default
  EXPECT_EQ(s.mpc.sqp.feasibility_tolerance, mpc::SqpOptions{}.feasibility_tolerance);  // unset keeps the default
}

struct BadInput {
  const char* name;
  std::string text;
  const char* key;       // the key the error must name
  const char* expected;  // words the message must contain
  int line;              // 0: not checked
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class ScenarioErrors : public ::testing::TestWithParam<BadInput> {};

TEST_P(ScenarioErrors, NameFileKeyAndExpectation) {
  const BadInput& c = GetParam();
  try {
    parse_scenario(c.text, "bad.toml", models::builtin_models());
    FAIL() << "no error for " << c.name;
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.file(), "bad.toml");
    EXPECT_EQ(e.key(), c.key) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_EQ(message.rfind("bad.toml", 0), 0u) << message;
    if (c.line > 0) {
      EXPECT_EQ(e.line(), c.line) << message;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, ScenarioErrors,
    ::testing::Values(
        BadInput{"unknown_key", edited("nodes = 4", "nodes = 4\nnodez = 5"), "mpc.nodez", "unknown key", 10},
        BadInput{"unknown_section", valid + "[solverr]\n", "solverr", "unknown key", 0},
        BadInput{"wrong_type", edited("horizon = 0.6", "horizon = \"long\""), "mpc.horizon", "expected a number", 10},
        BadInput{"missing", edited("horizon = 0.6\n", ""), "mpc.horizon", "missing", 0},
        BadInput{"misspelt_required", edited("horizon = 0.6", "horizont = 0.6"), "mpc.horizon",
                 "line 10 has 'horizont', not a key here", 0},
        BadInput{"nonpositive_std", edited("distribution = \"uniform\"\nlower = -0.01\nupper = 0.01",
                                           "distribution = \"normal\"\nmean = 0.0\nstd = -1.0"),
                 "parameters.A", "sd", 0},
        BadInput{"bounds_inverted", edited("upper = 0.01", "upper = -0.02"), "parameters.A", "upper", 0},
        BadInput{"state_bounds_inverted", edited("x0 = [3.0, 3.0]", "x0 = [3.0, 3.0]\nstate_lower = [1.0, -100.0]\nstate_upper = [-1.0, 100.0]"),
                 "mpc.state_lower", "below its upper bound", 0},
        BadInput{"x0_outside_bounds", edited("x0 = [3.0, 3.0]", "x0 = [300.0, 3.0]"), "mpc.x0", "inside its bounds", 0},
        BadInput{"too_few_nodes", edited("points = 4", "points = 3"), "study.gpc.points", "too few nodes", 0},
        // Every section is checked, whatever the method names.
        BadInput{"mc_samples_in_a_gpc_study", valid + "[study.mc]\nsamples = -5\n", "study.mc.samples", "at least 2",
                 0},
        BadInput{"gpc_points_in_an_mc_study", edited("points = 4", "points = 3") + "[study]\nmethod = \"mc\"\n",
                 "study.gpc.points", "too few nodes", 0},
        BadInput{"smolyak_level", edited("points = 4", "grid = \"smolyak\"\nlevel = 2"), "study.gpc.level", "too few nodes", 0},
        BadInput{"unknown_rule", edited("order = 3", "order = 3\nrule = \"clenshaw\""), "study.gpc.rule",
                 "expected \"gauss\" or \"leja\"", 0},
        BadInput{"unknown_pilot", edited("order = 3", "order = 3\nkinks = true\npilot = \"random\""), "study.gpc.pilot",
                 "expected \"corners\" or \"gauss\"", 0},
        BadInput{"gauss_pilot_points", edited("order = 3", "order = 3\nkinks = true\npilot = \"gauss\"\npilot_points = 1"),
                 "study.gpc.pilot_points", "2 to 10 pilot points", 0},
        BadInput{"tolerance_range", edited("order = 3", "order = 3\ntolerance = 2.0"), "study.gpc.tolerance",
                 "relative tolerance in (0, 1)", 0},
        BadInput{"max_runs_range", edited("order = 3", "order = 3\ntolerance = 1e-3\nmax_runs = 0"),
                 "study.gpc.max_runs", "budget of closed loops", 0},
        BadInput{"unknown_model", edited("name = \"van_der_pol\"", "name = \"pendulum\""), "model.name", "unknown model", 0},
        BadInput{"unknown_parameter", edited("[parameters.A]", "[parameters.C]"), "parameters.C", "no parameter", 0},
        BadInput{"unknown_distribution", edited("\"uniform\"", "\"cauchy\""), "parameters.A.distribution", "expected one of", 0},
        BadInput{"wrong_size", edited("x0 = [3.0, 3.0]", "x0 = [3.0]"), "mpc.x0", "expected 2 values", 0},
        BadInput{"bad_poles", edited("poles = [-2.0, -1.0]", "poles = [2.0, -1.0]"), "mpc.terminal.poles", "stable", 0},
        BadInput{"bad_level", edited("level = 10.0", "level = \"big\""), "mpc.terminal.level", "\"max\"", 0},
        BadInput{"not_definite", edited("Q = [1000.0, 1000.0]", "Q = [1000.0, -1.0]"), "mpc.Q", "positive definite", 0},
        BadInput{"nodes_range", edited("nodes = 4", "nodes = 1"), "mpc.nodes", "[2, 64]", 0},
        BadInput{"final_time_multiple", edited("final_time = 1.0", "final_time = 1.05"), "mpc.final_time", "multiple", 0},
        BadInput{"syntax", edited("nodes = 4", "nodes = = 4"), "", "not valid TOML", 9},
        BadInput{"unknown_solver", valid + "[solver]\nname = \"ipopt\"\n", "solver.name",
                 "expected \"slsqp\" or \"sqp\", got \"ipopt\"", 0},
        BadInput{"sqp_tolerance", valid + "[solver.sqp]\nstationarity_tolerance = 0.0\n",
                 "solver.sqp.stationarity_tolerance", "positive", 0},
        BadInput{"sqp_unknown_key", valid + "[solver.sqp]\nhessian = \"bfgs\"\n", "solver.sqp.hessian", "unknown key", 0},
        BadInput{"sqp_qp_solver", valid + "[solver.sqp]\nqp_solver = \"osqp\"\n", "solver.sqp.qp_solver",
                 "expected \"active_set\" or \"interior_point\", got \"osqp\"", 0}),
    [](const auto& info) { return std::string(info.param.name); });

// The values' checks list every problem, each with its own line.
TEST(ScenarioFile, EveryBadValueIsListedWithItsLine) {
  std::string text = edited("nodes = 4", "nodes = 1");
  text.replace(text.find("points = 4"), 10, "points = 3");
  try {
    parse_scenario(text, "bad.toml", models::builtin_models());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.problems().size(), 2u) << e.what();
    EXPECT_EQ(e.problems()[0].key, "mpc.nodes");
    EXPECT_EQ(e.problems()[1].key, "study.gpc.points");
    EXPECT_EQ(std::string(e.what()),
              "bad.toml:9: mpc.nodes: expected an integer in [2, 64], got 1\n"
              "bad.toml:20: study.gpc.points: too few nodes for order 3: need at least 4 per parameter, got 3");
  }
}

// An integer too large for its setting is an error, not a wrapped value.
TEST(ScenarioFile, AnIntegerBeyondAnIntIsRefused) {
  try {
    parse_scenario(edited("order = 3", "order = 4294967299"), "bad.toml", models::builtin_models());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "study.gpc.order");
    EXPECT_EQ(e.line(), 21);
    EXPECT_NE(std::string(e.what()).find("expected an integer in [-2147483648, 2147483647]"), std::string::npos)
        << e.what();
  }
}

TEST(ScenarioFile, MissingFileIsAClearError) {
  try {
    load_scenario("/no/such/scenario.toml", models::builtin_models());
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/scenario.toml: cannot open"), std::string::npos) << e.what();
  }
}

TEST(ScenarioFile, FixedParametersAndMaxLevel) {
  const uq::Scenario s = parse_scenario(
      edited("level = 10.0", "level = \"max\"\nlevel_fraction = 0.5") + "[parameters.B]\nvalue = 0.2\n", "ok.toml",
      models::builtin_models());
  EXPECT_EQ(s.problem.terminal.level_rule, mpc::TerminalLevel::Maximal);
  EXPECT_EQ(s.problem.terminal.level_fraction, 0.5);
  EXPECT_EQ(s.dimension(), 1);
  EXPECT_EQ(s.nominal_theta(1), 0.2);
}

}  // namespace
}  // namespace hps::io
