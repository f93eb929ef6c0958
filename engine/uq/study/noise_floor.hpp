#pragma once

#include <string>

#include <Eigen/Dense>

#include "hps/mpc/mpc_options.hpp"
#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// How accurately a study's closed loops are computed. Every solve stops at a
// tolerance, so every trajectory carries a small termination error; where the
// spread between samples is of that size, the variance is solver noise and
// the shape statistics (skewness, kurtosis, Sobol indices) mean nothing.
// hps measures that error instead of assuming it: the first few samples of a
// study (RunOptions::noise_probes) are solved a second time by a reference
// much tighter than the configured solver, and the largest difference over
// time, per quantity, is the measured error of that run.
struct NoiseFloor {
  // Per quantity: the spread below which a moment is reported as solver
  // noise (Result::resolution).
  Eigen::VectorXd resolution;
  std::string source;  // how the resolution was found, for reports
};

// The reference solver of the probes: the SQP without the SLSQP fallback,
// its KKT tolerances 100× tighter than the configured SQP's (not below
// 1e-13, where rounding of the scaled NLP dominates).
mpc::MpcOptions noise_reference_options(const mpc::MpcOptions& configured);

// resolution = max(safety × measured, rounding floor) per quantity, scaled
// by the quantity's characteristic size for the floor; without a successful
// probe, a floor from the configured solver's typical accuracy (a fixed
// fraction of the scale per solver, noise_floor.cpp; what it rests on:
// BENCHMARKS.md, "Measurements moved out of code comments").
NoiseFloor noise_floor(const Scenario& scenario, const Eigen::VectorXd& measured, int probes);

// Gives a finished study's result its resolution (masking the shape
// statistics below it, adding it to the gPC error estimates) and records
// the floor and the masked instants in its summary.
void apply_noise_floor(const NoiseFloor& floor, Result& result, RunSummary& summary);

// The factor between the measured error and the resolution: the probes are a
// few samples, and other θ may converge less tightly. With 10, a variance at
// the resolution is biased by solver noise by at most 1 %.
inline constexpr double kNoiseSafetyFactor = 10.0;
// Below this fraction of a quantity's scale the plant integrator (1e-12 per
// interval) and the rounding of the scaled NLP dominate any solver error.
inline constexpr double kRoundingResolution = 1e-9;

}  // namespace hps::uq
