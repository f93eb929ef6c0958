#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <filesystem>

#include "hps/uq/run.hpp"
#include "tests/support/shipped_scenarios.hpp"
#include "tests/support/test_folder.hpp"

// RunObserver::stop_requested: a study asked to stop ends with StudyStopped
// and a checkpoint of the blocks it finished, which a resume continues to
// the bits of a study that never stopped.

namespace hps::uq {
namespace {

// Asks to stop once `after` samples are reduced.
class StopAfter : public RunObserver {
 public:
  explicit StopAfter(std::int64_t after) : after_(after) {}
  void on_sample(const RunProgress& p) override { done_.store(p.done); }
  bool stop_requested() override { return done_.load() >= after_; }

 private:
  std::int64_t after_;
  std::atomic<std::int64_t> done_{0};
};

RunOptions small_monte_carlo(const Scenario& s) {
  RunOptions o = s.study;
  o.method = Method::MonteCarlo;
  o.mc.samples = 96;
  o.threads = 2;
  return o;
}

TEST(RunStop, AStoppedStudyResumesToTheBitsOfAnUninterruptedOne) {
  const Scenario s = testing::shipped_scenario("cstr_paper.toml");
  const Result whole = run(s, small_monte_carlo(s));

  const testing::TestFolder folder;
  RunOptions o = small_monte_carlo(s);
  o.checkpoint = {(folder / "checkpoint.hpsstate").string(), 0.0, false};
  StopAfter stop(20);
  o.observer = &stop;
  EXPECT_THROW(run(s, o), StudyStopped);
  ASSERT_TRUE(std::filesystem::exists(o.checkpoint.path));
  const StudyState saved = read_state_file(o.checkpoint.path);
  EXPECT_GE(saved.tree.next_block(), 1);                  // at least the blocks done before the stop
  EXPECT_LT(saved.tree.next_block(), saved.end_block);    // and not the whole study

  o.observer = nullptr;
  o.checkpoint.resume = true;
  const Result resumed = run(s, o);
  ASSERT_EQ(resumed.mean.size(), whole.mean.size());
  EXPECT_EQ(0, std::memcmp(resumed.mean.data(), whole.mean.data(), sizeof(double) * whole.mean.size()));
  EXPECT_EQ(0, std::memcmp(resumed.variance.data(), whole.variance.data(), sizeof(double) * whole.variance.size()));
}

TEST(RunStop, WithoutACheckpointTheStopStillThrows) {
  const Scenario s = testing::shipped_scenario("cstr_paper.toml");
  RunOptions o = small_monte_carlo(s);
  StopAfter stop(0);
  o.observer = &stop;
  EXPECT_THROW(run(s, o), StudyStopped);
}

}  // namespace
}  // namespace hps::uq
