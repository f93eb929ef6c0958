#include "hps/uq/reliability/subset_level_size.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hps::uq::reliability {
namespace {

constexpr double kScreenedPassPrior = 0.5;
constexpr std::int64_t kLevelSizeWithoutEstimate = 1000;
constexpr int kLevelsWithoutEstimate = 3;

// N ≤ budget / factor lets the last of m levels start (subset_level_size.hpp).
double budget_factor(int levels, double p0, double a) {
  if (levels < 2) return 1.0;
  const double first = 2.0 - p0;
  const double last = 1.0 + (1.0 - p0) * (a * (levels - 2) + std::min(1.0, 1.2 * a));
  return std::max(first, last);
}

std::int64_t round_down(double n, std::int64_t step) {
  return std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(n / static_cast<double>(step))) * step);
}

}  // namespace

double prior_pass_share(SubsetChains chains) { return chains == SubsetChains::DelayedAcceptance ? kScreenedPassPrior : 1.0; }

int predicted_subset_levels(double p, double p0, int max_levels) {
  const int m = std::max(1, static_cast<int>(std::ceil(std::log(p) / std::log(p0) - 1e-9)));
  return std::min(m, max_levels);
}

std::int64_t predicted_subset_runs(std::int64_t per_level, int levels, double p0, double a) {
  return per_level +
         static_cast<std::int64_t>(std::ceil((levels - 1) * (1.0 - p0) * a * static_cast<double>(per_level)));
}

LevelSizeChoice subset_level_size_for_budget(std::int64_t budget, double p, SubsetChains chains, double p0,
                                             int max_levels) {
  const auto step = static_cast<std::int64_t>(std::llround(1.0 / p0));
  LevelSizeChoice c;
  c.pass_share = prior_pass_share(chains);
  char text[320];
  const bool estimated = p > 0.0 && std::isfinite(p);
  if (estimated) {
    c.levels = predicted_subset_levels(p, p0, max_levels);
    c.samples_per_level = round_down(static_cast<double>(budget) / budget_factor(c.levels, p0, c.pass_share), step);
    std::snprintf(text, sizeof text,
                  "from the budget: %lld closed loops for the %d level(s) the surrogate's P ~ %.3g needs with p0 = %g, "
                  "a share %.2g of the candidates run (%s chains)",
                  static_cast<long long>(budget), c.levels, p, p0, c.pass_share, subset_chains_name(chains));
  } else {
    c.levels = kLevelsWithoutEstimate;
    const std::int64_t fitting =
        round_down(static_cast<double>(budget) / budget_factor(c.levels, p0, c.pass_share), step);
    c.samples_per_level = std::min(kLevelSizeWithoutEstimate, fitting);
    std::snprintf(text, sizeof text,
                  "no estimate of P (%s): %lld, or less so that %d levels fit in the budget of %lld closed loops",
                  chains == SubsetChains::Plain ? "plain chains fit no surrogate" : "the surrogate sees no event",
                  static_cast<long long>(kLevelSizeWithoutEstimate), c.levels, static_cast<long long>(budget));
  }
  c.reason = text;
  return c;
}

std::int64_t smallest_budget_for_level_size(std::int64_t smallest_level, SubsetChains chains, double p0) {
  if (chains != SubsetChains::Plain) return smallest_level;
  return static_cast<std::int64_t>(std::ceil(static_cast<double>(smallest_level) *
                                             budget_factor(kLevelsWithoutEstimate, p0, prior_pass_share(chains))));
}

}  // namespace hps::uq::reliability
