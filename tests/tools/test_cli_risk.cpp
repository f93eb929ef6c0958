#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "hps/io/scenario_file.hpp"
#include "hps/models/registry.hpp"
#include "hps/uq/reliability/risk_study.hpp"
#include "tests/support/study_output.hpp"
#include "tests/support/test_folder.hpp"

// `hps risk` end to end: what it prints and writes, equal to the library's
// estimate for the same settings, and its errors.

namespace {

namespace fs = std::filesystem;
namespace rel = hps::uq::reliability;
using hps::testing::TestFolder;

hps::testing::Command hps(const std::string& arguments) {
  return hps::testing::run_command(std::string(HPS_BINARY) + " " + arguments);
}

// The paper's CSTR with two events.
fs::path write_scenario(const fs::path& folder) {
  std::ifstream in(std::string(HPS_SOURCE_DIR) + "/models/cstr_paper.toml");
  std::stringstream text;
  text << in.rdbuf();
  text << R"(
[[events]]
name = "warm"
quantity = "T"
above = 3.7
window = [0.025, 3.0]

[[events]]
name = "strong_cooling"
quantity = "u2"
below = -60.0
)";
  const fs::path path = folder / "cstr_events.toml";
  std::ofstream(path) << text.str();
  return path;
}

// The same, the loops cut to their first minute (41 solves instead of 121),
// for tests that compare bytes and do not need the whole trajectory.
fs::path write_first_minute_scenario(const fs::path& folder) {
  std::string text = hps::testing::file_text(write_scenario(folder));
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"final_time = 3.0", "final_time = 1.0"},
                                 {"window = [0.025, 3.0]", "window = [0.025, 1.0]"}}) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("write_first_minute_scenario: no " + from);
    text.replace(at, from.size(), to);
  }
  const fs::path path = folder / "cstr_events_first_minute.toml";
  std::ofstream(path) << text;
  return path;
}

TEST(CliRisk, MonteCarloWritesRiskJsonLikeTheLibrary) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  const fs::path out = folder.path() / "out";
  const auto run = hps("risk " + scenario.string() + " --method mc --max-runs 200 --seed 3 --threads 2 --out " +
                       out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("warm (T above 3.7, t in [0.025, 3]): P = "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("strong_cooling (u2 below -60)"), std::string::npos) << run.output;
  std::ifstream in(out / "risk.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["events"].size(), 2u);
  EXPECT_FALSE(fs::exists(out / "risk.json.tmp"));

  const hps::uq::Scenario s = hps::io::load_scenario(scenario.string(), hps::models::builtin_models());
  rel::RiskOptions o;
  o.method = rel::RiskMethod::MonteCarlo;
  o.max_runs = 200;
  o.seed = 3;
  o.threads = 1;
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& e = j["events"][i];
    const rel::RiskEstimate library = rel::estimate_risk(s, s.events[i], o);
    EXPECT_EQ(e["name"], s.events[i].name);
    EXPECT_EQ(e["method"], "mc");
    EXPECT_EQ(e["runs"], 200);
    EXPECT_EQ(e["hits"], library.hits);
    EXPECT_EQ(e["probability"].get<double>(), library.probability);
    EXPECT_EQ(e["interval"][0].get<double>(), library.lower);
    EXPECT_EQ(e["interval"][1].get<double>(), library.upper);
    EXPECT_EQ(e["interval_kind"], "clopper-pearson");
    ASSERT_EQ(e["hit_samples"].size(), static_cast<std::size_t>(library.hits));
    for (const nlohmann::json& h : e["hit_samples"]) {
      EXPECT_GT(h["margin"].get<double>(), 0.0);
      EXPECT_TRUE(h["theta"].contains("k0") && h["theta"].contains("dH"));
    }
  }
  EXPECT_GT(j["events"][0]["hits"].get<int>(), 0);
}

bool killed(const hps::testing::Command& c) { return c.exit_code == -1 || c.exit_code == 137; }

// SIGKILL after the 1st checkpoint, then the 2nd of a resume on another
// thread count, then a resume to the end: the risk.json of an uninterrupted
// run, byte for byte, for Monte Carlo (a checkpoint per batch of 1024 loops,
// both events on the same loops: 3 × 1024 + 28, so the second kill falls
// after the third batch and the last resume runs the fourth) and subset
// simulation (one per step of the chains, the kills in its levels).
TEST(CliRisk, KilledAndResumedEstimatesEndByteIdentical) {
  TestFolder folder;
  const fs::path whole_loops = write_scenario(folder.path());
  const fs::path first_minute = write_first_minute_scenario(folder.path());
  for (const std::string& options : {std::string(" --method mc --max-runs 3100"),
                                    std::string(" --method subset --subset-chains plain --level-runs 100 "
                                                "--max-runs 400"),
                                    std::string(" --method subset --level-runs 100 --max-runs 440"),
                                    std::string(" --method subset --max-runs 440")}) {  // N from the budget
    SCOPED_TRACE(options);
    const fs::path whole = folder.path() / "whole", resumed = folder.path() / "resumed";
    fs::remove_all(whole);
    fs::remove_all(resumed);
    // Monte Carlo's batches do not need the whole loops; subset simulation's
    // levels need the rarer events of the whole window.
    const fs::path& scenario = options.find("subset") == std::string::npos ? first_minute : whole_loops;
    const std::string unseeded = "risk " + scenario.string() + options;
    const std::string base = unseeded + " --seed 5";
    ASSERT_EQ(hps(base + " --threads 2 --out " + whole.string()).exit_code, 0);
    const std::string interrupted = base + " --checkpoint-seconds 0 --out " + resumed.string();
    const auto first = hps(interrupted + " --threads 2 --kill-after-checkpoint 1");
    EXPECT_TRUE(killed(first)) << first.output;
    EXPECT_TRUE(fs::exists(resumed / "checkpoint.hpsstate"));
    EXPECT_FALSE(fs::exists(resumed / "risk.json"));
    const auto refused = hps(interrupted + " --threads 2");
    EXPECT_EQ(refused.exit_code, 2) << refused.output;
    EXPECT_NE(refused.output.find("pass --resume to continue it"), std::string::npos) << refused.output;
    const auto other = hps(unseeded + " --seed 6 --resume --checkpoint-seconds 0 --out " + resumed.string());
    EXPECT_EQ(other.exit_code, 2) << other.output;
    EXPECT_NE(other.output.find("changed: risk.seed (was 5, now 6)"), std::string::npos) << other.output;
    EXPECT_TRUE(killed(hps(interrupted + " --threads 1 --resume --kill-after-checkpoint 2")));
    const auto last = hps(interrupted + " --threads 2 --resume");
    ASSERT_EQ(last.exit_code, 0) << last.output;
    EXPECT_FALSE(fs::exists(resumed / "checkpoint.hpsstate"));  // served, removed with the previous folder
    EXPECT_EQ(hps::testing::file_text(resumed / "risk.json"), hps::testing::file_text(whole / "risk.json"));
  }
}

// Ctrl-C (SIGINT, raised by the program after its first checkpoint: no
// timing) stops the estimates after the closed loops under way: exit 130,
// the checkpoint and no risk.json; --resume then writes the risk.json of an
// uninterrupted run.
TEST(CliRisk, InterruptedEstimatesKeepTheirCheckpointAndResumeByteIdentical) {
  TestFolder folder;
  const fs::path scenario = write_first_minute_scenario(folder.path());
  const std::string base = "risk " + scenario.string() + " --method mc --max-runs 2100 --seed 4 --no-progress";
  const fs::path whole = folder.path() / "whole", resumed = folder.path() / "resumed";
  ASSERT_EQ(hps(base + " --threads 2 --out " + whole.string()).exit_code, 0);
  const std::string interrupted = base + " --checkpoint-seconds 0 --out " + resumed.string();
  const auto first = hps(interrupted + " --threads 2 --interrupt-after-checkpoint 1");
  EXPECT_EQ(first.exit_code, 130) << first.output;
  EXPECT_NE(first.output.find("hps: interrupted: risk estimates stopped on request"), std::string::npos)
      << first.output;
  EXPECT_TRUE(fs::exists(resumed / "checkpoint.hpsstate"));
  EXPECT_FALSE(fs::exists(resumed / "risk.json"));
  const auto last = hps(interrupted + " --threads 1 --resume");
  ASSERT_EQ(last.exit_code, 0) << last.output;
  EXPECT_EQ(hps::testing::file_text(resumed / "risk.json"), hps::testing::file_text(whole / "risk.json"));
}

TEST(CliRisk, BadOptionsAreRefusedBeforeAnythingIsCreated) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  const fs::path out = folder.path() / "o";
  const auto run = hps("risk " + scenario.string() + " --method subset --level-runs 105 --out " + out.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("risk.samples_per_level"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(out));
  const auto chains =
      hps("risk " + scenario.string() + " --method subset --subset-chains screened --out " + out.string());
  EXPECT_NE(chains.exit_code, 0) << chains.output;
  EXPECT_NE(chains.output.find("--subset-chains"), std::string::npos) << chains.output;
  EXPECT_FALSE(fs::exists(out));
  // An option the method would not use, every one at once.
  const std::string subset = "used only by subset simulation";
  const std::vector<std::pair<std::string, std::vector<std::string>>> unused = {
      {" --method mc --level-runs 100 --subset-chains plain --target-cov 0.2",
       {"--level-runs (risk.samples_per_level): " + subset, "--subset-chains (risk.subset_chains): " + subset,
        "--target-cov (risk.target_cov): used only by --method auto"}},
      {" --method importance --level-runs 100", {"--level-runs (risk.samples_per_level): " + subset}},
      {" --method subset --target-cov 0.2", {"--target-cov (risk.target_cov): used only by --method auto"}},
  };
  for (const auto& [options, messages] : unused) {
    const auto c = hps("risk " + scenario.string() + options + " --out " + out.string());
    EXPECT_EQ(c.exit_code, 2) << options << "\n" << c.output;
    for (const std::string& m : messages) EXPECT_NE(c.output.find(m), std::string::npos) << options << "\n" << c.output;
    EXPECT_FALSE(fs::exists(out)) << options;
  }
}

// Without --level-runs, N comes from the budget and the surrogate's P, said
// in the printout and in risk.json; with it, risk.json has no such fields
// and the estimate is the library's for that N. A budget too small for a
// level of 100 points is refused naming --max-runs and --level-runs, and
// leaves no folder.
TEST(CliRisk, SubsetLevelSizeFromTheBudgetIsSaid) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  const fs::path sized = folder.path() / "sized", given = folder.path() / "given";
  const std::string base = "risk " + scenario.string() + " --event warm --method subset --seed 3 --threads 2";
  const auto run = hps(base + " --max-runs 436 --out " + sized.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("closed loops per level (no --level-runs given): from the budget"), std::string::npos) << run.output;
  std::ifstream in(sized / "risk.json");
  const nlohmann::json e = nlohmann::json::parse(in)["events"][0];
  const std::int64_t n = e["level_runs"].get<std::int64_t>();
  EXPECT_EQ(n, e["levels"][0]["runs"].get<std::int64_t>());
  EXPECT_NE(e["level_runs_choice"].get<std::string>().find("surrogate's P"), std::string::npos);
  EXPECT_LE(e["runs"].get<std::int64_t>(), 436);

  const auto explicit_n = hps(base + " --max-runs 436 --level-runs " + std::to_string(n) + " --out " + given.string());
  ASSERT_EQ(explicit_n.exit_code, 0) << explicit_n.output;
  std::ifstream in_given(given / "risk.json");
  const nlohmann::json g = nlohmann::json::parse(in_given)["events"][0];
  EXPECT_FALSE(g.contains("level_runs"));
  EXPECT_FALSE(g.contains("level_runs_choice"));
  EXPECT_EQ(g["probability"].get<double>(), e["probability"].get<double>());
  EXPECT_EQ(g["runs"], e["runs"]);
  const hps::uq::Scenario s = hps::io::load_scenario(scenario.string(), hps::models::builtin_models());
  rel::RiskOptions o;
  o.method = rel::RiskMethod::Subset;
  o.samples_per_level = n;
  o.max_runs = 436;
  o.seed = 3;
  o.threads = 1;
  const rel::RiskEstimate library = rel::estimate_risk(s, s.events[0], o);
  EXPECT_EQ(g["probability"].get<double>(), library.probability);
  EXPECT_EQ(g["interval"][1].get<double>(), library.upper);

  const fs::path small = folder.path() / "small";
  const auto refused = hps(base + " --max-runs 200 --out " + small.string());
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--max-runs (risk.max_runs)"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--level-runs"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(small / "risk.json"));
  const auto tiny = hps(base + " --max-runs 60 --out " + small.string());
  EXPECT_EQ(tiny.exit_code, 2) << tiny.output;
  EXPECT_NE(tiny.output.find("--level-runs"), std::string::npos) << tiny.output;
}

// Progress on stderr, as `hps run` reports it (a line every 5 s and one at
// the end when stderr is not a terminal): the closed loops of both events'
// one set of loops; nothing with --no-progress, the same risk.json.
TEST(CliRisk, ProgressOnStderrUnlessNoProgress) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  const std::string base = "risk " + scenario.string() + " --method mc --max-runs 200 --seed 3 --threads 2";
  const fs::path reported = folder.path() / "reported", quiet = folder.path() / "quiet";
  const fs::path err = folder.path() / "stderr.txt", quiet_err = folder.path() / "quiet_stderr.txt";
  // The subshell's stderr to a file, its stdout to the test.
  const auto run = hps::testing::run_command("{ " + std::string(HPS_BINARY) + " " + base + " --out " +
                                             reported.string() + " 2>" + err.string() + "; }");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string progress = hps::testing::file_text(err);
  EXPECT_NE(progress.find("progress: 200/200 closed loops, "), std::string::npos) << progress;
  EXPECT_EQ(progress.find("/400"), std::string::npos) << progress;  // one set of loops for both events
  EXPECT_EQ(run.output.find("progress:"), std::string::npos) << run.output;  // not on stdout
  const auto silent = hps::testing::run_command("{ " + std::string(HPS_BINARY) + " " + base + " --no-progress --out " +
                                                quiet.string() + " 2>" + quiet_err.string() + "; }");
  ASSERT_EQ(silent.exit_code, 0) << silent.output;
  EXPECT_EQ(hps::testing::file_text(quiet_err), "");
  EXPECT_EQ(hps::testing::file_text(quiet / "risk.json"), hps::testing::file_text(reported / "risk.json"));
}

TEST(CliRisk, AnEventNamedTwiceIsBadInput) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  const fs::path out = folder.path() / "o";
  const auto run = hps("risk " + scenario.string() + " --method mc --event warm --event warm --out " + out.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--event: \"warm\" is named twice"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliRisk, UnknownEventIsBadInput) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  const auto run = hps("risk " + scenario.string() + " --event nope --out " + (folder.path() / "o").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("no event \"nope\" (its events: warm strong_cooling)"), std::string::npos) << run.output;
}

TEST(CliRisk, ScenarioWithoutEventsIsBadInput) {
  TestFolder folder;
  const auto run = hps("risk " + std::string(HPS_SOURCE_DIR) + "/models/cstr_paper.toml --out " +
                       (folder.path() / "o").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("defines no [[events]]"), std::string::npos) << run.output;
}

// `hps risk --shard i/K` in K folders, then `hps merge`: the risk.json of
// one process, byte for byte, for Monte Carlo (2 events of 2,100 loops: 3
// batches of 1,024 each, so that 2 shards hold 2 and 1 of them) and
// importance sampling (2,100 loops after the 36 of the surrogate); the
// shards given in any order, on other thread counts.
TEST(CliRisk, ShardsMergeToTheRiskJsonOfOneProcess) {
  TestFolder folder;
  const fs::path scenario = write_first_minute_scenario(folder.path());
  for (const std::string& options : {std::string(" --method mc --max-runs 2100"),
                                    std::string(" --event warm --method importance --max-runs 2136")}) {
    SCOPED_TRACE(options);
    const std::string base = "risk " + scenario.string() + options + " --seed 4";
    const fs::path whole = folder.path() / "whole";
    fs::remove_all(whole);
    ASSERT_EQ(hps(base + " --threads 2 --out " + whole.string()).exit_code, 0);
    for (int count : {2, 3}) {
      SCOPED_TRACE(count);
      std::string shards;
      for (int i = count - 1; i >= 0; --i) {
        const fs::path part = folder.path() / ("shard" + std::to_string(i) + "of" + std::to_string(count));
        const auto run = hps(base + " --threads " + std::to_string(1 + i % 2) + " --shard " + std::to_string(i) + "/" +
                             std::to_string(count) + " --out " + part.string());
        ASSERT_EQ(run.exit_code, 0) << run.output;
        EXPECT_TRUE(fs::exists(part / "risk_shard.hpsstate"));
        EXPECT_FALSE(fs::exists(part / "risk.json"));
        shards += " " + part.string();
      }
      const fs::path merged = folder.path() / ("merged" + std::to_string(count));
      fs::remove_all(merged);
      const auto merge = hps("merge " + merged.string() + shards);
      ASSERT_EQ(merge.exit_code, 0) << merge.output;
      EXPECT_EQ(hps::testing::file_text(merged / "risk.json"), hps::testing::file_text(whole / "risk.json"));
      EXPECT_FALSE(fs::exists(merged / "checkpoint.hpsstate"));
    }
  }
}

TEST(CliRisk, ShardsThatAreNotAllOfOneEstimateAreRefused) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  const std::string base = "risk " + scenario.string() + " --event warm --method mc --max-runs 300 --threads 1";
  const fs::path a = folder.path() / "a", b = folder.path() / "b", c = folder.path() / "c";
  ASSERT_EQ(hps(base + " --seed 1 --shard 0/2 --out " + a.string()).exit_code, 0);
  ASSERT_EQ(hps(base + " --seed 2 --shard 1/2 --out " + b.string()).exit_code, 0);
  ASSERT_EQ(hps(base + " --seed 1 --shard 0/3 --out " + c.string()).exit_code, 0);
  const auto missing = hps("merge " + (folder.path() / "m1").string() + " " + a.string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("shard 1 of 2 is missing"), std::string::npos) << missing.output;
  const auto other_seed = hps("merge " + (folder.path() / "m2").string() + " " + a.string() + " " + b.string());
  EXPECT_EQ(other_seed.exit_code, 2) << other_seed.output;
  EXPECT_NE(other_seed.output.find("risk.seed (was 1, now 2)"), std::string::npos) << other_seed.output;
  const auto other_cut = hps("merge " + (folder.path() / "m3").string() + " " + a.string() + " " + c.string());
  EXPECT_EQ(other_cut.exit_code, 2) << other_cut.output;
  EXPECT_NE(other_cut.output.find("is one of 2"), std::string::npos) << other_cut.output;
  EXPECT_FALSE(fs::exists(folder.path() / "m2"));
}

// Subset simulation's levels (and auto's choice) depend on the closed loops
// before them: --shard says so, naming the option, before creating anything.
TEST(CliRisk, ShardOfAnAdaptiveEstimateIsRefusedNamingTheOption) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  for (const std::string method : {"subset", "auto"}) {
    const fs::path out = folder.path() / method;
    const auto run = hps("risk " + scenario.string() + " --method " + method + " --shard 0/2 --out " + out.string());
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("--shard: only with --method mc or importance (" + method), std::string::npos)
        << run.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
