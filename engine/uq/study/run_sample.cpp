#include "hps/uq/study/run_sample.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <sys/resource.h>

namespace hps::uq {

SampleResult run_sample(mpc::ClosedLoop& loop, const Sample& sample) {
  SampleResult out;
  out.index = sample.index;
  out.xi = sample.xi;
  out.theta = sample.theta;
  out.weight = sample.weight;
  const auto start = std::chrono::steady_clock::now();
  const mpc::ClosedLoopResult r = loop.run(sample.theta);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (r.watched.size() == 0) {
    out.values.resize(r.states.rows() + r.inputs.rows(), r.times.size());
    out.values << r.states, r.inputs;
  } else {
    // A finite filler where nothing of an interval is watched, so that a gPC
    // fit sees a value; the event's margin skips those instants.
    const int i = loop.watch().state;
    Eigen::RowVectorXd watched = r.watched.transpose();
    for (Eigen::Index k = 0; k < watched.size(); ++k) {
      if (std::isnan(watched(k))) watched(k) = r.states(i, k);
    }
    out.values.resize(r.states.rows() + r.inputs.rows() + 1, r.times.size());
    out.values << r.states, r.inputs, watched;
    out.watched_times = r.watched_times;
  }
  out.failed = r.failed;
  out.failed_step = r.failed_step;
  out.failure = r.failure;
  if (!out.failed && !out.values.allFinite()) {
    out.failed = true;
    out.failure = "non-finite values in the closed loop";
    for (Eigen::Index k = 0; k < out.values.cols(); ++k) {
      if (!out.values.col(k).allFinite()) {
        out.failed_step = static_cast<int>(k);
        break;
      }
    }
  }
  out.solves = r.summary.solves();
  out.retries = r.summary.retries();
  out.fallbacks = r.summary.fallbacks();
  out.total_iterations = r.summary.total_iterations();
  out.max_iterations = r.summary.max_iterations();
  for (const mpc::MpcStepStats& step : r.summary.steps) {
    if (!step.retried && !step.fell_back) continue;
    out.first_trouble = "step " + std::to_string(step.step) + " (t = " + std::to_string(step.time) + ") " +
                        (step.fell_back ? "fell back to SLSQP" : "was retried cold") + ": " + step.message;
    break;
  }
  out.terminal_p = r.terminal.p;
  out.terminal_level = r.terminal.level;
  out.terminal_max_level = r.terminal.max_level;
  return out;
}

// Per quantity, max over time of |a − b|; empty if either has a NaN.
Eigen::VectorXd largest_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (!a.allFinite() || !b.allFinite() || a.rows() != b.rows() || a.cols() != b.cols()) return {};
  return (a - b).cwiseAbs().rowwise().maxCoeff();
}

SampleResult run_sample_safely(mpc::ClosedLoop& loop, const Sample& sample, int quantities, int instants) {
  try {
    return run_sample(loop, sample);
  } catch (const std::exception& e) {
    SampleResult failed;
    failed.index = sample.index;
    failed.xi = sample.xi;
    failed.theta = sample.theta;
    failed.weight = sample.weight;
    failed.values = Eigen::MatrixXd::Constant(quantities, instants, std::numeric_limits<double>::quiet_NaN());
    failed.failed = true;
    failed.failed_step = 0;
    failed.failure = e.what();
    return failed;
  }
}

double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace hps::uq
