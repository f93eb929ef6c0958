#include "hps/uq/reliability/subset_genealogy.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace hps::uq::reliability {

SubsetGenealogy::SubsetGenealogy(std::int64_t points) : points_(points), parent_(static_cast<std::size_t>(points)) {
  std::iota(parent_.begin(), parent_.end(), std::int64_t{0});  // level 0: each point its own family
}

void SubsetGenealogy::add_level(const std::vector<char>& hit, double p) {
  if (static_cast<std::int64_t>(hit.size()) != points_ || !(p > 0.0)) {
    throw std::invalid_argument("SubsetGenealogy: a level needs its N indicators and p > 0");
  }
  const std::size_t chains = parent_.size();
  const double n = static_cast<double>(points_);
  std::vector<double> deviation(chains);
  for (std::size_t c = 0; c < chains; ++c) {
    double count = 0.0;
    for (std::int64_t s = 0; s < chain_length_; ++s) {
      count += hit[c * static_cast<std::size_t>(chain_length_) + static_cast<std::size_t>(s)];
    }
    deviation[c] = (count - static_cast<double>(chain_length_) * p) / (n * p);
  }
  const bool first = level_covs_.empty();
  std::vector<double> family(first ? chains : parent_deviation_.size(), 0.0);
  for (std::size_t c = 0; c < chains; ++c) family[static_cast<std::size_t>(parent_[c])] += deviation[c];
  double variance = 0.0, covariance = 0.0;
  for (std::size_t f = 0; f < family.size(); ++f) {
    variance += family[f] * family[f];
    if (!first) covariance += parent_deviation_[f] * family[f];
  }
  const double delta = std::sqrt(variance);
  if (!first) {
    const double scale = level_covs_.back() * delta;
    successive_.push_back(scale > 0.0 ? std::clamp(covariance / scale, 0.0, 1.0) : 0.0);
  }
  level_covs_.push_back(delta);
  current_deviation_ = std::move(deviation);
}

void SubsetGenealogy::start_chains(const std::vector<std::int64_t>& seed_points, std::int64_t length) {
  std::vector<std::int64_t> parent(seed_points.size());
  for (std::size_t c = 0; c < seed_points.size(); ++c) parent[c] = seed_points[c] / chain_length_;
  parent_ = std::move(parent);
  parent_deviation_ = std::move(current_deviation_);
  current_deviation_.clear();
  chain_length_ = length;
}

double SubsetGenealogy::cov() const {
  double sum = 0.0;
  for (std::size_t i = 0; i < level_covs_.size(); ++i) {
    sum += level_covs_[i] * level_covs_[i];
    double correlation = 1.0;
    for (std::size_t j = i + 1; j < level_covs_.size(); ++j) {
      correlation *= successive_[j - 1];
      sum += 2.0 * correlation * level_covs_[i] * level_covs_[j];
    }
  }
  return std::sqrt(sum);
}

}  // namespace hps::uq::reliability
