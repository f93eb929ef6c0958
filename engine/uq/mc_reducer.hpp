#pragma once

#include "hps/uq/result.hpp"
#include "hps/uq/sample_result.hpp"
#include "hps/uq/streaming_moments.hpp"

namespace hps::uq {

// Monte Carlo statistics, streamed in sample-index order: failed samples are
// counted and left out; nothing but the moments (and the samples, when asked
// to keep them) is stored.
class McReducer {
 public:
  McReducer(int quantities, int instants, bool keep_samples);
  void consume(const SampleResult& sample, Result& result);
  void finish(Result& result) const;

 private:
  StreamingMoments moments_;
  bool keep_samples_;
};

}  // namespace hps::uq
