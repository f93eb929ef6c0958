#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "hps/chaos/grid.hpp"
#include "hps/chaos/polynomial_basis.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// One point of the parameter space to run a closed loop at.
struct Sample {
  std::int64_t index = 0;
  Eigen::VectorXd xi;     // germ coordinates (gPC) or unit-cube coordinates (MC)
  Eigen::VectorXd theta;  // the model's full parameter vector
  double weight = 0.0;    // quadrature weight β_i (gPC) or 1/M (MC)
};

// The samples of one study. sample(i) is a pure function of i and the plan,
// safe to call from any thread: Monte Carlo draw i comes from a generator
// seeded by (seed, i) alone, so every sample is reproducible on its own and
// nothing depends on which worker draws it.
class SamplePlan {
 public:
  // The collocation nodes of the germs: a tensor or Smolyak grid.
  static SamplePlan gpc(const Scenario& scenario, const GpcOptions& options);
  // Monte Carlo draws: independent (random), Latin hypercube or Sobol.
  static SamplePlan monte_carlo(const Scenario& scenario, const McOptions& options);

  Method method() const { return method_; }
  std::int64_t size() const { return size_; }
  Sample sample(std::int64_t index) const;

  // gPC only: the grid, and the expansion basis the options ask for.
  const chaos::Grid& grid() const { return grid_; }
  const std::optional<chaos::PolynomialBasis>& basis() const { return basis_; }
  // gPC only: the polynomials the grid resolves (its products integrated
  // exactly), for the error estimate (engine/chaos/moment_error.hpp).
  const std::optional<chaos::PolynomialBasis>& resolved_basis() const { return resolved_basis_; }

 private:
  SamplePlan(const Scenario& scenario, Method method) : scenario_(&scenario), method_(method) {}
  Eigen::VectorXd unit_point(std::int64_t index) const;

  const Scenario* scenario_;
  Method method_;
  std::int64_t size_ = 0;
  chaos::Grid grid_;
  std::optional<chaos::PolynomialBasis> basis_, resolved_basis_;
  McOptions mc_;
  // Latin hypercube: per dimension, the stratum of each sample (a seeded
  // permutation; the only part of a plan whose size grows with the samples).
  std::vector<std::vector<std::int64_t>> strata_;
};

// SplitMix64 (Steele, Lea & Flood 2014): mixes (seed, index) into the seed of
// sample index's own generator.
std::uint64_t splitmix64(std::uint64_t x);

// The generator of stream `stream` under `seed`: a 64-bit Mersenne twister
// (its output is fixed by the C++ standard) seeded through SplitMix64.
std::mt19937_64 seeded_generator(std::uint64_t seed, std::uint64_t stream);

// A double in (0, 1) from the top 53 bits of a 64-bit draw: never 0 or 1,
// so every quantile is finite.
double to_unit_interval(std::uint64_t bits);

}  // namespace hps::uq
