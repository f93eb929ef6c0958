#include "hps/mpc/mpc_options.hpp"

namespace hps::mpc {

const char* solver_name(SolverKind kind) { return kind == SolverKind::Sqp ? "sqp" : "slsqp"; }

std::optional<SolverKind> parse_solver(std::string_view name) {
  for (const SolverKind kind : {SolverKind::Slsqp, SolverKind::Sqp}) {
    if (name == solver_name(kind)) return kind;
  }
  return std::nullopt;
}

}  // namespace hps::mpc
