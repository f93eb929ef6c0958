#pragma once

#include <string>

#include "hps/uq/study/result.hpp"
#include "hps/uq/analysis/surrogate_analysis.hpp"

namespace hps::io {

// Writes what the gPC surrogate says beyond moments into `folder`:
//   quantiles.csv time,quantity,level,value
//   risk.csv      time,quantity,p_touch_lower,p_touch_upper
//   sizing.csv    quantity,lower_bound,upper_bound,probability,peak_abs,p_touch_any
void write_surrogate_files(const std::string& folder, const uq::Result& result, const uq::SurrogateAnalysis& analysis);

}  // namespace hps::io
