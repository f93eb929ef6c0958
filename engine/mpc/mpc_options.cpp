#include "hps/mpc/mpc_options.hpp"

#include "hps/mpc/setting_checks.hpp"

namespace hps::mpc {

SolverPlan solver_plan(const MpcOptions& options) {
  if (options.solver == SolverKind::Slsqp) return SolverPlan::Slsqp;
  return options.sqp.fall_back_to_slsqp ? SolverPlan::SqpThenSlsqp : SolverPlan::Sqp;
}

std::vector<SettingProblem> validate(const MpcOptions& o) {
  std::vector<SettingProblem> problems;
  if (o.solver != SolverKind::Slsqp && o.solver != SolverKind::Sqp) {
    problems.push_back({"solver.name", "expected \"sqp\" or \"slsqp\""});
  }
  require_positive(problems, o.relative_cost_tolerance, "solver.relative_cost_tolerance");
  require_non_negative(problems, o.relative_step_tolerance, "solver.relative_step_tolerance");
  require_positive(problems, o.constraint_tolerance, "solver.constraint_tolerance");
  require_non_negative(problems, o.stall_step_tolerance, "solver.stall_step_tolerance");
  require_count(problems, o.max_iterations, 1000000, "solver.max_iterations");
  require_positive(problems, o.feasibility_tolerance, "solver.feasibility_tolerance");
  require_positive(problems, o.plant_tolerance, "solver.plant_tolerance");
  if (o.plant_watch.state < -1 || !(o.plant_watch.from <= o.plant_watch.to)) {
    problems.push_back({"solver.plant_watch", "a state index (or -1: none) and a time range from <= to"});
  }
  for (SettingProblem& p : validate(o.sqp)) problems.push_back(std::move(p));
  return problems;
}

const MpcOptions& validated(const MpcOptions& options) {
  throw_if_any(validate(options));
  return options;
}

SlsqpOptions slsqp_options(const MpcOptions& options) {
  SlsqpOptions o;
  o.relative_cost_tolerance = options.relative_cost_tolerance;
  o.relative_step_tolerance = options.relative_step_tolerance;
  o.constraint_tolerance = options.constraint_tolerance;
  o.stall_step_tolerance = options.stall_step_tolerance;
  o.max_iterations = options.max_iterations;
  return o;
}

const char* solver_name(SolverKind kind) { return kind == SolverKind::Sqp ? "sqp" : "slsqp"; }

std::optional<SolverKind> parse_solver(std::string_view name) {
  for (const SolverKind kind : {SolverKind::Slsqp, SolverKind::Sqp}) {
    if (name == solver_name(kind)) return kind;
  }
  return std::nullopt;
}

}  // namespace hps::mpc
