#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hps/uq/distribution/binary_codec.hpp"
#include "hps/uq/reduce/block_tree.hpp"
#include "hps/uq/study/run_options.hpp"

namespace hps::uq {

// What a study's numbers depend on, as named entries (key, value): the hps
// version, every RunOptions field that changes a result, and what the caller
// adds (RunOptions::identity; the program adds the scenario's settings).
using StudyIdentity = std::vector<std::pair<std::string, std::string>>;
StudyIdentity study_identity(const RunOptions& options);
// "" when both are the same; otherwise which entries differ, e.g.
// "study.mc.samples (was 40, now 50), scenario.mpc".
std::string identity_difference(const StudyIdentity& recorded, const StudyIdentity& now);

// The number of blocks of a study, and the blocks [first, end) of shard
// `index` of `count` (contiguous shares, as even as they can be).
std::int64_t block_count(std::int64_t samples, std::int64_t block_samples);
std::pair<std::int64_t, std::int64_t> shard_blocks(std::int64_t blocks, int index, int count);

// The reduced state of (a share of) a study: the blocks it is to cover, the
// merge tree of the blocks done so far, and what identifies the study. One
// type for a checkpoint, a shard's result and (later) what a rank sends.
struct StudyState {
  StudyIdentity identity;
  // Not compared: where the study came from, for whoever finishes it (the
  // program's `hps merge` keeps the scenario file and the command's
  // settings that are not the engine's here).
  StudyIdentity context;
  // The fields of the study options that change the numbers (method, gpc,
  // mc, noise_probes, keep_samples, block_samples); the rest are defaults.
  RunOptions options;
  int quantities = 0, instants = 0;
  std::int64_t total_samples = 0, block_count = 0;
  std::int64_t first_block = 0, end_block = 0;
  BlockTree tree;  // the blocks done: [first_block, tree.next_block())

  bool complete() const { return tree.next_block() == end_block; }
};

// The file format: "HPSSTATE", format version (u32), payload size (u64),
// payload, CRC-32 of the payload (u32). decode_state checks all of them and
// every length inside before use; a failure is a StateFileError naming
// `source`.
inline constexpr std::uint32_t kStateFormatVersion = 1;
std::string encode_state(const StudyState& state);
StudyState decode_state(std::string_view bytes, const std::string& source);

// Writes atomically: a temporary file beside `path`, fsync, rename, fsync
// of the folder; a crash leaves the old file or the new one, never half of
// one. Throws std::runtime_error naming the file.
void write_state_file(const std::string& path, const StudyState& state);
// The same for any bytes (the risk checkpoint, reliability/risk_checkpoint.hpp).
void write_file_atomically(const std::string& path, std::string_view bytes);
// Reads a checkpoint or shard file: a regular file of at most
// kMaxStateFileBytes (bounded_file.hpp), else a StateFileError.
inline constexpr std::uint64_t kMaxStateFileBytes = std::uint64_t{1} << 30;
StudyState read_state_file(const std::string& path);

}  // namespace hps::uq
