#pragma once

// Exact quantiles of a large sample without sorting it: the surrogate
// analysis asks for nine levels of 100,000 values at every quantity and
// instant, and a sort (or one selection per level) of each column is most of
// its cost.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace hps::uq {

// The smallest and the largest of some values, and whether all are finite
// (a NaN is in neither bound). The default is the range of no values.
struct ValueRange {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  bool finite = true;

  // This range and `other` together (exact, in any order).
  void merge(const ValueRange& other) {
    low = std::min(low, other.low);
    high = std::max(high, other.high);
    finite = finite && other.finite;
  }
};
ValueRange value_range(std::span<const double> values);

// Scratch space for type7_quantiles; one per thread, reused.
struct OrderStatisticsWorkspace {
  std::vector<std::uint16_t> bucket;  // per value
  std::vector<std::int64_t> count;    // values per bucket
  std::vector<std::int32_t> slot;     // per bucket: its place among the gathered ones, or -1
  std::vector<std::int64_t> ranks, first_rank, gathered_start, gathered_end;  // per gathered bucket but ranks
  std::vector<double> gathered;
};

// out[i] = the type-7 quantile (linear interpolation between order
// statistics; R's default, numpy's "linear") of `values` at levels[i], with
// levels increasing in [0, 1] and values not empty. `values` is reordered.
//
// The order statistics are found exactly, the same numbers a full sort would
// give: the values are counted into equal-width buckets between their minimum
// and maximum (the bucket of a value never decreases as the value grows),
// and only the few buckets that hold a wanted rank are gathered and sorted.
// Values that are not all finite fall back to a full sort.
void type7_quantiles(std::span<double> values, std::span<const double> levels, std::span<double> out,
                     OrderStatisticsWorkspace& workspace);
// The same, for a caller that found value_range(values) in a pass of its own.
void type7_quantiles(std::span<double> values, const ValueRange& range, std::span<const double> levels,
                     std::span<double> out, OrderStatisticsWorkspace& workspace);

}  // namespace hps::uq
