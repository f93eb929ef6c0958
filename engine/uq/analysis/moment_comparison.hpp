#pragma once

#include <string>
#include <vector>

#include "hps/uq/study/result.hpp"

namespace hps::uq {

// How far one study's moments are from another's, per quantity: the largest
// difference over time of mean and of variance, when it happens, and the
// Monte Carlo standard error at that instant (when one side is Monte Carlo).
struct QuantityGap {
  std::string quantity;
  double max_mean_gap = 0.0, mean_gap_time = 0.0, mean_standard_error = 0.0;
  double max_variance_gap = 0.0, variance_gap_time = 0.0, variance_standard_error = 0.0;
  // The largest gap in units of the standard error over all instants
  // (where the error is positive); NaN without a Monte Carlo side.
  double max_mean_z = 0.0, max_variance_z = 0.0;
  double mean_z_time = 0.0, variance_z_time = 0.0;
  // The largest standard deviation over time of the reference, a natural
  // scale for the gaps.
  double reference_max_std = 0.0;
  // When one side is gPC with error estimates and the other Monte Carlo: the
  // gPC's estimated errors at the instant of the largest gap, and whether the
  // estimate covers the gap everywhere, |gPC − MC| ≤ estimate + 3 s.e.:
  // the largest (|gap| − 3 s.e.) / estimate over time (≤ 1: covered) and at
  // how many instants it is not. NaN / 0 otherwise.
  double estimated_mean_error = 0.0, estimated_variance_error = 0.0;
  double mean_coverage = 0.0, variance_coverage = 0.0;
  double mean_coverage_time = 0.0, variance_coverage_time = 0.0;
  int mean_uncovered_instants = 0, variance_uncovered_instants = 0;
};

// `reference` and `other` must have the same quantities and instants. The
// standard errors come from whichever is Monte Carlo (other first). Invalid
// (NaN) instants are skipped, and so are instants whose spread is below the
// result's resolution for the z scores (there a gap of rounding size over a
// standard error of rounding size says nothing).
std::vector<QuantityGap> compare_moments(const Result& reference, const Result& other);

}  // namespace hps::uq
