#include "hps/mpc/closed_loop.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

namespace hps::mpc {

ClosedLoop::ClosedLoop(std::shared_ptr<const Model> model, const MpcProblem& problem, const MpcOptions& options)
    : model_(model),
      problem_(problem),
      controller_(model, problem, options),
      plant_(model, options.plant_tolerance),
      watch_(options.plant_watch) {
  // The controller has validated the problem and the options before it sized anything.
  if (watch_.state >= model_->nx()) throw std::invalid_argument("ClosedLoop: the plant watch's state is not a state");
}

ClosedLoopResult ClosedLoop::run(const Eigen::VectorXd& theta) {
  const int steps = problem_.steps();
  const int nx = model_->nx(), nu = model_->nu();
  ClosedLoopResult r;
  r.times.resize(steps + 1);
  for (int k = 0; k <= steps; ++k) r.times(k) = problem_.time_of_step(k);
  r.states = Eigen::MatrixXd::Constant(nx, steps + 1, std::numeric_limits<double>::quiet_NaN());
  r.inputs = Eigen::MatrixXd::Constant(nu, steps + 1, std::numeric_limits<double>::quiet_NaN());
  r.summary.steps.reserve(steps + 1);
  if (watch_.active()) {
    r.watched = Eigen::VectorXd::Constant(steps + 1, std::numeric_limits<double>::quiet_NaN());
    r.watched_times = r.watched;
  }
  const auto fail = [&](int step, std::string reason) {
    r.failed = true;
    r.failed_step = step;
    r.failure = std::move(reason);
    if (step >= 0) {
      r.states.rightCols(steps + 1 - step).setConstant(std::numeric_limits<double>::quiet_NaN());
      r.inputs.rightCols(steps + 1 - step).setConstant(std::numeric_limits<double>::quiet_NaN());
      if (watch_.active()) {
        r.watched.tail(steps + 1 - step).setConstant(std::numeric_limits<double>::quiet_NaN());
        r.watched_times.tail(steps + 1 - step).setConstant(std::numeric_limits<double>::quiet_NaN());
      }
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
  if (watch_.active() && r.times(0) >= watch_.from && r.times(0) <= watch_.to) {
    r.watched(0) = x(watch_.state);
    r.watched_times(0) = r.times(0);
  }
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
      // An interval outside the watch's range needs no watching (the state
      // reached is the same bits either way).
      const bool watched = k < steps && watch_.active() &&
                           std::max(watch_.from, r.times(k)) <= std::min(watch_.to, r.times(k + 1));
      if (k < steps && !watched) {
        plant_.advance(x, r.inputs.col(k), theta, problem_.sample_time);
      } else if (k < steps) {
        const WatchedExtremum e =
            plant_.advance_watching(x, r.inputs.col(k), theta, problem_.sample_time, r.times(k), r.times(k + 1), watch_);
        r.watched(k + 1) = e.value;
        r.watched_times(k + 1) = e.time;
      }
    } catch (const std::exception& e) {
      fail(k, std::string("at t = ") + std::to_string(r.times(k)) + ": " + e.what());
      return r;
    }
  }
  return r;
}

}  // namespace hps::mpc
