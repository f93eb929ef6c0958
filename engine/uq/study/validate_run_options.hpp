#pragma once

#include <vector>

#include "hps/invalid_setting.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// Every problem of a study's settings for a scenario with `dimension`
// uncertain parameters, keyed as in the scenario file (e.g.
// "study.gpc.points") or by the option's own name ("threads", "shard").
// Among others: a tensor grid needs at least order + 1 points per germ and a
// Smolyak grid level ≥ order, or the projection's quadrature is not exact
// for the basis' squares. The settings of both methods are checked,
// whichever `options.method` names.
std::vector<SettingProblem> validate(const RunOptions& options, int dimension);

// What every study's entry point calls first: one InvalidSetting listing
// the scenario's problems (Scenario::validate) and the settings' (validate
// above), before any closed loop runs.
void require_valid_study(const Scenario& scenario, const RunOptions& options);

}  // namespace hps::uq
