#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/study_output.hpp"
#include "tests/support/test_folder.hpp"

extern char** environ;

// What the hps program leaves in its output folder when it is killed while
// it writes, when the disk is full, when two studies share a folder, and
// when its inputs are not what they claim: the folder holds a complete
// result of one run (byte for byte that of an uninterrupted run) or the
// previous one, is marked unfinished, or is absent; never a mixture. The
// kills and failures happen at named points of the publishing sequence
// (HPS_FAULT_POINT, engine/io/fault_point.hpp), so nothing depends on timing.

namespace {

namespace fs = std::filesystem;
using hps::testing::Command;
using hps::testing::file_text;
using hps::testing::study_files;
using hps::testing::TestFolder;

std::string scenario(const char* name) { return std::string(HPS_SOURCE_DIR) + "/models/" + name; }

// `prefix` goes before the program: environment settings, or shell
// commands ending in `exec`.
Command hps(const std::string& arguments, const std::string& prefix = "") {
  return hps::testing::run_command(prefix + " " + std::string(HPS_BINARY) + " " + arguments + " --no-progress");
}

bool killed(const Command& c) { return c.exit_code == -1 || c.exit_code == 137; }

// Every file under a folder, by its path inside it, with its bytes.
std::map<std::string, std::string> every_file(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), folder).string()] = file_text(entry.path());
  }
  return files;
}

// Nothing of a study is left beside its folder: no staging folder, no lock.
void expect_nothing_beside(const fs::path& out) {
  EXPECT_FALSE(fs::exists(out.string() + ".unfinished")) << out;
  EXPECT_FALSE(fs::exists(out.parent_path() / ("." + out.filename().string() + ".lock"))) << out;
}

const std::string kMc = " --method mc --samples 12 --block-samples 3 --threads 2";
const std::string kGpc = " --method gpc --points 3 --order 2 --threads 2";

TEST(FaultInjection, KilledWhileWritingLeavesThePreviousResultAndAMarkedStagingFolder) {
  const TestFolder dir;
  const std::string vdp = "run " + scenario("vdp_paper.toml");
  const fs::path out = dir / "out", reference = dir / "reference";
  ASSERT_EQ(hps(vdp + kMc + " --seed 7 --out " + out.string()).exit_code, 0);
  ASSERT_EQ(hps(vdp + kMc + " --seed 8 --out " + reference.string()).exit_code, 0);
  const auto previous = every_file(out);
  const auto seed_7 = study_files(out);
  for (const char* point : {"written:moments.csv", "written:mc_errors.csv", "written:summary.json", "before-publish"}) {
    SCOPED_TRACE(point);
    const Command c = hps(vdp + kMc + " --seed 8 --out " + out.string(), std::string("HPS_FAULT_POINT=kill:") + point);
    ASSERT_TRUE(killed(c)) << c.output;
    EXPECT_EQ(every_file(out), previous);  // the old run, whole: not one file of the new one
    const fs::path staging = out.string() + ".unfinished";
    EXPECT_TRUE(fs::is_directory(staging));
    EXPECT_EQ(fs::exists(staging / "UNFINISHED"), std::string(point) != "before-publish");
  }
  // The next study takes the folder over and leaves what an uninterrupted run leaves.
  const Command again = hps(vdp + kMc + " --seed 8 --out " + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(study_files(out), study_files(reference));
  expect_nothing_beside(out);
  // Killed after the swap, before the old folder is removed: the new result is in place.
  const Command swapped = hps(vdp + kMc + " --seed 7 --out " + out.string(), "HPS_FAULT_POINT=kill:published");
  ASSERT_TRUE(killed(swapped)) << swapped.output;
  EXPECT_EQ(study_files(out), seed_7);
}

TEST(FaultInjection, ARerunReplacesEveryFileOfThePreviousRun) {
  const TestFolder dir;
  const std::string vdp = "run " + scenario("vdp_paper.toml");
  const fs::path out = dir / "out", reference = dir / "reference";
  ASSERT_EQ(hps(vdp + kGpc + " --surrogate-samples 200 --out " + out.string()).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "quantiles.csv"));
  // Killed in the surrogate phase: the previous folder stays as it was.
  const auto previous = every_file(out);
  const Command k = hps(vdp + " --method gpc --points 4 --order 3 --threads 2 --surrogate-samples 300 --out " +
                            out.string(),
                        "HPS_FAULT_POINT=kill:written:risk.csv");
  ASSERT_TRUE(killed(k)) << k.output;
  EXPECT_EQ(every_file(out), previous);
  // Without a surrogate: no quantiles, risk or sizing of the old run remain.
  ASSERT_EQ(hps(vdp + kGpc + " --surrogate-samples 0 --out " + out.string()).exit_code, 0);
  ASSERT_EQ(hps(vdp + kGpc + " --surrogate-samples 0 --out " + reference.string()).exit_code, 0);
  for (const char* gone : {"quantiles.csv", "risk.csv", "sizing.csv"}) EXPECT_FALSE(fs::exists(out / gone)) << gone;
  EXPECT_EQ(study_files(out), study_files(reference));
  // A Monte Carlo run after a gPC one: no sobol.csv or nodes.csv left.
  ASSERT_EQ(hps(vdp + kMc + " --out " + out.string()).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / "sobol.csv"));
  EXPECT_FALSE(fs::exists(out / "nodes.csv"));
  expect_nothing_beside(out);
}

// simulate, converge, compare and merge publish the same way as run.
TEST(FaultInjection, EveryCommandPublishesItsFolderWholeOrNotAtAll) {
  const TestFolder dir;
  const std::string vdp = scenario("vdp_paper.toml");
  const std::string shard = (dir / "shard").string();
  ASSERT_EQ(hps("run " + vdp + " --method mc --samples 4 --shard 0/1 --out " + shard).exit_code, 0);
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"simulate " + vdp, "simulate.json"},
      {"converge " + vdp + " --orders 1 --mc-samples 4 --no-progress", "converge.json"},
      {"compare " + vdp + " --points 2 --order 1 --mc-samples 4 --no-progress", "compare.json"},
  };
  for (const auto& [command, last_file] : commands) {
    SCOPED_TRACE(command);
    const fs::path out = dir / "out";
    fs::remove_all(out);
    for (const std::string& point : {"written:" + last_file, std::string("before-publish")}) {
      const Command c = hps::testing::run_command("HPS_FAULT_POINT=kill:" + point + " " + HPS_BINARY + " " + command +
                                                  " --out " + out.string());
      ASSERT_TRUE(killed(c)) << point << "\n" << c.output;
      EXPECT_FALSE(fs::exists(out)) << point;
      EXPECT_TRUE(fs::exists(out.string() + ".unfinished")) << point;
    }
    const Command c = hps::testing::run_command(std::string(HPS_BINARY) + " " + command + " --out " + out.string());
    ASSERT_EQ(c.exit_code, 0) << c.output;
    EXPECT_TRUE(fs::exists(out / last_file));
    expect_nothing_beside(out);
  }
  const fs::path merged = dir / "merged";
  const Command m = hps::testing::run_command("HPS_FAULT_POINT=kill:written:summary.json " + std::string(HPS_BINARY) +
                                              " merge " + merged.string() + " " + shard);
  ASSERT_TRUE(killed(m)) << m.output;
  EXPECT_FALSE(fs::exists(merged));
  ASSERT_EQ(hps::testing::run_command(std::string(HPS_BINARY) + " merge " + merged.string() + " " + shard).exit_code, 0);
  EXPECT_TRUE(fs::exists(merged / "summary.json"));
  expect_nothing_beside(merged);
}

TEST(FaultInjection, AFullDiskFailsNamingTheFileAndLeavesNothingHalfWritten) {
  const TestFolder dir;
  const std::string vdp = "run " + scenario("vdp_paper.toml");
  const fs::path out = dir / "out";
  ASSERT_EQ(hps(vdp + kMc + " --seed 7 --out " + out.string()).exit_code, 0);
  const auto previous = every_file(out);
  // A file size limit of 64 KiB (ulimit counts 512-byte blocks in dash):
  // the trajectories of --dump-samples do not fit. SIGXFSZ ignored, so the
  // write fails with EFBIG as on a full disk instead of ending the process.
  const Command full = hps(vdp + kMc + " --seed 8 --dump-samples --checkpoint-seconds 1000 --out " + out.string(),
                           "trap '' XFSZ; ulimit -f 128; exec");
  EXPECT_EQ(full.exit_code, 3) << full.output;
  EXPECT_NE(full.output.find("samples.csv failed: File too large"), std::string::npos) << full.output;
  EXPECT_EQ(every_file(out), previous);
  expect_nothing_beside(out);
}

TEST(FaultInjection, AWriteErrorKeepsTheCheckpointAndTheStudyResumes) {
  const TestFolder dir;
  const std::string vdp = "run " + scenario("vdp_paper.toml");
  const fs::path out = dir / "out", reference = dir / "reference";
  ASSERT_EQ(hps(vdp + kMc + " --out " + reference.string()).exit_code, 0);
  const std::string run = vdp + kMc + " --checkpoint-seconds 0 --out " + out.string();
  for (const char* point : {"written:moments.csv", "before-publish"}) {
    SCOPED_TRACE(point);
    // The second time the checkpoint is there: a run continues it.
    const bool resume = fs::exists(out / "checkpoint.hpsstate");
    const Command c = hps(run + (resume ? " --resume" : ""), std::string("HPS_FAULT_POINT=fail:") + point);
    EXPECT_EQ(c.exit_code, 3) << c.output;
    EXPECT_NE(c.output.find("injected write failure"), std::string::npos) << c.output;
    EXPECT_TRUE(fs::exists(out / "checkpoint.hpsstate"));
    EXPECT_FALSE(fs::exists(out / "moments.csv"));
    expect_nothing_beside(out);
  }
  const Command resumed = hps(run + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_FALSE(fs::exists(out / "checkpoint.hpsstate"));
  EXPECT_EQ(study_files(out), study_files(reference));
  // The report counts every part of the resumed study.
  EXPECT_NE(resumed.output.find("all 2 parts"), std::string::npos) << resumed.output;
}

// A study started with posix_spawn, so that the test can wait for it to stop
// (WUNTRACED) and continue it.
pid_t spawn_hps(const std::vector<std::string>& arguments, const std::string& fault) {
  std::vector<std::string> args{HPS_BINARY};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_text{"HPS_FAULT_POINT=" + fault};
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::string(*e).rfind("HPS_FAULT_POINT=", 0) != 0) env_text.push_back(*e);
  }
  std::vector<char*> env;
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, HPS_BINARY, &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : -1;
}

TEST(FaultInjection, ASecondStudyIntoTheSameFolderIsRefusedAtOnce) {
  const TestFolder dir;
  const fs::path out = dir / "out", reference = dir / "reference";
  const std::string vdp = scenario("vdp_paper.toml");
  ASSERT_EQ(hps("run " + vdp + kMc + " --out " + reference.string()).exit_code, 0);
  // The first study stops with every file written, holding the folder.
  const pid_t first = spawn_hps({"run", vdp, "--method", "mc", "--samples", "12", "--block-samples", "3", "--threads",
                                 "2", "--no-progress", "--out", out.string()},
                                "stop:before-publish");
  ASSERT_GT(first, 0);
  int status = 0;
  ASSERT_EQ(waitpid(first, &status, WUNTRACED), first);
  ASSERT_TRUE(WIFSTOPPED(status));
  for (const std::string& command : {"run " + vdp + kMc + " --seed 3", "simulate " + vdp, "converge " + vdp +
                                     " --orders 1 --mc-samples 4", "compare " + vdp + " --mc-samples 4"}) {
    SCOPED_TRACE(command);
    const Command second = hps::testing::run_command(std::string(HPS_BINARY) + " " + command + " --out " + out.string());
    EXPECT_EQ(second.exit_code, 2) << second.output;
    EXPECT_NE(second.output.find("is in use by another hps study"), std::string::npos) << second.output;
    EXPECT_FALSE(fs::exists(out / "summary.json"));  // the first one's result is not there yet
  }
  ASSERT_EQ(kill(first, SIGCONT), 0);
  ASSERT_EQ(waitpid(first, &status, 0), first);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(study_files(out), study_files(reference));
  expect_nothing_beside(out);
  // A lock held by another process (here the test) refuses as well.
  const fs::path lock = dir / ".out.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  const Command refused = hps("run " + vdp + kMc + " --out " + out.string());
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_EQ(study_files(out), study_files(reference));
  ::close(fd);
  // A lock file left by a killed study holds no lock.
  EXPECT_EQ(hps("run " + vdp + kMc + " --out " + out.string()).exit_code, 0);
}

TEST(FaultInjection, InputsThatAreNotRegularFilesAreRefusedUnread) {
  const TestFolder dir;
  const fs::path link = dir / "zero.toml", fifo = dir / "pipe.toml";
  fs::create_symlink("/dev/zero", link);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  for (const std::string& input : {std::string("/dev/zero"), std::string("/dev/urandom"), link.string(), fifo.string(),
                                   dir.path().string()}) {
    SCOPED_TRACE(input);
    for (const char* command : {"run", "check"}) {
      const fs::path out = dir / "out";
      const Command c = std::string(command) == "run"
                            ? hps("run " + input + " --out " + out.string())
                            : hps::testing::run_command(std::string(HPS_BINARY) + " check " + input);
      EXPECT_EQ(c.exit_code, 2) << c.output;
      EXPECT_NE(c.output.find(input + ": the scenario file is"), std::string::npos) << c.output;
      EXPECT_FALSE(fs::exists(out));
    }
  }
  // A checkpoint that is a link to /dev/zero.
  const fs::path out = dir / "resume";
  fs::create_directory(out);
  fs::create_symlink("/dev/zero", out / "checkpoint.hpsstate");
  const Command c = hps("run " + scenario("vdp_paper.toml") + kMc + " --resume --out " + out.string());
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("checkpoint.hpsstate: is not a regular file"), std::string::npos) << c.output;
  // A shard given to merge that is a link to /dev/zero.
  const fs::path shard = dir / "shard";
  fs::create_directory(shard);
  fs::create_symlink("/dev/zero", shard / "shard.hpsstate");
  const Command m = hps::testing::run_command(std::string(HPS_BINARY) + " merge " + (dir / "merged").string() + " " + shard.string());
  EXPECT_EQ(m.exit_code, 2) << m.output;
  EXPECT_NE(m.output.find("shard.hpsstate: is not a regular file"), std::string::npos) << m.output;
  EXPECT_FALSE(fs::exists(dir / "merged"));
}

TEST(FaultInjection, RequestsBeyondMemoryOrPrecisionAreRefusedBeforeAnythingRuns) {
  const TestFolder dir;
  const std::string vdp = "run " + scenario("vdp_paper.toml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {vdp + " --method mc --samples 9223372036854775807", "--samples (study.mc.samples): expected at most 10^12 samples"},
      {vdp + " --method mc --sampling lhs --samples 300000000", "--samples (study.mc.samples): a Latin hypercube design of "
                                                               "300000000 samples needs 4.47 GiB of memory"},
      {vdp + " --method mc --samples 100000000 --dump-samples", "keep_samples: keeping every trajectory"},
      {vdp + " --method gpc --surrogate-samples 20000000", "--surrogate-samples: sampling the surrogate 20000000 "
                                                          "times needs"},
      {vdp + " --method gpc --surrogate-samples 1000000000000", "--surrogate-samples"},
      {vdp + " --method gpc --points 1000 1000", "--points (study.gpc.points): expected at most 100 Gauss points"},
      {vdp + " --checkpoint-seconds nan", "--checkpoint-seconds (checkpoint.seconds): expected a non-negative interval"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].first);
    const fs::path out = dir / ("out_" + std::to_string(i));
    const Command c = hps(cases[i].first + " --out " + out.string());
    EXPECT_EQ(c.exit_code, 2) << c.output;
    EXPECT_NE(c.output.find(cases[i].second), std::string::npos) << c.output;
    EXPECT_FALSE(fs::exists(out));
    expect_nothing_beside(out);
  }
}

TEST(FaultInjection, AScenarioPathThatIsNotUtf8StillGivesValidJson) {
  const TestFolder dir;
  const fs::path copy = dir / "vdp\xff.toml";
  fs::copy_file(scenario("vdp_paper.toml"), copy);
  const fs::path out = dir / "out";
  const Command c = hps("run '" + copy.string() + "'" + kMc + " --out " + out.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const nlohmann::json summary = nlohmann::json::parse(file_text(out / "summary.json"));
  EXPECT_EQ(summary["samples"].get<int>(), 12);
}

// Not a fault, but a report that must not mislead: the threads oneTBB ran
// on, not the threads asked for.
TEST(FaultInjection, TheReportGivesTheThreadsOneTbbUsed) {
  const TestFolder dir;
  const fs::path out = dir / "out";
  const Command c = hps("run " + scenario("vdp_paper.toml") + " --method mc --samples 4 --threads 10000 --out " +
                        out.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;
  const nlohmann::json summary = nlohmann::json::parse(file_text(out / "summary.json"));
  EXPECT_GE(summary["threads"].get<int>(), 1);
  EXPECT_LE(summary["threads"].get<unsigned>(), std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(summary["run_options"]["threads"].get<int>(), 10000);
}

TEST(FaultInjection, AFolderHpsDidNotWriteIsNeverReplaced) {
  const TestFolder dir;
  const fs::path mine = dir / "mine";
  fs::create_directory(mine);
  std::ofstream(mine / "notes.txt") << "mine\n";
  const Command c = hps("run " + scenario("vdp_paper.toml") + kMc + " --out " + mine.string());
  EXPECT_EQ(c.exit_code, 2) << c.output;
  EXPECT_NE(c.output.find("holds files hps did not write"), std::string::npos) << c.output;
  EXPECT_EQ(file_text(mine / "notes.txt"), "mine\n");
  expect_nothing_beside(mine);
  std::ofstream(dir / "file") << "x";
  EXPECT_EQ(hps("run " + scenario("vdp_paper.toml") + kMc + " --out " + (dir / "file").string()).exit_code, 2);
}

TEST(FaultInjection, AWrongClosedFormSteadyInputIsAnErrorNamingTheKey) {
  const TestFolder dir;
  std::string text = file_text(scenario("cstr_equations.toml"));
  const std::string from = "u1 = \"-(F / V * (CA0s - CA) - rate) / (F / V)\"";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "u1 = \"-(F / V * (CA0s - CA) - rate) / (F / V) + 0.5\"");
  const fs::path wrong = dir / "wrong.toml";
  std::ofstream(wrong) << text;
  const Command check = hps::testing::run_command(std::string(HPS_BINARY) + " check " + wrong.string());
  EXPECT_EQ(check.exit_code, 2) << check.output;
  EXPECT_EQ(check.output.find("valid"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find(wrong.string() + ": at the nominal parameters: model.steady_input: the steady input"),
            std::string::npos)
      << check.output;
  const fs::path out = dir / "out";
  const Command run = hps("run " + wrong.string() + kMc + " --out " + out.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("model.steady_input"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(out));
  // A steady input that holds but lies outside the input bounds.
  std::string bounded = file_text(scenario("cstr_equations.toml"));
  const std::string lower = "input_lower = [-1.0, -92.0]";
  const auto where = bounded.find(lower);
  ASSERT_NE(where, std::string::npos);
  bounded.replace(where, lower.size(), "input_lower = [0.5, -92.0]");
  const fs::path outside = dir / "outside.toml";
  std::ofstream(outside) << bounded;
  const Command out_of_bounds = hps::testing::run_command(std::string(HPS_BINARY) + " check " + outside.string());
  EXPECT_EQ(out_of_bounds.exit_code, 2) << out_of_bounds.output;
  EXPECT_EQ(out_of_bounds.output.find("valid"), std::string::npos) << out_of_bounds.output;
  EXPECT_NE(out_of_bounds.output.find(outside.string() + ": at the nominal parameters: model.steady_input: the steady "
                                      "input of u1 is"),
            std::string::npos)
      << out_of_bounds.output;
  // The shipped closed form holds.
  EXPECT_EQ(hps::testing::run_command(std::string(HPS_BINARY) + " check " + scenario("cstr_equations.toml")).exit_code, 0);
}

}  // namespace
