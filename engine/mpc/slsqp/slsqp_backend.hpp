#pragma once

#include <exception>
#include <vector>

#include <nlopt.hpp>

#include "hps/mpc/nlp_backend.hpp"
#include "hps/mpc/slsqp_options.hpp"

namespace hps::mpc {

// The paper's solver: NLopt's LD_SLSQP on the LGL transcription, with the
// analytic gradient and Jacobians. One nlopt::opt per backend, reused across
// solves (an nlopt::opt is not thread-safe, and building one costs more than
// resetting it).
class SlsqpBackend final : public NlpBackend {
 public:
  SlsqpBackend(const LglTranscription& nlp, const SlsqpOptions& options);
  // The multipliers are neither read nor computed: they come back zero.
  BackendResult solve(LglTranscription& nlp, Eigen::VectorXd& z, NlpMultipliers& multipliers) override;

 private:
  static double objective(unsigned n, const double* x, double* grad, void* self);
  static void defect_rows(unsigned m, double* result, unsigned n, const double* x, double* grad, void* self);
  static double terminal_row(unsigned n, const double* x, double* grad, void* self);
  // Callbacks must not throw through NLopt's C code: they record the model's
  // exception, stop the optimizer and the solve rethrows it.
  void record_failure();

  nlopt::opt opt_;
  LglTranscription* nlp_ = nullptr;  // the problem of the solve in progress
  std::vector<double> x_;
  Eigen::VectorXd gradient_, defect_values_;
  Eigen::MatrixXd jacobian_;
  int evaluations_ = 0;
  // Our own stopping test, checked at every evaluation (see solve()): a
  // feasible iterate whose cost moved by less than absolute_cost_tolerance_
  // since the previous feasible one ends the solve.
  double stall_step_;
  double feasibility_tolerance_;
  double absolute_cost_tolerance_ = 0.0;
  double previous_feasible_cost_ = 0.0;
  bool has_previous_feasible_ = false;
  bool stopped_by_us_ = false;
  Eigen::VectorXd stop_point_;
  std::exception_ptr model_error_;
};

}  // namespace hps::mpc
