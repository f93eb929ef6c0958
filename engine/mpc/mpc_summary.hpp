#pragma once

#include <string>
#include <vector>

namespace hps::mpc {

// One MPC solve, as it happened.
struct MpcStepStats {
  int step = 0;               // k, the solve at t_k
  double time = 0.0;          // t_k
  bool converged = false;     // an accepted, feasible solution
  bool warm_started = false;  // first attempt started from the shifted previous solution
  bool retried = false;       // the first attempt failed and a cold start was tried
  // Solver iterations, all attempts. SLSQP: evaluations with gradient. SQP:
  // SQP iterations (QP subproblems solved), plus the SLSQP evaluations of a
  // fallback.
  int iterations = 0;
  int qp_iterations = 0;      // SQP: interior-point iterations of all its QPs (SLSQP: 0)
  bool fell_back = false;     // SQP: an attempt failed and SLSQP solved the step instead
  double violation = 0.0;     // max scaled constraint violation of the returned point
  double cost = 0.0;          // optimal cost
  double seconds = 0.0;       // wall time of the solve, all attempts
  const char* message = "";   // the solver's own stopping reason (static string)
};

// What happened over a closed loop: every step, and totals.
struct MpcSummary {
  std::vector<MpcStepStats> steps;

  int solves() const { return static_cast<int>(steps.size()); }
  int failures() const;
  int retries() const;
  int fallbacks() const;  // steps the SQP handed to SLSQP
  long total_qp_iterations() const;
  int total_iterations() const;
  int max_iterations() const;
  double mean_iterations() const;
  double total_seconds() const;
  double max_violation() const;

  // One line: solves, iterations (mean/max), QP iterations and fallbacks
  // (SQP only), retries, failures, time.
  std::string brief_report() const;
  // A table of every step.
  std::string full_report() const;
};

}  // namespace hps::mpc
