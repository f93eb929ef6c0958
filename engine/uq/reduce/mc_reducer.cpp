#include "hps/uq/reduce/mc_reducer.hpp"

#include <utility>

namespace hps::uq {

void finish_mc(BlockState&& root, Result& result) {
  set_monte_carlo_moments(root.moments, result);
  result.samples = std::move(root.records);
}

void set_monte_carlo_moments(const StreamingMoments& m, Result& result) {
  result.used_samples = m.count();
  result.mean = m.mean();
  result.variance = m.variance();
  result.skewness = m.skewness();
  result.kurtosis = m.kurtosis();
  result.mean_standard_error = m.mean_standard_error();
  result.variance_standard_error = m.variance_standard_error();
  result.minimum = m.minimum();
  result.maximum = m.maximum();
}

}  // namespace hps::uq
