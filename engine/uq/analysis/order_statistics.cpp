#include "hps/uq/analysis/order_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hps/simd_clones.hpp"

namespace hps::uq {
namespace {

// A bucket this big is searched with one selection per wanted rank in it, not
// sorted: a mass of equal values (an input clipped at its bound, a state at
// rest) fills one bucket with thousands of values.
constexpr std::int64_t kSelectFrom = 256;

// bucket[i] = the bucket of values[i]: (v − low) · scale is monotone in v
// under rounding, so a larger value never lands in an earlier bucket.
HPS_SIMD_CLONES
void bucket_indices(const double* __restrict values, std::size_t n, double low, double scale, double last,
                    std::uint16_t* __restrict bucket) {
  for (std::size_t i = 0; i < n; ++i) {
    bucket[i] = static_cast<std::uint16_t>(static_cast<std::int32_t>(std::min((values[i] - low) * scale, last)));
  }
}

// The order statistics of rank lo and lo + 1 (capped at n − 1) of each level.
void wanted_ranks(std::size_t n, std::span<const double> levels, std::vector<std::int64_t>& ranks) {
  ranks.clear();
  for (const double level : levels) {
    const auto lo = static_cast<std::int64_t>(std::floor(level * static_cast<double>(n - 1)));
    ranks.push_back(lo);
    ranks.push_back(std::min<std::int64_t>(lo + 1, static_cast<std::int64_t>(n) - 1));
  }
  std::sort(ranks.begin(), ranks.end());
  ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
}

// Type-7 interpolation from a function giving the order statistic of a rank.
template <class OrderStatistic>
void interpolate(std::size_t n, std::span<const double> levels, std::span<double> out, OrderStatistic statistic) {
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const double position = levels[i] * static_cast<double>(n - 1);
    const auto lo = static_cast<std::int64_t>(std::floor(position));
    const std::int64_t hi = std::min<std::int64_t>(lo + 1, static_cast<std::int64_t>(n) - 1);
    const double a = statistic(lo);
    const double b = hi == lo ? a : statistic(hi);
    out[i] = a + (position - static_cast<double>(lo)) * (b - a);
  }
}

}  // namespace

ValueRange value_range(std::span<const double> values) {
  ValueRange r;
  for (const double v : values) r.merge({v, v, std::isfinite(v)});
  return r;
}

void type7_quantiles(std::span<double> values, std::span<const double> levels, std::span<double> out,
                     OrderStatisticsWorkspace& w) {
  type7_quantiles(values, value_range(values), levels, out, w);
}

void type7_quantiles(std::span<double> values, const ValueRange& range, std::span<const double> levels,
                     std::span<double> out, OrderStatisticsWorkspace& w) {
  const std::size_t n = values.size();
  const bool finite = range.finite;
  const double low = range.low, high = range.high;
  if (finite && low == high) {
    // All compare equal, +0 and −0 among them: the first value, whichever
    // zero the range's own pass kept.
    std::fill(out.begin(), out.end(), values[0]);
    return;
  }
  constexpr std::size_t max_buckets = std::numeric_limits<std::uint16_t>::max() + std::size_t{1};
  const std::size_t buckets = std::clamp<std::size_t>(n / 16, 1, max_buckets);
  const double width = high - low, scale = static_cast<double>(buckets) / width;
  if (!finite || !std::isfinite(width) || !std::isfinite(scale)) {
    std::sort(values.begin(), values.end());
    interpolate(n, levels, out, [&](std::int64_t r) { return values[static_cast<std::size_t>(r)]; });
    return;
  }

  w.bucket.resize(n);
  bucket_indices(values.data(), n, low, scale, static_cast<double>(buckets - 1), w.bucket.data());
  w.count.assign(buckets, 0);
  for (const std::uint16_t b : w.bucket) ++w.count[b];
  // Walk the buckets in order, keeping the rank of each one's first value;
  // mark those holding a wanted rank and give each its place in `gathered`.
  wanted_ranks(n, levels, w.ranks);
  w.slot.assign(buckets, -1);
  w.gathered_start.clear();
  w.gathered_end.clear();
  w.first_rank.clear();
  std::int64_t first = 0, gathered = 0;
  std::size_t next = 0;
  for (std::size_t b = 0; b < buckets && next < w.ranks.size(); ++b) {
    const std::int64_t size = w.count[b];
    if (w.ranks[next] < first + size) {
      w.slot[b] = static_cast<std::int32_t>(w.gathered_start.size());
      w.gathered_start.push_back(gathered);
      w.gathered_end.push_back(gathered);
      w.first_rank.push_back(first);
      gathered += size;
      while (next < w.ranks.size() && w.ranks[next] < first + size) ++next;
    }
    first += size;
  }
  w.gathered.resize(static_cast<std::size_t>(gathered));
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t s = w.slot[w.bucket[i]];
    if (s >= 0) w.gathered[static_cast<std::size_t>(w.gathered_end[static_cast<std::size_t>(s)]++)] = values[i];
  }
  // Put each wanted rank's value in its place within its bucket.
  std::size_t r = 0;
  for (std::size_t s = 0; s < w.gathered_start.size(); ++s) {
    const auto begin = w.gathered.begin() + w.gathered_start[s], end = w.gathered.begin() + w.gathered_end[s];
    const std::int64_t bucket_end_rank = w.first_rank[s] + (end - begin);
    if (end - begin < kSelectFrom) {
      std::sort(begin, end);
      while (r < w.ranks.size() && w.ranks[r] < bucket_end_rank) ++r;
      continue;
    }
    auto from = begin;  // everything before is at most what follows
    for (; r < w.ranks.size() && w.ranks[r] < bucket_end_rank; ++r) {
      const auto nth = begin + (w.ranks[r] - w.first_rank[s]);
      std::nth_element(from, nth, end);
      from = nth + 1;
    }
  }
  // A wanted rank r lies in the last gathered bucket whose first rank is at
  // most r.
  interpolate(n, levels, out, [&](std::int64_t r) {
    const auto it = std::upper_bound(w.first_rank.begin(), w.first_rank.end(), r);
    const auto s = static_cast<std::size_t>(it - w.first_rank.begin()) - 1;
    return w.gathered[static_cast<std::size_t>(w.gathered_start[s] + (r - w.first_rank[s]))];
  });
}

}  // namespace hps::uq
