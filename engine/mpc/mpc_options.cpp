#include "hps/mpc/mpc_options.hpp"

namespace hps::mpc {

SolverPlan solver_plan(const MpcOptions& options) {
  if (options.solver == SolverKind::Slsqp) return SolverPlan::Slsqp;
  return options.sqp.fall_back_to_slsqp ? SolverPlan::SqpThenSlsqp : SolverPlan::Sqp;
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
