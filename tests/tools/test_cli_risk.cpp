#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
// run, byte for byte, for Monte Carlo (a checkpoint per batch of 1024 loops:
// 1024 + 76 per event, so the second kill falls in the second event) and
// subset simulation (one per step of the chains, the kills in its levels).
TEST(CliRisk, KilledAndResumedEstimatesEndByteIdentical) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  for (const std::string& options : {std::string(" --method mc --max-runs 1100"),
                                    std::string(" --method subset --level-runs 100 --max-runs 400")}) {
    SCOPED_TRACE(options);
    const fs::path whole = folder.path() / "whole", resumed = folder.path() / "resumed";
    fs::remove_all(whole);
    fs::remove_all(resumed);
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

TEST(CliRisk, BadOptionsAreRefusedBeforeAnythingIsCreated) {
  TestFolder folder;
  const fs::path scenario = write_scenario(folder.path());
  const fs::path out = folder.path() / "o";
  const auto run = hps("risk " + scenario.string() + " --method subset --level-runs 105 --out " + out.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("risk.samples_per_level"), std::string::npos) << run.output;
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

}  // namespace
