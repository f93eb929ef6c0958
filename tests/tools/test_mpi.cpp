#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "tests/support/study_output.hpp"
#include "tests/support/test_folder.hpp"

// `mpirun -np K hps run ...` against one plain run of the same study: the
// same files byte for byte (timings and threads aside), for MC and gPC on
// both paper scenarios, with 2 and 3 ranks of one thread each; and what is
// refused with several ranks. Skipped where CMake found no MPI.

namespace {

namespace fs = std::filesystem;
using hps::testing::Command;
using hps::testing::run_command;
using hps::testing::study_files;
using hps::testing::TestFolder;

std::string scenario(const char* name) { return std::string(HPS_SOURCE_DIR) + "/models/" + name; }

Command hps(const std::string& arguments) { return run_command(std::string(HPS_BINARY) + " " + arguments + " --no-progress"); }

// mpirun as a container's root may start it: --allow-run-as-root, more
// ranks than cores (--oversubscribe), no cross-memory attach between ranks
// (vader's single-copy needs ptrace rights a container may not give), and
// no leak check (Open MPI keeps its allocations to the end of the process
// by design: an ASan build's hps would report them).
Command hps_on_ranks(int ranks, const std::string& arguments) {
  return run_command("OMPI_MCA_btl_vader_single_copy_mechanism=none ASAN_OPTIONS=detect_leaks=0 " +
                     std::string(HPS_MPIEXEC) + " --allow-run-as-root --oversubscribe -x ASAN_OPTIONS -np " +
                     std::to_string(ranks) + " " + HPS_BINARY + " " + arguments);
}

struct RankCase {
  const char* scenario;
  const char* method;
  std::string options;
  int ranks;
};

void PrintTo(const RankCase& c, std::ostream* out) { *out << c.scenario << c.options << " on " << c.ranks << " ranks"; }

std::vector<RankCase> rank_cases() {
  const std::string mc = " --method mc --samples 20 --block-samples 3";
  const std::string gpc = " --method gpc --points 3 --order 2 --block-samples 2 --surrogate-samples 300";
  std::vector<RankCase> cases;
  for (const int ranks : {2, 3}) {
    for (const char* file : {"vdp_paper.toml", "cstr_paper.toml"}) {
      cases.push_back({file, "mc", mc, ranks});
      cases.push_back({file, "gpc", gpc, ranks});
    }
  }
  return cases;
}

class MpiRanks : public ::testing::TestWithParam<RankCase> {};

TEST_P(MpiRanks, WriteTheFilesOfOneRun) {
#ifndef HPS_MPI_FOUND
  GTEST_SKIP() << "skipped: MPI not found (install libopenmpi-dev and openmpi-bin, configure again)";
#endif
  const RankCase& c = GetParam();
  const TestFolder dir;
  const std::string base = "run " + scenario(c.scenario) + c.options;
  const fs::path whole = dir / "whole", ranked = dir / "ranked";
  const Command one = hps(base + " --threads 2 --out " + whole.string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const Command many = hps_on_ranks(c.ranks, base + " --threads 1 --no-progress --out " + ranked.string());
  ASSERT_EQ(many.exit_code, 0) << many.output;
  EXPECT_NE(many.output.find("hps: " + std::to_string(c.ranks) + " MPI ranks"), std::string::npos) << many.output;
  EXPECT_EQ(study_files(ranked), study_files(whole));
  EXPECT_TRUE(fs::exists(ranked / "moments.csv"));
  EXPECT_TRUE(fs::exists(ranked / (c.method == std::string("mc") ? "mc_errors.csv" : "quantiles.csv")));
}

INSTANTIATE_TEST_SUITE_P(Studies, MpiRanks, ::testing::ValuesIn(rank_cases()),
                         [](const ::testing::TestParamInfo<RankCase>& info) {
                           const std::string name = info.param.scenario;
                           return name.substr(0, name.find('_')) + "_" + info.param.method + "_" +
                                  std::to_string(info.param.ranks) + "ranks";
                         });

// `mpirun -np K hps risk ...`: every batch of closed loops shared among the
// ranks, the risk.json of one process, byte for byte (Monte Carlo: both
// events on one set of loops); checkpoints refused.
TEST(Mpi, RiskOnRanksWritesTheRiskJsonOfOneRun) {
#ifndef HPS_MPI_FOUND
  GTEST_SKIP() << "skipped: MPI not found (install libopenmpi-dev and openmpi-bin, configure again)";
#endif
  const TestFolder dir;
  const fs::path events = dir / "cstr_events.toml";
  std::ofstream(events) << hps::testing::file_text(scenario("cstr_paper.toml"))
                        << "\n[[events]]\nname = \"warm\"\nquantity = \"T\"\nabove = 3.7\nwindow = [0.025, 3.0]\n"
                        << "\n[[events]]\nname = \"strong_cooling\"\nquantity = \"u2\"\nbelow = -60.0\n";
  const std::vector<std::pair<std::string, int>> cases = {
      {" --event warm --method subset --subset-chains plain --level-runs 100 --max-runs 400", 2},
      {" --event warm --method subset --level-runs 100 --max-runs 440", 3},
      {" --method mc --max-runs 300", 3},
      {" --event warm --method importance --max-runs 150", 2},
  };
  for (const auto& [options, ranks] : cases) {
    SCOPED_TRACE(options);
    const std::string base = "risk " + events.string() + options + " --seed 4";
    const fs::path whole = dir / "whole", ranked = dir / "ranked";
    fs::remove_all(whole);
    fs::remove_all(ranked);
    const Command one = run_command(std::string(HPS_BINARY) + " " + base + " --threads 2 --out " + whole.string());
    ASSERT_EQ(one.exit_code, 0) << one.output;
    const Command many = hps_on_ranks(ranks, base + " --threads 1 --out " + ranked.string());
    ASSERT_EQ(many.exit_code, 0) << many.output;
    EXPECT_NE(many.output.find("hps: " + std::to_string(ranks) + " MPI ranks"), std::string::npos) << many.output;
    EXPECT_EQ(hps::testing::file_text(ranked / "risk.json"), hps::testing::file_text(whole / "risk.json"));
  }
  for (const std::string& refused : {std::string(" --resume"), std::string(" --checkpoint-seconds 0")}) {
    const Command c = hps_on_ranks(2, "risk " + events.string() + " --method mc --max-runs 20" + refused +
                                          " --out " + (dir / "refused").string());
    EXPECT_NE(c.exit_code, 0) << c.output;
    EXPECT_NE(c.output.find("not with mpirun (ranks write no checkpoints"), std::string::npos) << c.output;
    EXPECT_FALSE(fs::exists(dir / "refused" / "risk.json"));
  }
}

TEST(Mpi, RanksRefuseShardsResumeLejaKinksAndOtherCommandsOnce) {
#ifndef HPS_MPI_FOUND
  GTEST_SKIP() << "skipped: MPI not found (install libopenmpi-dev and openmpi-bin, configure again)";
#endif
  const TestFolder dir;
  const fs::path out = dir / "out";
  const std::string run = "run " + scenario("vdp_paper.toml") + " --method mc --samples 8 --out " + out.string();
  const std::vector<std::pair<std::string, std::string>> refusals = {
      {run + " --shard 0/2", "--shard: not with mpirun"},
      {run + " --resume", "--resume: not with mpirun"},
      {run + " --checkpoint-seconds 1", "--checkpoint-seconds: not with mpirun"},
      {"run " + scenario("vdp_paper.toml") + " --method gpc --tolerance 0.01 --out " + out.string(),
       "runs in one process: run it without mpirun"},
      {"run " + scenario("cstr_paper.toml") + " --method gpc --kinks --out " + out.string(),
       "gPC split at kinks (--kinks) runs in one process"},
      {"run " + scenario("vdp_paper.toml") + " --method mc --samples 0 --out " + out.string(), "--samples"},
      {"check " + scenario("vdp_paper.toml"), "only `hps run` and `hps risk` spread over MPI ranks"},
  };
  for (const auto& [arguments, message] : refusals) {
    const Command c = hps_on_ranks(2, arguments);
    EXPECT_NE(c.exit_code, 0) << arguments << "\n" << c.output;
    const auto at = c.output.find(message);
    EXPECT_NE(at, std::string::npos) << arguments << "\n" << c.output;
    EXPECT_EQ(c.output.find(message, at + 1), std::string::npos) << "said twice: " << arguments << "\n" << c.output;
    EXPECT_FALSE(fs::exists(out / "moments.csv")) << arguments;
  }
}

}  // namespace
