#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/sample_result.hpp"
#include "hps/uq/reduce/streaming_moments.hpp"

namespace hps::uq {

// The reduction of a run of consecutive samples: everything the outputs need
// from them, and nothing that grows with their count unless the outputs need
// it (failures; gPC nodes, which are few; Monte Carlo trajectories only when
// kept). It is what a block becomes, what the merge tree combines, and what
// checkpoints, shard files and ranks exchange (engine/uq/distribution/study_state.hpp).
// Every part merges exactly (sums of integers, max/min, concatenation in
// index order) except the Monte Carlo moments, whose merge is the pairwise
// update and so depends on the fixed tree alone.
struct BlockState {
  BlockState() = default;
  BlockState(Method method, int quantities, int instants);

  Method method = Method::MonteCarlo;
  std::int64_t samples = 0;  // reduced so far, failed ones included
  std::int64_t failed = 0;

  // Solver statistics (RunSummary).
  std::int64_t solves = 0, retries = 0, fallbacks = 0, iterations = 0;
  int max_iterations = 0;
  double sample_seconds = 0.0;  // a timing: the one sum whose bits may differ between runs
  double min_max_level = std::numeric_limits<double>::infinity();
  double max_max_level = -std::numeric_limits<double>::infinity();
  std::int64_t level_exceeds_max = 0;

  // Noise probes (engine/uq/study/noise_floor.hpp): how many succeeded, and per
  // quantity the largest difference to the reference solver.
  int probes = 0;
  Eigen::VectorXd probe_difference;

  // Monte Carlo: the statistics of the samples that did not fail.
  StreamingMoments moments{0, 0};

  // gPC: the earliest instant at which a node failed, or -1.
  int first_invalid_instant = -1;

  std::vector<FailedSample> failures;  // in sample-index order
  // gPC: every node, with its values (the projection and its error estimate
  // need them all); Monte Carlo: the samples, only when kept.
  std::vector<SampleRecord> records;

  // Adds the next sample (callers add a block's samples in index order).
  void add(const SampleResult& sample, const Eigen::VectorXd& times, bool keep_samples);
  // Makes this the reduction of this run of samples followed by `right`'s.
  void merge(BlockState&& right);
  // The failure count and the solver totals into a study's summary.
  void write_totals(RunSummary& summary) const;
};

}  // namespace hps::uq
