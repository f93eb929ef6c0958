#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "hps/invalid_setting.hpp"

#include "hps/mpc/plant_watch.hpp"
#include "hps/mpc/slsqp_options.hpp"
#include "hps/mpc/sqp_options.hpp"

namespace hps::mpc {

enum class SolverKind { Slsqp, Sqp };

// How each MPC step is solved. Defaults are what made every step of both
// benchmark scenarios converge on Debian's NLopt 2.7.1 (docs/nlp.md, "Solver
// notes").
struct MpcOptions {
  // The SQP converges to 1e-10 scaled KKT residuals; SLSQP (the paper's
  // solver) stays selectable and is the SQP's per-step fallback
  // (solver_plan()).
  SolverKind solver = SolverKind::Sqp;

  // SLSQP's settings (SlsqpOptions), for solver = Slsqp and for the SQP's
  // fallback. Its stopping settings are tied to what hps prints: with these,
  // SLSQP's gPC moments of both paper scenarios agree with the SQP's (how
  // closely, and the settings tried: docs/performance-history.md, "SLSQP
  // stopping settings").
  //
  // SLSQP stops when the cost changes by less than this, relatively (NLopt
  // ftol_rel; ftol_abs is avoided: in 2.7.1 it can stop at infeasible
  // iterates). Looser, it stops short along weakly curved directions of
  // the NLP.
  double relative_cost_tolerance = 1e-12;
  // NLopt xtol_rel; 0 disables it.
  double relative_step_tolerance = 0.0;
  // The per-row feasibility tolerance SLSQP works to, in scaled units. Must be
  // > 0 in NLopt 2.7.1; the returned point sits at about this violation, so
  // it bounds how well SLSQP resolves a small spread between samples, and
  // much smaller values make cold starts end "roundoff limited".
  double constraint_tolerance = 3e-9;
  // A feasible SLSQP iterate whose cost changed, since the previous feasible
  // one, by less than what a scaled step of this size costs near the optimum
  // (½·c·δ², c the cost's mean curvature in scaled variables) ends the solve.
  // Near the target the cost is at rounding level and ftol_rel alone keeps
  // SLSQP iterating on noise; this stops it there. 0 disables it.
  double stall_step_tolerance = 1e-8;
  // Cap on SLSQP evaluations (each with a gradient) per solve.
  int max_iterations = 500;

  // The SQP backend's settings (solver = Sqp), with fall_back_to_slsqp, the
  // plan's choice of an SLSQP fallback.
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
  // A state whose extremum between the sample instants the plant also
  // reports (ClosedLoopResult::watched). Not read from a scenario file: the
  // risk study sets it for an event checked on the integration grid.
  PlantWatch plant_watch;
};

// How the controller solves an attempt of an MPC step. The controller builds
// the backends of its plan; no backend builds another.
enum class SolverPlan {
  SqpThenSlsqp,  // hps's SQP; a failed SQP solve is solved again by SLSQP from the same start
  Sqp,           // the SQP alone: its failures are the attempt's
  Slsqp,         // NLopt's SLSQP alone
};
SolverPlan solver_plan(const MpcOptions& options);

// Every problem of `options` (its SQP settings' too), keyed as in a scenario
// file ("solver.constraint_tolerance", "solver.sqp.max_iterations");
// empty when the controller can use them.
std::vector<SettingProblem> validate(const MpcOptions& options);
// `options`, or one InvalidSetting listing validate(options), for member
// initializer lists.
const MpcOptions& validated(const MpcOptions& options);

// The SLSQP backend's settings out of MpcOptions.
SlsqpOptions slsqp_options(const MpcOptions& options);

// The names used in scenario files and on the command line, both ways.
const char* solver_name(SolverKind kind);
std::optional<SolverKind> parse_solver(std::string_view name);  // "slsqp", "sqp"

}  // namespace hps::mpc
