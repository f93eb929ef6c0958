#pragma once

#include <nlohmann/json.hpp>

#include "hps/mpc/terminal.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::io {

// The full settings of a scenario file, defaults filled in, its `study`
// table as the file gave it.
nlohmann::json scenario_json(const uq::Scenario& scenario);
// The same with `study` the settings a study ran with (the command line's
// overrides and the automatic choice applied, uq::resolve_algorithm): the
// echo in summary.json, so a result says exactly what produced it.
nlohmann::json scenario_json(const uq::Scenario& scenario, const uq::RunOptions& study);

// The terminal ingredients of one θ: A, B, K, P, u_s, a, a_max and the poles
// of A − BK (as [re, im] pairs).
nlohmann::json terminal_json(const mpc::TerminalIngredients& terminal);

// Eigen values as JSON arrays (matrices as arrays of rows).
nlohmann::json to_json(const Eigen::VectorXd& v);
nlohmann::json to_json(const Eigen::MatrixXd& m);

}  // namespace hps::io
