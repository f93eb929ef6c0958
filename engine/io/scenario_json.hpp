#pragma once

#include <nlohmann/json.hpp>

#include "hps/mpc/terminal.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::io {

// The full settings of a scenario, as used (defaults filled in): the echo in
// summary.json, so a result says exactly what produced it.
nlohmann::json scenario_json(const uq::Scenario& scenario);

// The terminal ingredients of one θ: A, B, K, P, u_s, a, a_max and the poles
// of A − BK (as [re, im] pairs).
nlohmann::json terminal_json(const mpc::TerminalIngredients& terminal);

// Eigen values as JSON arrays (matrices as arrays of rows).
nlohmann::json to_json(const Eigen::VectorXd& v);
nlohmann::json to_json(const Eigen::MatrixXd& m);

}  // namespace hps::io
