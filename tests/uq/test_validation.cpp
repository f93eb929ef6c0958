#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "hps/invalid_setting.hpp"
#include "hps/uq/run.hpp"
#include "hps/uq/study/validate_run_options.hpp"
#include "tests/support/shipped_scenarios.hpp"

// uq::run validates the scenario and the study settings before it computes
// anything: an InvalidSetting naming the field, never a half-run study.

namespace hps::uq {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct StudyCase {
  const char* name;
  const char* key;
  std::function<void(Scenario&, RunOptions&)> spoil;
};

class InvalidStudy : public ::testing::TestWithParam<StudyCase> {};

TEST_P(InvalidStudy, IsRefusedNamingTheFieldBeforeAnySampleRuns) {
  Scenario scenario = testing::shipped_scenario("vdp_paper.toml");
  RunOptions options = scenario.study;
  GetParam().spoil(scenario, options);
  RunSummary summary;
  summary.samples = -1;  // untouched when run() refuses
  try {
    run(scenario, options, &summary);
    ADD_FAILURE() << "nothing thrown";
  } catch (const InvalidSetting& e) {
    EXPECT_EQ(e.key(), GetParam().key) << e.what();
  }
  EXPECT_EQ(summary.samples, -1);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, InvalidStudy,
    ::testing::Values(
        StudyCase{"NegativeThreads", "threads", [](Scenario&, RunOptions& o) { o.threads = -1; }},
        StudyCase{"NegativeInFlight", "max_in_flight", [](Scenario&, RunOptions& o) { o.max_in_flight = -2; }},
        StudyCase{"NegativeNoiseProbes", "noise_probes", [](Scenario&, RunOptions& o) { o.noise_probes = -1; }},
        // The Monte Carlo settings are checked when the method is gPC too.
        StudyCase{"NegativeSamplesInAGpcStudy", "study.mc.samples",
                  [](Scenario&, RunOptions& o) {
                    o.method = Method::Gpc;
                    o.mc.samples = -5;
                  }},
        StudyCase{"OneSample", "study.mc.samples",
                  [](Scenario&, RunOptions& o) {
                    o.method = Method::MonteCarlo;
                    o.mc.samples = 1;
                  }},
        StudyCase{"NegativeOrder", "study.gpc.order", [](Scenario&, RunOptions& o) { o.gpc.order = -1; }},
        // And the gPC settings when the method is Monte Carlo.
        StudyCase{"TooFewPointsInAnMcStudy", "study.gpc.points",
                  [](Scenario&, RunOptions& o) {
                    o.method = Method::MonteCarlo;
                    o.gpc.points = {3};
                  }},
        StudyCase{"PointsPerParameterMismatch", "study.gpc.points",
                  [](Scenario&, RunOptions& o) { o.gpc.points = {20, 20, 20}; }},
        StudyCase{"NanHyperbolicQ", "study.gpc.q",
                  [](Scenario&, RunOptions& o) {
                    o.gpc.basis = BasisKind::Hyperbolic;
                    o.gpc.q = kNan;
                  }},
        StudyCase{"NoModel", "model", [](Scenario& s, RunOptions&) { s.model = nullptr; }},
        StudyCase{"WrongSizedTheta", "parameters",
                  [](Scenario& s, RunOptions&) { s.nominal_theta = Eigen::VectorXd::Zero(7); }},
        StudyCase{"UncertainIndexOutOfRange", "parameters.B",
                  [](Scenario& s, RunOptions&) { s.uncertain.back().index = 9; }},
        StudyCase{"WrongSizedQ", "mpc.Q",
                  [](Scenario& s, RunOptions&) { s.problem.state_weight = Eigen::MatrixXd::Identity(3, 3); }},
        StudyCase{"AdaptiveGpcWithACheckpoint", "checkpoint",
                  [](Scenario&, RunOptions& o) {
                    o.gpc.algorithm = GpcAlgorithm::Adaptive;
                    o.gpc.tolerance = 1e-3;
                    o.checkpoint.path = "unused.hpsstate";
                  }},
        StudyCase{"LejaGridInAShard", "shard",
                  [](Scenario&, RunOptions& o) {
                    o.gpc.rule = RuleKind::Leja;
                    o.shard = {0, 2};
                  }},
        StudyCase{"NanPlantTolerance", "solver.plant_tolerance",
                  [](Scenario& s, RunOptions&) { s.mpc.plant_tolerance = kNan; }}),
    [](const ::testing::TestParamInfo<StudyCase>& info) { return std::string(info.param.name); });

// run() lists every problem of the scenario and the settings in one
// InvalidSetting, in the order: scenario, MPC problem, solver, study.
TEST(InvalidStudy, EveryProblemIsListedAtOnce) {
  Scenario scenario = testing::shipped_scenario("vdp_paper.toml");
  scenario.problem.state_weight = Eigen::MatrixXd::Identity(3, 3);
  scenario.mpc.plant_tolerance = kNan;
  RunOptions options = scenario.study;
  options.threads = -1;
  options.gpc.order = -1;
  try {
    run(scenario, options);
    FAIL() << "nothing thrown";
  } catch (const InvalidSetting& e) {
    std::vector<std::string> keys;
    for (const SettingProblem& p : e.problems()) keys.push_back(p.key);
    EXPECT_EQ(keys, (std::vector<std::string>{"mpc.Q", "solver.plant_tolerance", "threads", "study.gpc.order"}))
        << e.what();
    EXPECT_EQ(e.key(), "mpc.Q");
    // One line per problem, "key: expectation".
    EXPECT_NE(std::string(e.what()).find("\nthreads: expected a non-negative thread count"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(validate(scenario.study, scenario.dimension()).empty());
}

}  // namespace
}  // namespace hps::uq
