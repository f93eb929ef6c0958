#pragma once

// The files through which a study outlives one process: the checkpoint a
// running study keeps in its output folder, and the state a shard leaves for
// `hps merge` (both engine/uq/distribution/study_state.hpp's format).

#include <string>

#include "hps/uq/study/scenario.hpp"
#include "hps/uq/distribution/study_state.hpp"

namespace hps::cli {

inline constexpr const char* kCheckpointFile = "checkpoint.hpsstate";
inline constexpr const char* kShardFile = "shard.hpsstate";

// The scenario's part of a study's identity: its settings echo
// (io::scenario_json) without the `study` table, one entry per setting
// ("scenario.mpc.horizon", ...), so that a refused resume or merge says
// which setting changed. The study's settings enter as the run used them
// (uq::study_identity of the effective RunOptions).
uq::StudyIdentity scenario_identity(const uq::Scenario& scenario);

// "i/K" with 0 <= i < K, as --shard takes it; throws std::invalid_argument.
uq::ShardOptions parse_shard(const std::string& text);

}  // namespace hps::cli
