#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hps/chaos/expansion.hpp"
#include "hps/uq/study/run_options.hpp"

namespace hps::uq {

// A sample whose closed loop failed, kept with what is needed to rerun it.
struct FailedSample {
  std::int64_t index = 0;
  Eigen::VectorXd theta;
  int step = -1;       // the sample instant at which it failed
  double time = 0.0;   // t at that instant
  std::string reason;
};

// Per-sample record (every gPC node; Monte Carlo samples when kept).
struct SampleRecord {
  std::int64_t index = 0;
  Eigen::VectorXd xi, theta;
  double weight = 0.0;
  Eigen::MatrixXd values;  // quantities × instants; empty unless kept
  Eigen::MatrixXd terminal_p;
  double terminal_level = 0.0, terminal_max_level = 0.0;
  bool failed = false;
};

// The statistics of every state and input over time. Matrices are
// quantities × instants; quantities are the model's states (deviation
// coordinates) then its inputs, instants t_k = kΔt, k = 0..K.
struct Result {
  Method method = Method::Gpc;
  std::vector<std::string> quantities;
  std::vector<std::string> parameters;  // the uncertain ones, in germ order
  Eigen::VectorXd times;

  Eigen::MatrixXd mean, variance, skewness, kurtosis;  // kurtosis non-excess; NaN where var ≈ 0

  // Monte Carlo: the samples that entered the statistics, and their spread.
  std::int64_t used_samples = 0;
  Eigen::MatrixXd mean_standard_error, variance_standard_error, minimum, maximum;

  // gPC: the expansion of the whole trajectory (output q + quantities·k is
  // quantity q at instant k), Sobol indices per uncertain parameter, and the
  // first instant from which failed nodes make the moments invalid (NaN), or -1.
  std::optional<chaos::Expansion> expansion;
  std::vector<Eigen::MatrixXd> first_order_sobol, total_sobol;
  // Monte Carlo Sobol indices (McOptions::sobol) come with the bounds of
  // their bootstrap intervals, laid out as the indices; empty otherwise.
  std::vector<Eigen::MatrixXd> first_order_sobol_low, first_order_sobol_high, total_sobol_low, total_sobol_high;
  int first_invalid_instant = -1;
  // gPC: the estimated error of mean and variance (engine/chaos/moment_error.hpp),
  // plus what the closed loops' own accuracy allows (include_resolution_in_errors);
  // empty for Monte Carlo, whose error is its standard error.
  Eigen::MatrixXd mean_error, variance_error;

  // Per quantity: the spread below which the statistics are solver noise,
  // measured for this run (engine/uq/study/noise_floor.hpp). Where the standard
  // deviation is below it, skewness, kurtosis and Sobol indices are NaN;
  // mean and variance are still reported, and RunSummary counts those
  // instants.
  Eigen::VectorXd resolution;
  // Applies that mask; returns, per quantity, how many instants it masked.
  std::vector<int> mask_unresolved();
  // gPC: no moment is more accurate than the closed loops: each node's values
  // are off by up to the resolution r, which moves the mean by up to r and
  // the variance by up to 2σr + r². Added to mean_error and variance_error.
  void include_resolution_in_errors();

  std::vector<FailedSample> failures;
  std::vector<SampleRecord> samples;

  int quantity_count() const { return static_cast<int>(quantities.size()); }
  int instant_count() const { return static_cast<int>(times.size()); }
  int quantity_index(const std::string& name) const;  // -1 if unknown

  // The extremes over time of mean − kσ and mean + kσ of quantity q (the
  // paper's 3σ band), skipping invalid (NaN) instants.
  std::pair<double, double> band_extremes(int q, double k) const;

  // gPC: the surrogate's trajectory (quantities × instants) at germ point xi.
  Eigen::MatrixXd surrogate(const Eigen::Ref<const Eigen::VectorXd>& xi) const;
  // gPC: the surrogate at S germ points (dim × S): row q + quantities·k, column s.
  Eigen::MatrixXd surrogate_batch(const Eigen::Ref<const Eigen::MatrixXd>& xi) const;
};

}  // namespace hps::uq
