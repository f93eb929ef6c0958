#pragma once

// The one number a user of a gPC study should see about its accuracy: the
// largest estimated error of a mean and of a variance over every quantity and
// instant, relative to that quantity's largest standard deviation (variance)
// over time, with where it happens.

#include <optional>
#include <string>

#include "hps/uq/study/result.hpp"

namespace hps::uq {

struct LargestEstimatedError {
  std::string quantity;
  double value = 0.0;     // the estimated error (units of the quantity, or squared)
  double time = 0.0;      // when
  double relative = 0.0;  // value / max_t σ (mean) or value / max_t σ² (variance)
};

struct EstimatedErrorSummary {
  LargestEstimatedError mean, variance;
};

// Empty unless the result carries error estimates (gPC). Invalid (NaN)
// instants and quantities without spread are skipped.
std::optional<EstimatedErrorSummary> largest_estimated_errors(const Result& result);

// "largest estimated gPC error: u1 mean 3.5e-02 at t = 0.275 (0.13 of its
// largest std); u1 variance ... (0.82 of its largest variance)", or "".
std::string estimated_error_line(const Result& result);

}  // namespace hps::uq
