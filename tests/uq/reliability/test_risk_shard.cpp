#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "hps/uq/reliability/importance_sampling.hpp"
#include "hps/uq/reliability/monte_carlo_risk.hpp"
#include "hps/uq/reliability/risk_journal.hpp"
#include "hps/uq/reliability/risk_shard.hpp"

// An estimate cut into K shards, each running only its batches, and merged
// by interleaving their journals and replaying them has the bits of the
// estimate run whole; every closed loop runs exactly once over the shards
// and none at the merge.

namespace {

namespace rel = hps::uq::reliability;

// A plane at P = 1e-2 whose evaluations are counted.
struct CountedPlane {
  std::int64_t evaluated = 0;
  rel::FunctionLimitState g{2, [this](const Eigen::Ref<const Eigen::VectorXd>& z) {
                              ++evaluated;
                              return z(0) + z(1) - 2.3263478740408408 * std::sqrt(2.0);
                            }};
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Estimate>
void expect_shards_merge_to_the_whole(Estimate estimate, int shards, std::int64_t loops) {
  SCOPED_TRACE(shards);
  CountedPlane whole_plane;
  const rel::RiskEstimate whole = estimate(whole_plane.g);
  ASSERT_EQ(whole_plane.evaluated, loops);
  std::vector<rel::RiskJournal> own(static_cast<std::size_t>(shards));
  std::int64_t evaluated = 0;
  for (int i = 0; i < shards; ++i) {
    CountedPlane plane;
    rel::ShardLimitState g(plane.g, rel::RiskShard{i, shards}, own[static_cast<std::size_t>(i)]);
    estimate(g);
    EXPECT_EQ(plane.evaluated, own[static_cast<std::size_t>(i)].runs());
    evaluated += plane.evaluated;
  }
  EXPECT_EQ(evaluated, loops);  // every loop once
  std::vector<const rel::RiskJournal*> parts;
  for (const rel::RiskJournal& j : own) parts.push_back(&j);
  rel::RiskJournal merged = rel::interleave_shard_journals(parts);
  CountedPlane replay_plane;
  rel::JournaledLimitState replay(replay_plane.g, merged, nullptr);
  const rel::RiskEstimate e = estimate(replay);
  EXPECT_EQ(replay_plane.evaluated, 0);
  EXPECT_GT(whole.hits, 0);
  EXPECT_EQ(e.hits, whole.hits);
  EXPECT_EQ(e.runs, whole.runs);
  EXPECT_TRUE(same_bits(e.probability, whole.probability)) << e.probability << " " << whole.probability;
  EXPECT_TRUE(same_bits(e.lower, whole.lower));
  EXPECT_TRUE(same_bits(e.upper, whole.upper));
  EXPECT_TRUE(same_bits(e.cov, whole.cov));
  ASSERT_EQ(e.hit_samples.size(), whole.hit_samples.size());
  for (std::size_t i = 0; i < e.hit_samples.size(); ++i) {
    EXPECT_TRUE(same_bits(e.hit_samples[i].margin, whole.hit_samples[i].margin));
  }
}

TEST(RiskShard, MonteCarloShardsMergeToTheBitsOfTheWhole) {
  const auto mc = [](rel::LimitState& g) {
    rel::MonteCarloRiskOptions o;
    o.runs = 2300;
    o.batch = 500;  // 5 batches
    o.seed = 9;
    return rel::estimate_monte_carlo(g, o);
  };
  for (int shards : {1, 2, 3, 5, 7}) expect_shards_merge_to_the_whole(mc, shards, 2300);
}

TEST(RiskShard, ImportanceSamplingShardsMergeToTheBitsOfTheWhole) {
  const rel::BiasingDensity h(Eigen::Vector2d(1.6, 1.6), Eigen::Matrix2d::Identity());
  const auto importance = [&h](rel::LimitState& g) {
    rel::ImportanceOptions o;
    o.runs = 1900;
    o.batch = 400;
    o.seed = 4;
    return rel::estimate_importance(g, h, o);
  };
  for (int shards : {2, 4}) expect_shards_merge_to_the_whole(importance, shards, 1900);
}

TEST(RiskShard, InterleavesBatchByBatchAndRefusesAnotherCut) {
  const auto journal = [](std::vector<double> marks) {
    rel::RiskJournal j;
    for (double m : marks) j.batches.push_back({Eigen::MatrixXd::Constant(1, 1, m), {}});
    return j;
  };
  const rel::RiskJournal a = journal({0, 2, 4}), b = journal({1, 3});
  const rel::RiskJournal whole = rel::interleave_shard_journals({&a, &b});
  ASSERT_EQ(whole.batches.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(whole.batches[static_cast<std::size_t>(k)].z(0, 0), k);
  const rel::RiskJournal short_b = journal({1});  // 4 batches cut 2 ways are 2 and 2
  EXPECT_THROW(rel::interleave_shard_journals({&a, &short_b}), std::invalid_argument);
  EXPECT_THROW(rel::interleave_shard_journals({&b, &a}), std::invalid_argument);  // in the wrong order
}

}  // namespace
