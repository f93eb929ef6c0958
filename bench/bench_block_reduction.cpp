// The cost of the block reduction (engine/uq/reduce/block_tree.hpp) and of its
// checkpoints (engine/uq/distribution/study_state.hpp), at the paper CSTR's shape: 4
// quantities (2 states, 2 inputs) × 121 instants.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>

#include <unistd.h>

#include "hps/uq/reduce/block_tree.hpp"
#include "hps/uq/distribution/study_state.hpp"

namespace {

using namespace hps::uq;

constexpr int kQuantities = 4, kInstants = 121, kBlockSamples = 16;

BlockState block_of(std::uint64_t seed) {
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(kInstants, 0.0, 12.0);
  BlockState state(Method::MonteCarlo, kQuantities, kInstants);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  SampleResult r;
  r.values.resize(kQuantities, kInstants);
  for (int i = 0; i < kBlockSamples; ++i) {
    for (Eigen::Index j = 0; j < r.values.size(); ++j) r.values.data()[j] = normal(rng);
    r.index = i;
    state.add(r, times, false);
  }
  return state;
}

// One block's samples added (Welford) — per block, beside 16 closed loops.
void BM_ReduceOneBlock(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(block_of(7));
}
BENCHMARK(BM_ReduceOneBlock);

// Pushing one finished block into the tree: on average one pairwise merge.
void BM_PushBlockIntoTree(benchmark::State& st) {
  const BlockState block = block_of(3);
  BlockTree tree;
  std::int64_t b = 0;
  for (auto _ : st) {
    BlockState copy = block;
    tree.push({0, b++, std::move(copy)});
  }
  st.counters["nodes held"] = static_cast<double>(tree.nodes().size());
}
BENCHMARK(BM_PushBlockIntoTree);

StudyState state_after(std::int64_t blocks) {
  StudyState s;
  s.options.method = Method::MonteCarlo;
  s.options.block_samples = kBlockSamples;
  s.options.mc.samples = blocks * kBlockSamples;
  s.identity = study_identity(s.options);
  s.quantities = kQuantities;
  s.instants = kInstants;
  s.total_samples = s.options.mc.samples;
  s.block_count = blocks;
  s.end_block = blocks;
  for (std::int64_t b = 0; b < blocks; ++b) s.tree.push({0, b, block_of(static_cast<std::uint64_t>(b))});
  return s;
}

// Encoding the checkpoint of a study of 2^n - 1 blocks (n nodes, the most a
// tree of that size holds), and writing it atomically with fsync.
void BM_EncodeCheckpoint(benchmark::State& st) {
  const StudyState s = state_after(st.range(0));
  std::size_t bytes = 0;
  for (auto _ : st) bytes = encode_state(s).size();
  st.counters["bytes"] = static_cast<double>(bytes);
  st.counters["nodes"] = static_cast<double>(s.tree.nodes().size());
}
BENCHMARK(BM_EncodeCheckpoint)->Arg(63)->Arg(1023)->Unit(benchmark::kMicrosecond);

void BM_WriteCheckpoint(benchmark::State& st) {
  const StudyState s = state_after(st.range(0));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("hps_bench_checkpoint." + std::to_string(::getpid()))).string();
  for (auto _ : st) write_state_file(path, s);
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteCheckpoint)->Arg(63)->Arg(1023)->Unit(benchmark::kMicrosecond);

void BM_ReadCheckpoint(benchmark::State& st) {
  const std::string bytes = encode_state(state_after(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(decode_state(bytes, "bench"));
}
BENCHMARK(BM_ReadCheckpoint)->Arg(1023)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
