#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <boost/crc.hpp>

#include "hps/uq/reduce/block_tree.hpp"
#include "hps/uq/distribution/study_state.hpp"
#include "tests/support/test_folder.hpp"

// The block reduction (engine/uq/block_state, block_tree, study_state): the
// pairwise moment update against two-pass formulas, the merge tree giving
// the same bits however the blocks are split between processes, and the
// state file refusing every damaged or foreign input.

namespace hps::uq {
namespace {

constexpr int kQuantities = 2, kInstants = 3;

// Block b of a synthetic study: samples of a skewed distribution with an
// offset (which a naive sum of squares would ruin); every 7th sample failed.
BlockState synthetic_block(std::int64_t b, std::int64_t block_samples, std::vector<double>* all = nullptr) {
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(kInstants, 0.0, 1.0);
  BlockState state(Method::MonteCarlo, kQuantities, kInstants);
  for (std::int64_t i = b * block_samples; i < (b + 1) * block_samples; ++i) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(i) + 11);
    std::gamma_distribution<double> gamma(2.0, 1.5);
    SampleResult r;
    r.index = i;
    r.theta = Eigen::VectorXd::Constant(1, static_cast<double>(i));
    r.values = Eigen::MatrixXd::Constant(kQuantities, kInstants, 0.0);
    for (int q = 0; q < kQuantities; ++q)
      for (int k = 0; k < kInstants; ++k) r.values(q, k) = 1e3 * (q + 1) + gamma(rng) * (k + 1);
    r.failed = i % 7 == 3;
    r.failed_step = r.failed ? 1 : -1;
    r.failure = "synthetic";
    r.solves = 10;
    r.total_iterations = static_cast<int>(i % 5);
    r.max_iterations = static_cast<int>(i % 13);
    r.seconds = 0.001;
    if (i < 3) r.probe_difference = Eigen::VectorXd::Constant(kQuantities, 1e-9 * static_cast<double>(i + 1));
    if (all && !r.failed) all->push_back(r.values(0, 0));
    state.add(r, times, false);
  }
  return state;
}

BlockTree tree_of(std::int64_t first, std::int64_t end, std::int64_t block_samples) {
  BlockTree tree(first);
  for (std::int64_t b = first; b < end; ++b) tree.push({0, b, synthetic_block(b, block_samples)});
  return tree;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

void expect_same_bits(const BlockState& a, const BlockState& b) {
  const StreamingMoments::Raw x = a.moments.raw(), y = b.moments.raw();
  EXPECT_EQ(x.n, y.n);
  EXPECT_TRUE(same_bits(x.mean, y.mean));
  EXPECT_TRUE(same_bits(x.m2, y.m2));
  EXPECT_TRUE(same_bits(x.m3, y.m3));
  EXPECT_TRUE(same_bits(x.m4, y.m4));
  EXPECT_TRUE(same_bits(x.min, y.min));
  EXPECT_TRUE(same_bits(x.max, y.max));
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.failed, b.failed);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.max_iterations, b.max_iterations);
  EXPECT_EQ(a.probes, b.probes);
  EXPECT_TRUE(same_bits(a.probe_difference, b.probe_difference));
  ASSERT_EQ(a.failures.size(), b.failures.size());
  for (std::size_t i = 0; i < a.failures.size(); ++i) EXPECT_EQ(a.failures[i].index, b.failures[i].index);
}

TEST(BlockReduction, MergedMomentsMatchTwoPassFormulas) {
  std::vector<double> xs;
  BlockTree tree;
  for (std::int64_t b = 0; b < 37; ++b) tree.push({0, b, synthetic_block(b, 13, &xs)});
  const BlockState root = std::move(tree).fold();
  const double n = static_cast<double>(xs.size());
  double mean = 0;
  for (double x : xs) mean += x;
  mean /= n;
  double c2 = 0, c3 = 0, c4 = 0;
  for (double x : xs) {
    const double d = x - mean;
    c2 += d * d;
    c3 += d * d * d;
    c4 += d * d * d * d;
  }
  c2 /= n;
  c3 /= n;
  c4 /= n;
  ASSERT_EQ(root.moments.count(), static_cast<std::int64_t>(xs.size()));
  EXPECT_NEAR(root.moments.mean()(0, 0), mean, 1e-10);
  EXPECT_NEAR(root.moments.variance()(0, 0), c2, 1e-10 * c2);
  EXPECT_NEAR(root.moments.skewness()(0, 0), c3 / std::pow(c2, 1.5), 1e-9);
  EXPECT_NEAR(root.moments.kurtosis()(0, 0), c4 / (c2 * c2), 1e-9);
  EXPECT_EQ(root.samples, 37 * 13);
  EXPECT_EQ(root.failed, static_cast<std::int64_t>(root.failures.size()));
  for (std::size_t i = 1; i < root.failures.size(); ++i) EXPECT_LT(root.failures[i - 1].index, root.failures[i].index);
  EXPECT_EQ(root.probes, 3);
  EXPECT_DOUBLE_EQ(root.probe_difference(0), 3e-9);
}

TEST(BlockReduction, MergeWithAnEmptySideChangesNothing) {
  StreamingMoments a(1, 1), empty(1, 1);
  for (double x : {1.0, 2.0, 4.0}) a.add(Eigen::MatrixXd::Constant(1, 1, x));
  StreamingMoments b = a;
  b.merge(empty);
  EXPECT_TRUE(same_bits(b.raw().m4, a.raw().m4));
  empty.merge(a);
  EXPECT_TRUE(same_bits(empty.raw().m3, a.raw().m3));
  EXPECT_EQ(empty.count(), 3);
}

// Every split of the blocks into consecutive shares, each reduced by a tree
// of its own and pushed into one, gives the bits of the single tree.
TEST(BlockReduction, AnySplitIntoSharesGivesTheSameBits) {
  for (const std::int64_t blocks : {std::int64_t{1}, std::int64_t{2}, std::int64_t{5}, std::int64_t{11}, std::int64_t{16}}) {
    const BlockState whole = std::move(tree_of(0, blocks, 3)).fold();
    for (std::int64_t cut1 = 0; cut1 <= blocks; ++cut1) {
      for (std::int64_t cut2 = cut1; cut2 <= blocks; ++cut2) {
        BlockTree merged;
        for (auto [first, end] : {std::pair{std::int64_t{0}, cut1}, std::pair{cut1, cut2}, std::pair{cut2, blocks}}) {
          for (BlockNode& node : std::move(tree_of(first, end, 3)).take_nodes()) merged.push(std::move(node));
        }
        SCOPED_TRACE(std::to_string(blocks) + " blocks cut at " + std::to_string(cut1) + ", " + std::to_string(cut2));
        expect_same_bits(std::move(merged).fold(), whole);
      }
    }
  }
}

TEST(BlockReduction, TheTreeRefusesANodeThatDoesNotContinueIt) {
  BlockTree tree;
  tree.push({0, 0, synthetic_block(0, 2)});
  EXPECT_THROW(tree.push({0, 2, synthetic_block(2, 2)}), std::invalid_argument);  // a gap
  EXPECT_THROW(tree.push({1, 1, synthetic_block(1, 2)}), std::invalid_argument);  // not aligned
  EXPECT_NO_THROW(tree.push({0, 1, synthetic_block(1, 2)}));
  ASSERT_EQ(tree.nodes().size(), 1u);
  EXPECT_EQ(tree.nodes()[0].level, 1);
}

TEST(BlockReduction, ShardsShareTheBlocksExactlyOnce) {
  for (const std::int64_t blocks : {std::int64_t{0}, std::int64_t{1}, std::int64_t{7}, std::int64_t{100},
                                     std::int64_t{4'000'000'000'000'000'000}}) {
    for (const int count : {1, 2, 3, 64}) {
      std::int64_t covered = 0;
      for (int i = 0; i < count; ++i) {
        const auto [first, end] = shard_blocks(blocks, i, count);
        EXPECT_EQ(first, covered);
        EXPECT_GE(end, first);
        EXPECT_LE(end - first, blocks / count + 1);
        covered = end;
      }
      EXPECT_EQ(covered, blocks);
    }
  }
  EXPECT_EQ(block_count(33, 16), 3);
  EXPECT_EQ(block_count(32, 16), 2);
}

StudyState synthetic_state(std::int64_t first, std::int64_t end, std::int64_t blocks = 9) {
  StudyState s;
  s.options.method = Method::MonteCarlo;
  s.options.block_samples = 3;
  s.options.mc.samples = 3 * blocks;
  s.identity = study_identity(s.options);
  s.context = {{"scenario_file", "/somewhere/vdp.toml"}};
  s.quantities = kQuantities;
  s.instants = kInstants;
  s.total_samples = 3 * blocks;
  s.block_count = blocks;
  s.first_block = first;
  s.end_block = end;
  s.tree = tree_of(first, end, 3);
  return s;
}

TEST(StudyStateFile, RoundTripsExactly) {
  const StudyState s = synthetic_state(2, 7);
  const std::string bytes = encode_state(s);
  const StudyState back = decode_state(bytes, "state");
  EXPECT_EQ(encode_state(back), bytes);
  EXPECT_EQ(back.identity, s.identity);
  EXPECT_EQ(back.context, s.context);
  EXPECT_EQ(back.tree.next_block(), 7);
  const testing::TestFolder folder;
  const std::string path = (folder / "state.hpsstate").string();
  write_state_file(path, s);
  EXPECT_EQ(encode_state(read_state_file(path)), bytes);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(StudyStateFile, EveryTruncationAndEveryFlippedByteIsRefused) {
  const std::string bytes = encode_state(synthetic_state(0, 4));
  for (std::size_t size = 0; size < bytes.size(); size += 1 + size / 50) {
    EXPECT_THROW(decode_state(bytes.substr(0, size), "cut"), StateFileError) << size;
  }
  for (std::size_t at = 0; at < bytes.size(); at += 7) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    EXPECT_THROW(decode_state(damaged, "flipped"), StateFileError) << at;
  }
  try {
    decode_state(bytes.substr(0, bytes.size() - 9), "cut.hpsstate");
    FAIL();
  } catch (const StateFileError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.hpsstate: truncated"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_state_file("/nonexistent/folder/checkpoint.hpsstate"), StateFileError);
}

// A well-formed file (right checksum) whose lengths lie is refused before
// anything of that length is allocated.
TEST(StudyStateFile, LyingLengthsBehindAValidChecksumAreRefused) {
  const auto wrap = [](const std::string& payload) {
    BinaryWriter w;
    w.u32(kStateFormatVersion);
    w.u64(payload.size());
    boost::crc_32_type crc;
    crc.process_bytes(payload.data(), payload.size());
    BinaryWriter tail;
    tail.u32(crc.checksum());
    return std::string("HPSSTATE") + w.bytes() + payload + tail.bytes();
  };
  BinaryWriter huge_identity;
  huge_identity.u64(std::uint64_t{1} << 60);  // 2^60 identity entries
  try {
    decode_state(wrap(huge_identity.bytes()), "lying");
    FAIL();
  } catch (const StateFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad length"), std::string::npos) << e.what();
  }
  // A valid state whose node count is raised: the checksum is recomputed.
  const std::string good = encode_state(synthetic_state(0, 1, 1));
  const std::string payload = good.substr(20, good.size() - 24);
  EXPECT_NO_THROW(decode_state(wrap(payload), "rewrapped"));
  EXPECT_THROW(decode_state(wrap(payload + "x"), "trailing"), StateFileError);
  BinaryWriter version;
  version.u32(99);
  EXPECT_THROW(decode_state("HPSSTATE" + version.bytes() + std::string(12, '\0'), "future"), StateFileError);
  EXPECT_THROW(decode_state(std::string(64, 'x'), "text"), StateFileError);
}

TEST(StudyIdentity, TheDifferenceNamesWhatChanged) {
  RunOptions a;
  a.method = Method::MonteCarlo;
  a.identity = {{"scenario.mpc.horizon", "0.6"}};
  RunOptions b = a;
  b.mc.samples = 50;
  b.identity = {{"scenario.mpc.horizon", "0.5"}};
  const std::string diff = identity_difference(study_identity(a), study_identity(b));
  EXPECT_NE(diff.find("study.mc.samples (was 1000, now 50)"), std::string::npos) << diff;
  EXPECT_NE(diff.find("scenario.mpc.horizon (was 0.6, now 0.5)"), std::string::npos) << diff;
  EXPECT_EQ(identity_difference(study_identity(a), study_identity(a)), "");
}

}  // namespace
}  // namespace hps::uq
