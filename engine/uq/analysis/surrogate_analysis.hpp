#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// What the gPC surrogate, sampled many times (cheap: a polynomial per
// sample), says beyond the moments: quantiles over time, the probability of
// touching each bound, and actuator sizing.
struct SurrogateOptions {
  std::int64_t samples = 100000;
  std::uint64_t seed = 1;
  std::vector<double> levels{0.001, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 0.999};
  // P(max_t |q(t)| ≤ size) for the sizing answer.
  double sizing_probability = 0.999;
  // A value within this fraction of a quantity's bound range of a bound
  // touches it: the surrogate is smooth where the true response saturates
  // exactly at the bound, so an exact comparison would miss saturation.
  double touch_tolerance = 1e-3;
  // Inputs are clipped to their box: a closed-loop input never leaves it, but
  // the smooth surrogate overshoots where the true response saturates.
  bool clip_inputs = true;
  // Worker threads (0: all cores). The result does not depend on it.
  int threads = 0;
};

struct SurrogateAnalysis {
  std::int64_t samples = 0;
  std::vector<double> levels;
  std::vector<Eigen::MatrixXd> quantiles;       // per level: quantities × instants
  Eigen::VectorXd lower_bound, upper_bound;     // per quantity (states: deviation coordinates)
  Eigen::MatrixXd p_touch_lower, p_touch_upper; // quantities × instants
  double sizing_probability = 0.0;
  Eigen::VectorXd peak_size;     // per quantity: U with P(max_t |q(t)| ≤ U) = sizing_probability
  Eigen::VectorXd p_touch_any;   // per quantity: P(the trajectory touches a bound at some instant)
};

// Samples the germs `samples` times (a seeded generator: reproducible), evaluates
// the surrogate trajectory for each and reduces. Instants where the
// expansion is invalid give NaN. Memory: about 8 · samples · (dim · (order +
// 1) + 10 · quantities) bytes, whatever the thread count (the univariate
// polynomials at the samples, the values of 8 instants, and each sample's
// lowest and highest value of each quantity).
SurrogateAnalysis analyze_surrogate(const Scenario& scenario, const Result& result, const SurrogateOptions& options);

}  // namespace hps::uq
