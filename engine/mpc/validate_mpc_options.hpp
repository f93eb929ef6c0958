#pragma once

#include "hps/mpc/mpc_options.hpp"

namespace hps::mpc {

// Checks the solver settings; throws InvalidSetting with the scenario key
// (e.g. "solver.constraint_tolerance", "solver.sqp.max_iterations") and what
// was expected. Every tolerance must be a finite number of the right sign:
// NaN compares false everywhere, and a NaN tolerance would make a solver
// either stop at once or never.
void validate_mpc_options(const MpcOptions& options);

// `options` after validate_mpc_options, for member initializer lists.
const MpcOptions& validated(const MpcOptions& options);

}  // namespace hps::mpc
