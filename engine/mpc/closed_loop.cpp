#include "hps/mpc/closed_loop.hpp"

#include <limits>
#include <stdexcept>
#include <utility>

namespace hps::mpc {

ClosedLoop::ClosedLoop(std::shared_ptr<const Model> model, const MpcProblem& problem, const MpcOptions& options)
    : model_(model), problem_(problem), controller_(model, problem, options), plant_(model, options.plant_tolerance) {
}  // the controller validates the problem and the options before it sizes anything

ClosedLoopResult ClosedLoop::run(const Eigen::VectorXd& theta) {
  const int steps = problem_.steps();
  const int nx = model_->nx(), nu = model_->nu();
  ClosedLoopResult r;
  r.times.resize(steps + 1);
  for (int k = 0; k <= steps; ++k) r.times(k) = problem_.time_of_step(k);
  r.states = Eigen::MatrixXd::Constant(nx, steps + 1, std::numeric_limits<double>::quiet_NaN());
  r.inputs = Eigen::MatrixXd::Constant(nu, steps + 1, std::numeric_limits<double>::quiet_NaN());
  r.summary.steps.reserve(steps + 1);
  const auto fail = [&](int step, std::string reason) {
    r.failed = true;
    r.failed_step = step;
    r.failure = std::move(reason);
    if (step >= 0) {
      r.states.rightCols(steps + 1 - step).setConstant(std::numeric_limits<double>::quiet_NaN());
      r.inputs.rightCols(steps + 1 - step).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  };
  try {
    r.terminal = design_terminal(*model_, theta, problem_);
  } catch (const std::exception& e) {
    fail(0, std::string("terminal design failed: ") + e.what());
    return r;
  }
  controller_.reset(theta, r.terminal);
  Eigen::VectorXd x = problem_.initial_state;
  for (int k = 0; k <= steps; ++k) {
    r.states.col(k) = x;
    try {
      const MpcStepStats stats = controller_.solve(k, r.times(k), x);
      r.summary.steps.push_back(stats);
      if (!stats.converged) {
        fail(k, "MPC solve failed at t = " + std::to_string(r.times(k)) + " (" + stats.message +
                    ", constraint violation " + std::to_string(stats.violation) + ")");
        return r;
      }
      r.inputs.col(k) = controller_.first_input();
      if (k < steps) plant_.advance(x, r.inputs.col(k), theta, problem_.sample_time);
    } catch (const std::exception& e) {
      fail(k, std::string("at t = ") + std::to_string(r.times(k)) + ": " + e.what());
      return r;
    }
  }
  return r;
}

}  // namespace hps::mpc
