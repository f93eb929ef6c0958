#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "hps/mpc/closed_loop.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/mpc/lgl_transcription.hpp"
#include "hps/mpc/mpc_controller.hpp"
#include "hps/mpc/terminal.hpp"
#include "tests/support/paper_problems.hpp"

// Every invalid MpcProblem or MpcOptions given to the library is refused with
// an InvalidSetting naming the field, before anything is sized from it: no
// Eigen size mismatch, no invalid_argument from lgl_rule without a key.

namespace hps::mpc {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct ProblemCase {
  const char* name;
  const char* key;
  std::function<void(MpcProblem&)> spoil;
};

struct OptionsCase {
  const char* name;
  const char* key;
  std::function<void(MpcOptions&)> spoil;
};

// The key of the InvalidSetting that `build` throws, or what went wrong.
std::string thrown_key(const std::function<void()>& build) {
  try {
    build();
  } catch (const InvalidSetting& e) {
    return e.key();
  } catch (const std::exception& e) {
    return std::string("another exception: ") + e.what();
  }
  return "nothing thrown";
}

class InvalidProblem : public ::testing::TestWithParam<ProblemCase> {};

TEST_P(InvalidProblem, IsRefusedNamingTheFieldByEveryConstructor) {
  MpcProblem problem = testing::cstr_problem();
  GetParam().spoil(problem);
  const auto model = testing::cstr_model();
  const MpcOptions options;
  EXPECT_EQ(thrown_key([&] { LglTranscription nlp(model, problem); }), GetParam().key);
  EXPECT_EQ(thrown_key([&] { MpcController controller(model, problem, options); }), GetParam().key);
  EXPECT_EQ(thrown_key([&] { ClosedLoop loop(model, problem, options); }), GetParam().key);
  EXPECT_EQ(thrown_key([&] { design_terminal(*model, model->info().nominal_parameters, problem); }), GetParam().key);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, InvalidProblem,
    ::testing::Values(
        ProblemCase{"OneNode", "mpc.nodes", [](MpcProblem& p) { p.nodes = 1; }},
        ProblemCase{"TooManyNodes", "mpc.nodes", [](MpcProblem& p) { p.nodes = 65; }},
        ProblemCase{"NanHorizon", "mpc.horizon", [](MpcProblem& p) { p.horizon = kNan; }},
        ProblemCase{"ZeroSampleTime", "mpc.sample_time", [](MpcProblem& p) { p.sample_time = 0.0; }},
        ProblemCase{"SampleTimeBeyondHorizon", "mpc.sample_time", [](MpcProblem& p) { p.sample_time = 1.0; }},
        ProblemCase{"FinalTimeNotAMultiple", "mpc.final_time", [](MpcProblem& p) { p.final_time = 3.01; }},
        ProblemCase{"WrongSizedQ", "mpc.Q", [](MpcProblem& p) { p.state_weight = Eigen::MatrixXd::Identity(3, 3); }},
        ProblemCase{"NanInQ", "mpc.Q", [](MpcProblem& p) { p.state_weight(0, 0) = kNan; }},
        ProblemCase{"IndefiniteQ", "mpc.Q", [](MpcProblem& p) { p.state_weight(1, 1) = -1.0; }},
        ProblemCase{"WrongSizedR", "mpc.R", [](MpcProblem& p) { p.input_weight = Eigen::MatrixXd::Identity(1, 1); }},
        ProblemCase{"WrongSizedX0", "mpc.x0", [](MpcProblem& p) { p.initial_state = Eigen::VectorXd::Zero(3); }},
        ProblemCase{"NanInX0", "mpc.x0", [](MpcProblem& p) { p.initial_state(1) = kNan; }},
        ProblemCase{"WrongSizedStateLower", "mpc.state_lower",
                    [](MpcProblem& p) { p.state_lower = Eigen::VectorXd::Constant(1, -1.0); }},
        ProblemCase{"WrongSizedStateUpper", "mpc.state_upper",
                    [](MpcProblem& p) { p.state_upper = Eigen::VectorXd::Constant(3, 1.0); }},
        ProblemCase{"WrongSizedInputLower", "mpc.input_lower",
                    [](MpcProblem& p) { p.input_lower = Eigen::VectorXd(); }},
        ProblemCase{"NanInputUpper", "mpc.input_upper", [](MpcProblem& p) { p.input_upper(0) = kNan; }},
        ProblemCase{"WrongSizedStateScale", "mpc.state_scale",
                    [](MpcProblem& p) { p.state_scale = Eigen::VectorXd::Ones(1); }},
        ProblemCase{"NegativeInputScale", "mpc.input_scale", [](MpcProblem& p) { p.input_scale(1) = -1.0; }},
        ProblemCase{"WrongSizedInputScale", "mpc.input_scale",
                    [](MpcProblem& p) { p.input_scale = Eigen::VectorXd::Ones(5); }},
        ProblemCase{"X0OutsideBounds", "mpc.x0", [](MpcProblem& p) { p.initial_state(0) = 2.0; }},
        ProblemCase{"NanTerminalScale", "mpc.terminal_scale", [](MpcProblem& p) { p.terminal_scale = kNan; }},
        ProblemCase{"WrongSizedPoles", "mpc.terminal.poles",
                    [](MpcProblem& p) { p.terminal.poles = Eigen::VectorXd::Constant(3, -1.0); }},
        ProblemCase{"UnstablePole", "mpc.terminal.poles", [](MpcProblem& p) { p.terminal.poles(0) = 1.0; }},
        ProblemCase{"NanLevel", "mpc.terminal.level", [](MpcProblem& p) { p.terminal.level = kNan; }}),
    [](const ::testing::TestParamInfo<ProblemCase>& info) { return std::string(info.param.name); });

class InvalidOptions : public ::testing::TestWithParam<OptionsCase> {};

TEST_P(InvalidOptions, AreRefusedNamingTheFieldByTheController) {
  MpcOptions options;
  GetParam().spoil(options);
  const auto model = testing::cstr_model();
  const MpcProblem problem = testing::cstr_problem();
  EXPECT_EQ(thrown_key([&] { MpcController controller(model, problem, options); }), GetParam().key);
  EXPECT_EQ(thrown_key([&] { ClosedLoop loop(model, problem, options); }), GetParam().key);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, InvalidOptions,
    ::testing::Values(
        OptionsCase{"NanCostTolerance", "solver.relative_cost_tolerance",
                    [](MpcOptions& o) { o.relative_cost_tolerance = kNan; }},
        OptionsCase{"NegativeStepTolerance", "solver.relative_step_tolerance",
                    [](MpcOptions& o) { o.relative_step_tolerance = -1.0; }},
        OptionsCase{"ZeroConstraintTolerance", "solver.constraint_tolerance",
                    [](MpcOptions& o) { o.constraint_tolerance = 0.0; }},
        OptionsCase{"NanStallTolerance", "solver.stall_step_tolerance",
                    [](MpcOptions& o) { o.stall_step_tolerance = kNan; }},
        OptionsCase{"ZeroIterations", "solver.max_iterations", [](MpcOptions& o) { o.max_iterations = 0; }},
        OptionsCase{"InfiniteFeasibility", "solver.feasibility_tolerance",
                    [](MpcOptions& o) { o.feasibility_tolerance = std::numeric_limits<double>::infinity(); }},
        OptionsCase{"ZeroPlantTolerance", "solver.plant_tolerance", [](MpcOptions& o) { o.plant_tolerance = 0.0; }},
        OptionsCase{"ZeroSqpIterations", "solver.sqp.max_iterations", [](MpcOptions& o) { o.sqp.max_iterations = 0; }},
        OptionsCase{"NanStationarity", "solver.sqp.stationarity_tolerance",
                    [](MpcOptions& o) { o.sqp.stationarity_tolerance = kNan; }},
        OptionsCase{"NegativeSqpFeasibility", "solver.sqp.feasibility_tolerance",
                    [](MpcOptions& o) { o.sqp.feasibility_tolerance = -1e-10; }},
        OptionsCase{"ZeroComplementarity", "solver.sqp.complementarity_tolerance",
                    [](MpcOptions& o) { o.sqp.complementarity_tolerance = 0.0; }},
        OptionsCase{"NanEigenvalueFloor", "solver.sqp.eigenvalue_floor",
                    [](MpcOptions& o) { o.sqp.eigenvalue_floor = kNan; }},
        OptionsCase{"ArmijoOne", "solver.sqp.armijo", [](MpcOptions& o) { o.sqp.armijo = 1.0; }}),
    [](const ::testing::TestParamInfo<OptionsCase>& info) { return std::string(info.param.name); });

// validate() lists every problem with its key; the controller throws one
// InvalidSetting with them all.
TEST(InvalidOptions, EveryProblemIsListedAtOnce) {
  MpcOptions options;
  options.constraint_tolerance = 0.0;
  options.sqp.max_iterations = 0;
  options.sqp.armijo = 1.0;
  std::vector<std::string> keys;
  for (const SettingProblem& p : validate(options)) keys.push_back(p.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"solver.constraint_tolerance", "solver.sqp.max_iterations",
                                            "solver.sqp.armijo"}));
  EXPECT_TRUE(validate(MpcOptions{}).empty());
  try {
    MpcController controller(testing::cstr_model(), testing::cstr_problem(), options);
    FAIL() << "nothing thrown";
  } catch (const InvalidSetting& e) {
    EXPECT_EQ(e.problems().size(), 3u) << e.what();
  }
}

TEST(InvalidProblem, EveryProblemIsListedAtOnce) {
  MpcProblem problem = testing::cstr_problem();
  problem.nodes = 1;
  problem.initial_state = Eigen::VectorXd::Zero(5);  // a wrong size: nothing indexes it
  problem.terminal.poles(0) = 1.0;
  const auto model = testing::cstr_model();
  std::vector<std::string> keys;
  for (const SettingProblem& p : problem.validate(model->info())) keys.push_back(p.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"mpc.nodes", "mpc.x0", "mpc.terminal.poles"}));
  EXPECT_TRUE(testing::cstr_problem().validate(model->info()).empty());
}

TEST(InvalidModel, NoModelIsRefusedNamingTheModel) {
  EXPECT_EQ(thrown_key([] { ClosedLoop loop(nullptr, testing::cstr_problem(), MpcOptions{}); }), "model");
}

TEST(ValidSettings, TheDefaultsAndThePaperProblemsAreAccepted) {
  // The cases above must fail for their spoiled field, not for the base.
  EXPECT_EQ(thrown_key([] { ClosedLoop loop(testing::cstr_model(), testing::cstr_problem(), MpcOptions{}); }),
            "nothing thrown");
  EXPECT_EQ(thrown_key([] { ClosedLoop loop(testing::vdp_model(), testing::vdp_problem(), MpcOptions{}); }),
            "nothing thrown");
}

}  // namespace
}  // namespace hps::mpc
