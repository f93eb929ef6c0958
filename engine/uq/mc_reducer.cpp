#include "hps/uq/mc_reducer.hpp"

namespace hps::uq {

McReducer::McReducer(int quantities, int instants, bool keep_samples)
    : moments_(quantities, instants), keep_samples_(keep_samples) {}

void McReducer::consume(const SampleResult& sample, Result& result) {
  if (!sample.failed) moments_.add(sample.values);
  if (keep_samples_) {
    result.samples.push_back({sample.index, sample.xi, sample.theta, sample.weight, sample.values, sample.terminal_p,
                              sample.terminal_level, sample.terminal_max_level, sample.failed});
  }
}

void McReducer::finish(Result& result) const {
  result.used_samples = moments_.count();
  result.mean = moments_.mean();
  result.variance = moments_.variance();
  result.skewness = moments_.skewness();
  result.kurtosis = moments_.kurtosis();
  result.mean_standard_error = moments_.mean_standard_error();
  result.variance_standard_error = moments_.variance_standard_error();
  result.minimum = moments_.minimum();
  result.maximum = moments_.maximum();
}

}  // namespace hps::uq
