#pragma once

#include <optional>
#include <string_view>

#include "hps/mpc/sqp/sqp_options.hpp"

namespace hps::mpc {

enum class SolverKind { Slsqp, Sqp };

// How each MPC step is solved. Defaults are what made every step of both
// benchmark scenarios converge on Debian's NLopt 2.7.1 (docs/nlp.md, "Solver
// notes").
struct MpcOptions {
  // The SQP converges to 1e-10 scaled KKT residuals; SLSQP (the paper's
  // solver) stays selectable and is the SQP's per-step fallback.
  SolverKind solver = SolverKind::Sqp;

  // SLSQP's stopping settings are tied to what hps prints: with these, the
  // gPC moments of both paper scenarios equal the SQP's to 5e-5 of each
  // moment's range (measured 8e-6 mean, 1.5e-5 variance on the CSTR; 14 %
  // more iterations than the earlier 1e-10 / 1e-8 / 1e-7; BENCHMARKS.md).
  //
  // SLSQP stops when the cost changes by less than this, relatively (NLopt
  // ftol_rel; ftol_abs is avoided: in 2.7.1 it can stop at infeasible
  // iterates). At 1e-10 it stopped ~1e-3 short in scaled z along the CSTR's
  // weakly curved directions (u1 mean off 2.2e-4 of its range).
  double relative_cost_tolerance = 1e-12;
  // NLopt xtol_rel; 0 disables it.
  double relative_step_tolerance = 0.0;
  // The per-row feasibility tolerance SLSQP works to, in scaled units. Must be
  // > 0 in NLopt 2.7.1; the returned point sits at about this violation
  // (1e-8 put a floor of 6e-5 of its range under the CSTR's T variance at the
  // first step). Below ~1e-9 a Van der Pol cold start ends "roundoff limited".
  double constraint_tolerance = 3e-9;
  // A feasible SLSQP iterate whose cost changed, since the previous feasible
  // one, by less than what a scaled step of this size costs near the optimum
  // (½·c·δ², c the cost's mean curvature in scaled variables) ends the solve.
  // Near the target the cost is at rounding level and ftol_rel alone keeps
  // SLSQP iterating on noise; this stops it there. 0 disables it.
  double stall_step_tolerance = 1e-8;
  // Cap on SLSQP evaluations (each with a gradient) per solve.
  int max_iterations = 500;

  // The SQP backend's settings (solver = Sqp). Its fallback to SLSQP uses the
  // SLSQP settings above.
  SqpOptions sqp;

  // After every solve hps checks the point itself: a solution violating a
  // scaled constraint by more than this is rejected (then retried cold).
  double feasibility_tolerance = 1e-6;

  // Start each solve from the previous solution shifted by Δt (else cold).
  bool warm_start = true;
  // Retry a failed solve once from a cold start before giving up on the sample.
  bool retry_cold_start = true;

  // Absolute and relative error tolerance of the plant integrator (dopri5)
  // per sample interval.
  double plant_tolerance = 1e-12;
};

// The names used in scenario files and on the command line, both ways.
const char* solver_name(SolverKind kind);
std::optional<SolverKind> parse_solver(std::string_view name);  // "slsqp", "sqp"

}  // namespace hps::mpc
