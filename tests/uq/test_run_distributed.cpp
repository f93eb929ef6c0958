#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hps/io/result_files.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/distribution/block_order.hpp"
#include "hps/uq/run.hpp"
#include "tests/support/shipped_scenarios.hpp"
#include "tests/support/test_folder.hpp"

// run_distributed and BlockOrder without MPI: "processes" are threads of
// this test, each running run_distributed with its own exchange over one
// shared hand-out, the way ranks share rank 0's (tools/hps_mpi/).

namespace hps::uq {
namespace {

BlockState block_of(std::int64_t first_sample, std::int64_t samples) {
  BlockState b(Method::MonteCarlo, 1, 2);
  for (std::int64_t i = first_sample; i < first_sample + samples; ++i) {
    SampleResult r;
    r.index = i;
    r.values = Eigen::MatrixXd::Constant(1, 2, std::sin(0.7 * static_cast<double>(i)) + 1e-3 * static_cast<double>(i));
    r.solves = 1 + i % 3;
    b.add(r, Eigen::Vector2d(0.0, 1.0), false);
  }
  return b;
}

TEST(BlockOrder, BlocksInAnyOrderGiveTheTreeOfBlocksInOrder) {
  constexpr std::int64_t blocks = 11;
  BlockTree in_order;
  for (std::int64_t b = 0; b < blocks; ++b) in_order.push({0, b, block_of(3 * b, 3)});
  const BlockState expected = std::move(in_order).fold();
  const std::vector<std::int64_t> arrival = {4, 0, 10, 2, 1, 3, 9, 8, 5, 7, 6};
  BlockOrder order(blocks);
  std::size_t most_held = 0;
  for (const std::int64_t b : arrival) {
    order.add(b, block_of(3 * b, 3));
    most_held = std::max(most_held, order.held());
  }
  EXPECT_TRUE(order.complete());
  EXPECT_EQ(order.samples_in(), 3 * blocks);
  EXPECT_EQ(order.held(), 0u);
  EXPECT_EQ(most_held, 4u);  // 7, 8, 9 and 10 wait for 6: only blocks that finished early are held
  const BlockState got = std::move(order).take_tree().fold();
  const StreamingMoments::Raw a = got.moments.raw(), e = expected.moments.raw();
  EXPECT_EQ(a.n, e.n);
  for (const auto& [x, y] : {std::pair{&a.mean, &e.mean}, {&a.m2, &e.m2}, {&a.m3, &e.m3}, {&a.m4, &e.m4}}) {
    EXPECT_EQ(*x, *y);  // the same bits: the tree is the same whatever the arrival order
  }
  EXPECT_EQ(got.solves, expected.solves);
}

TEST(BlockOrder, RefusesForeignAndRepeatedBlocksAndNamesAMissingOne) {
  BlockOrder order(4);
  order.add(1, block_of(3, 3));
  EXPECT_THROW(order.add(1, block_of(3, 3)), std::invalid_argument);
  EXPECT_THROW(order.add(4, block_of(12, 3)), std::invalid_argument);
  EXPECT_THROW(order.add(-1, block_of(0, 3)), std::invalid_argument);
  order.add(0, block_of(0, 3));
  EXPECT_THROW(order.add(0, block_of(0, 3)), std::invalid_argument);  // already folded
  order.add(3, block_of(9, 3));
  try {
    (void)std::move(order).take_tree();
    FAIL() << "an incomplete study was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("block 2 of 4 never arrived"), std::string::npos) << e.what();
  }
}

// Hands blocks out last first (the order least like one run's), to whoever
// asks; the process numbered 0 folds them all.
class SharedHandout {
 public:
  void start(std::int64_t blocks) {
    const std::lock_guard lock(mutex_);
    if (!order_) {
      order_.emplace(blocks);
      next_ = blocks - 1;
    }
  }
  std::int64_t next() {
    const std::lock_guard lock(mutex_);
    return next_ >= 0 ? next_-- : -1;
  }
  void done(std::int64_t block, BlockState&& state) {
    const std::lock_guard lock(mutex_);
    order_->add(block, std::move(state));
    changed_.notify_all();
  }
  std::int64_t samples() {
    const std::lock_guard lock(mutex_);
    return order_->samples_in();
  }
  BlockTree wait_for_all() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return order_->complete(); });
    return std::move(*order_).take_tree();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<BlockOrder> order_;
  std::int64_t next_ = 0;
};

class ThreadExchange : public BlockExchange {
 public:
  ThreadExchange(SharedHandout& shared, int rank) : shared_(shared), rank_(rank) {}
  void start(const StudyState& study) override { shared_.start(study.block_count); }
  std::int64_t next_block() override { return shared_.next(); }
  void block_done(std::int64_t block, BlockState&& state) override { shared_.done(block, std::move(state)); }
  std::optional<BlockTree> finish() override {
    if (rank_ != 0) return std::nullopt;
    return shared_.wait_for_all();
  }

 private:
  SharedHandout& shared_;
  int rank_;
};

std::string text_of(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RunDistributed, ProcessesSharingBlocksGiveTheFilesOfOneRun) {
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
      return text_of(folder / "moments.csv") + text_of(folder / (method == Method::Gpc ? "sobol.csv" : "mc_errors.csv"));
    };
    RunSummary one_summary;
    const Result one = run(s, o, &one_summary);
    const std::string expected = files_of(one, one_summary, "one");
    for (const int processes : {2, 3}) {
      SharedHandout shared;
      std::vector<std::optional<Result>> results(processes);
      std::vector<RunSummary> summaries(processes);
      std::vector<std::thread> threads;
      for (int p = 0; p < processes; ++p) {
        threads.emplace_back([&, p] {
          RunOptions mine = o;
          mine.threads = 1;
          ThreadExchange exchange(shared, p);
          results[p] = run_distributed(s, mine, exchange, &summaries[p]);
        });
      }
      for (std::thread& t : threads) t.join();
      ASSERT_TRUE(results[0].has_value());
      for (int p = 1; p < processes; ++p) EXPECT_FALSE(results[p].has_value());
      EXPECT_EQ(files_of(*results[0], summaries[0], std::to_string(processes)), expected)
          << method_name(method) << " on " << processes;
      EXPECT_EQ(summaries[0].solves, one_summary.solves);
      EXPECT_EQ(summaries[0].mean_sqp_iterations, one_summary.mean_sqp_iterations);
      EXPECT_EQ(summaries[0].noise_floor, one_summary.noise_floor);
    }
  }
}

TEST(RunDistributed, RefusesShardsCheckpointsAndLejaPoints) {
  const Scenario s = testing::shipped_scenario("vdp_paper.toml");
  SharedHandout shared;
  ThreadExchange exchange(shared, 0);
  RunOptions sharded = s.study;
  sharded.shard = {0, 2};
  EXPECT_THROW(run_distributed(s, sharded, exchange), InvalidSetting);
  RunOptions checkpointed = s.study;
  checkpointed.checkpoint.path = "unused.hpsstate";
  EXPECT_THROW(run_distributed(s, checkpointed, exchange), InvalidSetting);
  RunOptions leja = s.study;
  leja.method = Method::Gpc;
  leja.gpc.rule = RuleKind::Leja;
  EXPECT_THROW(run_distributed(s, leja, exchange), InvalidSetting);
}

}  // namespace
}  // namespace hps::uq
