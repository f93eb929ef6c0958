#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hps/io/result_files.hpp"
#include "hps/io/scenario_file.hpp"
#include "hps/mpc/autodiff_model.hpp"
#include "hps/mpc/closed_loop.hpp"
#include "hps/uq/run.hpp"
#include "hps/models/cstr.hpp"
#include "hps/models/registry.hpp"
#include "tests/support/test_models.hpp"
#include "tests/support/shipped_scenarios.hpp"
#include "tests/support/test_folder.hpp"

namespace hps::uq {
namespace {

// The shifted linear plant: x(t) does not depend on θ and u(t) is affine in θ.
Scenario linear_scenario() {
  Scenario s;
  s.model = mpc::make_model(testing::ShiftedLinear{});
  s.problem = mpc::MpcProblem::with_model_defaults(s.model->info());
  s.problem.nodes = 6;
  s.problem.horizon = 1.0;
  s.problem.sample_time = 0.1;
  s.problem.final_time = 1.0;
  s.problem.state_weight = Eigen::Matrix2d::Identity();
  s.problem.input_weight = Eigen::Matrix2d::Identity();
  s.problem.initial_state = Eigen::Vector2d(1.0, 0.0);
  s.problem.terminal.poles = Eigen::Vector2d(-1.0, -2.0);
  s.problem.terminal.level = 10.0;
  s.mpc.relative_cost_tolerance = 1e-14;
  s.nominal_theta = Eigen::VectorXd::Constant(1, 0.3);
  s.uncertain.push_back({"offset", 0, chaos::Distribution::normal(0.3, 0.1)});
  return s;
}

TEST(Run, GpcReproducesClosedFormMomentsOfALinearClosedLoop) {
  const Scenario s = linear_scenario();
  RunOptions o;
  o.gpc.points = {4};
  o.gpc.order = 3;
  o.threads = 2;
  RunSummary summary;
  const Result r = run(s, o, &summary);
  ASSERT_EQ(summary.failed_samples, 0);
  mpc::ClosedLoop loop(s.model, s.problem, s.mpc);
  const mpc::ClosedLoopResult nominal = loop.run(s.nominal_theta);
  const Eigen::Vector2d e = testing::ShiftedLinear::disturbance();
  for (int k = 0; k < r.instant_count(); ++k) {
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(r.mean(i, k), nominal.states(i, k), 1e-10);       // x does not depend on θ
      EXPECT_NEAR(r.variance(i, k), 0.0, 1e-10);
      EXPECT_NEAR(r.mean(2 + i, k), nominal.inputs(i, k), 1e-10);   // u is affine in θ
      EXPECT_NEAR(r.variance(2 + i, k), e(i) * e(i) * 0.01, 1e-10);
      EXPECT_NEAR(r.skewness(2 + i, k), 0.0, 1e-6);                 // and Gaussian
      EXPECT_NEAR(r.kurtosis(2 + i, k), 3.0, 1e-6);
    }
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Run, OneAndTwoThreadsGiveIdenticalFiles) {
  Scenario s = testing::shipped_scenario("cstr_paper.toml");
  const testing::TestFolder scratch;
  for (const mpc::SolverKind solver : {mpc::SolverKind::Slsqp, mpc::SolverKind::Sqp}) {
    s.mpc.solver = solver;
    for (const Method method : {Method::Gpc, Method::MonteCarlo}) {
      std::string files[2];
      for (int threads : {1, 2}) {
        RunOptions o = s.study;
        o.method = method;
        o.gpc.points = {3};
        o.gpc.order = 2;
        o.mc.samples = 12;
        o.threads = threads;
        o.max_in_flight = threads == 2 ? 3 : 1;  // let results arrive out of order
        RunSummary summary;
        const Result r = run(s, o, &summary);
        const auto folder = scratch / ("threads_" + std::to_string(threads));
        std::filesystem::create_directories(folder);
        io::write_result_files(folder.string(), s, o, r, summary);
        files[threads - 1] = read_file((folder / "moments.csv").string());
        if (method == Method::Gpc) files[threads - 1] += read_file((folder / "sobol.csv").string());
        ASSERT_EQ(summary.failed_samples, 0);
      }
      EXPECT_FALSE(files[0].empty());
      EXPECT_EQ(files[0], files[1]) << method_name(method) << " " << mpc::solver_name(solver);
    }
  }
}

TEST(Run, FailedSamplesAreReportedAndTheOthersKept) {
  Scenario s = testing::shipped_scenario("cstr_paper.toml");
  testing::FailingAbove<models::Cstr> failing;
  failing.parameter = 0;
  failing.threshold = 7.2e10 + 3.6e9;  // k0 above mean + σ fails
  s.model = mpc::make_model(failing);
  s.mpc.solver = mpc::SolverKind::Sqp;  // for speed: how failures are kept does not depend on the solver
  RunOptions mc = s.study;
  mc.method = Method::MonteCarlo;
  mc.mc.samples = 30;
  RunSummary summary;
  const Result r = run(s, mc, &summary);
  EXPECT_GT(summary.failed_samples, 0);
  EXPECT_LT(summary.failed_samples, 30);
  EXPECT_EQ(r.used_samples + summary.failed_samples, 30);
  EXPECT_EQ(static_cast<std::int64_t>(r.failures.size()), summary.failed_samples);
  for (const auto& f : r.failures) {
    EXPECT_GT(f.theta(0), failing.threshold);
    EXPECT_NE(f.reason.find("injected model failure"), std::string::npos) << f.reason;
  }
  EXPECT_TRUE(r.mean.allFinite());  // the good samples' statistics are intact
  EXPECT_TRUE(summary.moments_valid);

  RunOptions gpc = s.study;
  gpc.gpc.points = {3};
  gpc.gpc.order = 2;
  const Result g = run(s, gpc, &summary);
  EXPECT_EQ(summary.failed_samples, 3);  // the three nodes at ξ_k0 = +√3
  EXPECT_FALSE(summary.moments_valid);
  EXPECT_EQ(g.first_invalid_instant, 0);
  EXPECT_TRUE(g.mean.array().isNaN().all());
}

// Records what a run tells its observer.
struct RecordingObserver : RunObserver {
  std::vector<RunProgress> samples, finishes;
  void on_sample(const RunProgress& p) override { samples.push_back(p); }
  void on_finish(const RunProgress& p) override { finishes.push_back(p); }
};

TEST(Run, TellsTheObserverOfEverySampleInOrderAndPrintsNothing) {
  Scenario s = linear_scenario();
  s.problem.final_time = 0.3;
  testing::FailingAbove<testing::ShiftedLinear> failing;
  failing.threshold = 0.35;  // about 30 % of the offsets fail
  s.model = mpc::make_model(failing);
  RunOptions o;
  o.method = Method::MonteCarlo;
  o.mc.samples = 40;
  o.threads = 2;
  o.max_in_flight = 6;  // results arrive out of order; the observer must not see that
  RecordingObserver observer;
  o.observer = &observer;
  RunSummary summary;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const Result r = run(s, o, &summary);
  const std::string out = ::testing::internal::GetCapturedStdout(), err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");

  ASSERT_GT(summary.failed_samples, 0);
  ASSERT_EQ(observer.samples.size(), 40u);
  std::int64_t failed_so_far = 0;
  std::size_t next_failure = 0;
  for (std::size_t i = 0; i < observer.samples.size(); ++i) {
    const RunProgress& p = observer.samples[i];
    EXPECT_EQ(p.done, static_cast<std::int64_t>(i) + 1);
    EXPECT_EQ(p.total, 40);
    // Reduced in index order: sample i's failure is counted at done = i + 1.
    if (next_failure < r.failures.size() && r.failures[next_failure].index == static_cast<std::int64_t>(i)) {
      ++failed_so_far;
      ++next_failure;
    }
    EXPECT_EQ(p.failed, failed_so_far) << "sample " << i;
    EXPECT_GE(p.elapsed_seconds, i == 0 ? 0.0 : observer.samples[i - 1].elapsed_seconds);
  }
  ASSERT_EQ(observer.finishes.size(), 1u);
  EXPECT_EQ(observer.finishes[0].done, 40);
  EXPECT_EQ(observer.finishes[0].failed, summary.failed_samples);
  EXPECT_GE(observer.finishes[0].elapsed_seconds, observer.samples.back().elapsed_seconds);
  EXPECT_LE(observer.finishes[0].elapsed_seconds, summary.wall_seconds);
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
TEST(Run, DISABLED_MonteCarloMemoryDoesNotGrowWithSamples) {}
#else
long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

TEST(Run, MonteCarloMemoryDoesNotGrowWithSamples) {
  // A cheap study: one tiny MPC solve per sample.
  Scenario s = linear_scenario();
  s.problem.nodes = 2;
  s.problem.final_time = 0.0;
  RunOptions o;
  o.method = Method::MonteCarlo;
  o.threads = 2;
  o.mc.samples = 1000;
  run(s, o);
  const long after_small = peak_rss_kb();
  o.mc.samples = 100000;
  RunSummary summary;
  run(s, o, &summary);
  const long after_large = peak_rss_kb();
  EXPECT_EQ(summary.failed_samples, 0);
  std::printf("peak RSS %ld kB after 10^3 samples, %ld kB after 10^5 more\n", after_small, after_large);
  // 100× the samples, not a megabyte more at the peak.
  EXPECT_LT(after_large - after_small, 1024) << after_small << " kB then " << after_large << " kB";
}
#endif

}  // namespace
}  // namespace hps::uq
