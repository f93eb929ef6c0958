#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Dense>

namespace hps::uq {

// What one sample's closed loop produced, as the reducers consume it.
struct SampleResult {
  std::int64_t index = 0;
  Eigen::VectorXd xi, theta;
  double weight = 0.0;
  // quantities × instants: states (deviation) then inputs, at t_k = kΔt.
  // NaN from the failed instant on when the sample failed. With the MPC
  // options' plant watch, one more row: the watched state's extremum over
  // [t_{k−1}, t_k] (ClosedLoopResult::watched), x(t_k) where none of the
  // interval is watched; watched_times holds where each extremum is.
  Eigen::MatrixXd values;
  Eigen::VectorXd watched_times;

  bool failed = false;
  int failed_step = -1;
  std::string failure;

  // Solver statistics of the loop.
  int solves = 0;
  int retries = 0;
  int fallbacks = 0;  // SQP steps solved by SLSQP instead
  int total_iterations = 0;
  int max_iterations = 0;
  double seconds = 0.0;  // wall time of this closed loop on its worker
  // The first step that was retried or fell back, and why ("" if none).
  std::string first_trouble;

  // A noise probe (the first RunOptions::noise_probes samples): per quantity,
  // max over time of |this loop − the reference solver's loop|; empty for
  // other samples and when either loop failed.
  Eigen::VectorXd probe_difference;

  // The terminal design of this θ, for reports and the terminal-set figure.
  Eigen::MatrixXd terminal_p;
  double terminal_level = 0.0;
  double terminal_max_level = 0.0;
};

// A closed loop a fit can use: it ran to the end and every value is finite.
inline bool completed_finite(const SampleResult& r) { return !r.failed && r.values.allFinite(); }

}  // namespace hps::uq
