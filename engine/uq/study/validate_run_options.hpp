#pragma once

#include "hps/uq/study/run_options.hpp"

namespace hps::uq {

// Checks a study's settings for a scenario with `dimension` uncertain
// parameters; throws mpc::InvalidSetting with the scenario key (e.g.
// "study.gpc.points") and what was expected. Among others: a tensor grid
// needs at least order + 1 points per germ and a Smolyak grid level ≥ order,
// or the projection's quadrature is not exact for the basis' squares. The
// settings of both methods are checked, whichever `options.method` names.
void validate_run_options(const RunOptions& options, int dimension);

}  // namespace hps::uq
