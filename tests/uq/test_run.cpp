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
#include "tests/support/linear_study.hpp"
#include "tests/support/test_folder.hpp"

namespace hps::uq {
namespace {

TEST(Run, GpcReproducesClosedFormMomentsOfALinearClosedLoop) {
  const Scenario s = testing::shifted_linear_study();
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
        o.block_samples = 4;  // three blocks of each: the merge tree is exercised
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

// Shards reduced on their own and merged give the files of one run, for any
// number of shards (more shards than blocks, too).
TEST(Run, ShardsMergedGiveTheFilesOfOneRun) {
  Scenario s = testing::shipped_scenario("vdp_paper.toml");
  const testing::TestFolder scratch;
  for (const Method method : {Method::Gpc, Method::MonteCarlo}) {
    RunOptions o = s.study;
    o.method = method;
    o.gpc.points = {3};
    o.gpc.order = 2;
    o.mc.samples = 14;
    o.block_samples = 2;
    o.threads = 2;
    const auto files_of = [&](const Result& r, const RunSummary& summary, const std::string& name) {
      const auto folder = scratch / (std::string(method_name(method)) + "_" + name);
      std::filesystem::create_directories(folder);
      io::write_result_files(folder.string(), s, o, r, summary);
      std::string text = read_file((folder / "moments.csv").string());
      text += read_file((folder / (method == Method::Gpc ? "sobol.csv" : "mc_errors.csv")).string());
      return text;
    };
    RunSummary one_summary;
    const Result one = run(s, o, &one_summary);
    const std::string expected = files_of(one, one_summary, "one");
    for (const int count : {2, 3, 9}) {
      std::vector<StudyState> shards;
      std::vector<std::string> names;
      for (int i = count - 1; i >= 0; --i) {  // in any order
        RunOptions shard = o;
        shard.shard = {i, count};
        shard.threads = 1 + i % 2;
        shards.push_back(run_shard(s, shard));
        names.push_back("shard " + std::to_string(i));
      }
      RunSummary summary;
      const Result merged = finish_study(s, o, merge_shards(std::move(shards), names), &summary);
      EXPECT_EQ(files_of(merged, summary, std::to_string(count)), expected) << method_name(method) << " " << count;
      EXPECT_EQ(summary.solves, one_summary.solves);
      EXPECT_EQ(summary.failed_samples, one_summary.failed_samples);
      EXPECT_EQ(summary.noise_floor, one_summary.noise_floor);
    }
  }
}

TEST(Run, MergeRefusesMissingDuplicatedAndForeignShards) {
  Scenario s = testing::shipped_scenario("vdp_paper.toml");
  RunOptions o = s.study;
  o.method = Method::MonteCarlo;
  o.mc.samples = 6;
  o.block_samples = 2;
  o.noise_probes = 0;
  const auto shard = [&](int i, RunOptions options) {
    options.shard = {i, 3};
    return run_shard(s, options);
  };
  const auto message = [](std::vector<StudyState> shards) {
    try {
      merge_shards(std::move(shards), {"a", "b", "c", "d"});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const StudyState s0 = shard(0, o), s1 = shard(1, o), s2 = shard(2, o);
  EXPECT_NE(message({s0, s2}).find("missing shard: none of the shards given holds block 1 (of 3 blocks)"), std::string::npos) << message({s0, s2});
  EXPECT_NE(message({s0, s1}).find("holds block 2 (of 3 blocks)"), std::string::npos);
  EXPECT_NE(message({s0, s1, s1, s2}).find("duplicated shard: b and c both hold block 1"), std::string::npos)
      << message({s0, s1, s1, s2});
  RunOptions other = o;
  other.mc.seed = 77;
  EXPECT_NE(message({s0, shard(1, other), s2}).find("b is of another study than a; differs: study.mc.seed"),
            std::string::npos);
  EXPECT_EQ(message({s2, s0, s1}), "accepted");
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
  Scenario s = testing::shifted_linear_study();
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

// Peak RSS says nothing under a sanitizer, whose allocator keeps freed
// memory in quarantine: the test exists in the plain builds only.
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

TEST(Run, MonteCarloMemoryDoesNotGrowWithSamples) {
  // A cheap study: one tiny MPC solve per sample.
  Scenario s = testing::shifted_linear_study();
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
