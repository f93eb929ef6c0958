#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hps/uq/distribution/block_exchange.hpp"
#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"
#include "hps/uq/distribution/study_state.hpp"

namespace hps::uq {

// Runs the study: one MPC closed loop per sample (gPC node or Monte Carlo
// draw) on a oneTBB flow graph — a source of sample indices, a bounded number
// in flight, workers with their own controller and optimizer, and a reducer
// that takes the results in sample-index order into fixed blocks of
// RunOptions::block_samples, merged in a fixed tree (block_tree.hpp). Every
// output is the same bit for bit for any thread count, across a resume
// (RunOptions::checkpoint) and for shards merged with merge_shards. A failed
// sample is recorded, never thrown; bad options throw InvalidSetting; a
// checkpoint that cannot be used throws StateFileError (unreadable) or
// std::invalid_argument (another study: the message names what changed).
// options.shard must be 0 of 1 (see run_shard).
Result run(const Scenario& scenario, const RunOptions& options, RunSummary* summary = nullptr);

// Runs shard options.shard of the study's blocks and returns its reduced
// state (complete), to be written to a file and merged with the others.
// The summary holds this process's timings and threads only.
StudyState run_shard(const Scenario& scenario, const RunOptions& options, RunSummary* summary = nullptr);

// Runs the study as one of several processes that share its blocks through
// `exchange` (dynamically: whoever is free takes the next block): returns
// the Result, the same bits as run()'s, on the process where the exchange
// finishes the study, nothing on the others. The summary's timings and
// threads are this process's. Shards, checkpoints and gPC on Leja points
// are refused (InvalidSetting).
std::optional<Result> run_distributed(const Scenario& scenario, const RunOptions& options, BlockExchange& exchange,
                                      RunSummary* summary = nullptr);

// The shards of one study into the state of the whole: throws
// std::invalid_argument, naming shards by `names`, when they are of
// different studies (what differs), or do not cover every block exactly
// once (which blocks are missing or twice).
StudyState merge_shards(std::vector<StudyState> shards, const std::vector<std::string>& names);

// The Result of a study from the state of all its blocks (merge_shards or a
// finished run); `options` are the study's (the state's identity must be
// theirs), `summary` gets everything but the timings, which it keeps.
Result finish_study(const Scenario& scenario, const RunOptions& options, StudyState&& state,
                    RunSummary* summary = nullptr);

}  // namespace hps::uq
