#include "hps/uq/order_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hps::uq {
namespace {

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

void type7_quantiles(std::span<double> values, std::span<const double> levels, std::span<double> out,
                     OrderStatisticsWorkspace& w) {
  const std::size_t n = values.size();
  double low = std::numeric_limits<double>::infinity(), high = -low;
  bool finite = true;
  for (const double v : values) {
    low = std::min(low, v);
    high = std::max(high, v);
    finite = finite && std::isfinite(v);
  }
  if (finite && low == high) {
    std::fill(out.begin(), out.end(), low);
    return;
  }
  constexpr std::size_t max_buckets = std::numeric_limits<std::uint16_t>::max() + std::size_t{1};
  const std::size_t buckets = std::clamp<std::size_t>(n / 16, 1, max_buckets);
  const double range = high - low, scale = static_cast<double>(buckets) / range;
  if (!finite || !std::isfinite(range) || !std::isfinite(scale)) {
    std::sort(values.begin(), values.end());
    interpolate(n, levels, out, [&](std::int64_t r) { return values[static_cast<std::size_t>(r)]; });
    return;
  }

  // Count: (v − low) · scale is monotone in v under rounding, so a larger
  // value never lands in an earlier bucket.
  w.bucket.resize(n);
  w.count.assign(buckets, 0);
  const double last = static_cast<double>(buckets - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = std::min((values[i] - low) * scale, last);
    const auto b = static_cast<std::uint16_t>(t);
    w.bucket[i] = b;
    ++w.count[b];
  }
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
  for (std::size_t s = 0; s < w.gathered_start.size(); ++s) {
    std::sort(w.gathered.begin() + w.gathered_start[s], w.gathered.begin() + w.gathered_end[s]);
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
