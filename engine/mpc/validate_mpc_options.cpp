#include "hps/mpc/validate_mpc_options.hpp"

#include <cmath>
#include <string>

#include "hps/mpc/invalid_setting.hpp"

namespace hps::mpc {
namespace {

void require_positive(double value, const char* key) {
  if (!(value > 0.0) || !std::isfinite(value)) throw InvalidSetting(key, "expected a positive number");
}

void require_non_negative(double value, const char* key) {
  if (!(value >= 0.0) || !std::isfinite(value)) throw InvalidSetting(key, "expected a non-negative number");
}

void require_count(int value, int largest, const char* key) {
  if (value < 1 || value > largest) {
    throw InvalidSetting(key, "expected an integer in [1, " + std::to_string(largest) + "]");
  }
}

}  // namespace

void validate_mpc_options(const MpcOptions& o) {
  if (o.solver != SolverKind::Slsqp && o.solver != SolverKind::Sqp) {
    throw InvalidSetting("solver.name", "expected \"sqp\" or \"slsqp\"");
  }
  require_positive(o.relative_cost_tolerance, "solver.relative_cost_tolerance");
  require_non_negative(o.relative_step_tolerance, "solver.relative_step_tolerance");
  require_positive(o.constraint_tolerance, "solver.constraint_tolerance");
  require_non_negative(o.stall_step_tolerance, "solver.stall_step_tolerance");
  require_count(o.max_iterations, 1000000, "solver.max_iterations");
  require_positive(o.feasibility_tolerance, "solver.feasibility_tolerance");
  require_positive(o.plant_tolerance, "solver.plant_tolerance");

  const SqpOptions& s = o.sqp;
  require_count(s.max_iterations, 10000, "solver.sqp.max_iterations");
  require_positive(s.stationarity_tolerance, "solver.sqp.stationarity_tolerance");
  require_positive(s.feasibility_tolerance, "solver.sqp.feasibility_tolerance");
  require_positive(s.complementarity_tolerance, "solver.sqp.complementarity_tolerance");
  require_positive(s.eigenvalue_floor, "solver.sqp.eigenvalue_floor");
  if (!(s.armijo > 0.0 && s.armijo < 0.5)) throw InvalidSetting("solver.sqp.armijo", "expected a number in (0, 0.5)");
  if (!(s.min_step > 0.0 && s.min_step < 1.0)) throw InvalidSetting("solver.sqp.min_step", "expected a number in (0, 1)");
  if (!(s.penalty_margin >= 1.0) || !std::isfinite(s.penalty_margin)) {
    throw InvalidSetting("solver.sqp.penalty_margin", "expected a finite number of at least 1");
  }
  require_positive(s.polish_tolerance, "solver.sqp.polish_tolerance");
}

const MpcOptions& validated(const MpcOptions& options) {
  validate_mpc_options(options);
  return options;
}

}  // namespace hps::mpc
