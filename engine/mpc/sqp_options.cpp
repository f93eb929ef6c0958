#include "hps/mpc/sqp_options.hpp"

#include <cmath>

#include "hps/mpc/setting_checks.hpp"

namespace hps::mpc {

std::vector<SettingProblem> validate(const SqpOptions& s) {
  std::vector<SettingProblem> problems;
  require_count(problems, s.max_iterations, 10000, "solver.sqp.max_iterations");
  require_positive(problems, s.stationarity_tolerance, "solver.sqp.stationarity_tolerance");
  require_positive(problems, s.feasibility_tolerance, "solver.sqp.feasibility_tolerance");
  require_positive(problems, s.complementarity_tolerance, "solver.sqp.complementarity_tolerance");
  require_positive(problems, s.eigenvalue_floor, "solver.sqp.eigenvalue_floor");
  if (!(s.armijo > 0.0 && s.armijo < 0.5)) problems.push_back({"solver.sqp.armijo", "expected a number in (0, 0.5)"});
  if (!(s.min_step > 0.0 && s.min_step < 1.0)) problems.push_back({"solver.sqp.min_step", "expected a number in (0, 1)"});
  if (!(s.penalty_margin >= 1.0) || !std::isfinite(s.penalty_margin)) {
    problems.push_back({"solver.sqp.penalty_margin", "expected a finite number of at least 1"});
  }
  require_positive(problems, s.polish_tolerance, "solver.sqp.polish_tolerance");
  return problems;
}

}  // namespace hps::mpc
