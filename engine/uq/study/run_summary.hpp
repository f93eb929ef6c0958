#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hps/uq/study/run_options.hpp"

namespace hps::uq {

// What happened in a study (Ceres' Solver::Summary in spirit).
struct RunSummary {
  Method method = Method::Gpc;
  std::string solver;
  std::int64_t samples = 0;
  std::int64_t failed_samples = 0;
  int threads = 0;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;
  // A resumed study ran in parts (1: in one go); the times above are this
  // part's, these of all parts (the checkpoint carries the earlier ones).
  int parts = 1;
  double all_parts_wall_seconds = 0.0;
  double all_parts_cpu_seconds = 0.0;
  // MPC solves over all samples.
  std::int64_t solves = 0;
  std::int64_t retries = 0;
  std::int64_t fallbacks = 0;  // SQP steps that SLSQP solved instead
  double mean_sqp_iterations = 0.0;  // per solve
  int max_sqp_iterations = 0;
  double mean_sample_seconds = 0.0;  // one closed loop on one worker
  // The terminal level's headroom: a_max(θ) over the samples, and how many
  // samples had a > a_max.
  double min_max_level = 0.0, max_max_level = 0.0;
  std::int64_t samples_level_exceeds_max = 0;
  // gPC: false when a node failed (moments NaN from first_invalid_instant on).
  bool moments_valid = true;
  // The closed loops' accuracy (engine/uq/study/noise_floor.hpp): how it was found,
  // and per quantity the instants whose standard deviation is below it (there
  // the variance is solver noise; skewness, kurtosis and Sobol are NaN).
  std::string noise_floor_source;
  std::vector<std::string> quantities;
  std::vector<double> noise_floor;
  std::vector<int> unresolved_instants;
  int instants = 0;
  // gPC with a tolerance (engine/uq/methods/adaptive_gpc.hpp): why the refinement
  // stopped ("tolerance", "budget", "non-finite", "exhausted"; empty for a
  // fixed grid), and after each step the level index refined, the closed
  // loops run so far and the largest relative estimated error of a mean and
  // of a variance.
  struct RefinementStep {
    std::vector<int> refined;
    std::int64_t runs = 0;
    double mean_estimate = 0.0, variance_estimate = 0.0;
  };
  std::string refinement_stop;
  double tolerance = 0.0;
  std::vector<RefinementStep> refinement;
  // gPC split at kinks (engine/uq/methods/kink_gpc.hpp): the switch the pilot found
  // (input, bound, the fitted switch step at ξ = 0, the direction n), the
  // cuts of n·ξ, the Gauss points per slab and across, the pilot's runs.
  struct KinkReport {
    bool used = false, found = false;
    std::string input, bound;
    double switch_step = 0.0;
    std::vector<double> direction, cuts;
    std::vector<int> points_along;
    int points_across = 0;
    std::int64_t pilot_runs = 0;
    // Many parameters: an axial pilot, and points_along are the closed loops
    // of each slab's sparse regression (engine/uq/methods/kink_regression.hpp),
    // or of each stratum's control variate (stratified_control_variate.hpp).
    bool per_slab_regression = false;
    bool strata_for_control_variate = false;
    // Many parameters, where the pilot finds a switch: each slab's
    // successful closed loops by the step at which they switch (−1: never),
    // and the probability mass whose step is not the one the pilot's fit
    // predicts there (NaN if a slab has no successful run): how far the
    // cuts lie from the switching surface.
    struct StepCount {
      int step = -1;
      int runs = 0;
    };
    std::vector<std::vector<StepCount>> switch_steps;
    double mispredicted_mass = 0.0;
  };
  KinkReport kinks;
  // gPC: the algorithm that ran, and why where hps chose it (Automatic).
  std::string algorithm, algorithm_reason;
  // gPC by sparse regression and Monte Carlo with a control variate: per
  // quantity, the sparse expansion's largest total degree, its terms and
  // corrected leave-one-out error (engine/chaos/sparse_expansion.hpp).
  struct SparseFit {
    std::string quantity;
    int degree = 0, terms = 0, components = 0;
    double loo_error = 0.0;
  };
  std::vector<SparseFit> sparse_fits;
  // Monte Carlo with a control variate: the median over the instants (where
  // the quantity varies) of plain Monte Carlo's variance of the estimator
  // over the control variate's, for the mean and for the variance.
  double mean_variance_reduction = 0.0, variance_variance_reduction = 0.0;
  // Monte Carlo Sobol indices (engine/uq/methods/sobol_mc.hpp): the rows of
  // the pick-freeze design, those whose closed loops all succeeded, and the
  // intervals' bootstrap resamples and confidence.
  std::int64_t sobol_rows = 0, sobol_rows_used = 0;
  int sobol_bootstrap = 0;
  double sobol_confidence = 0.0;

  double samples_per_second() const {
    const double wall = parts > 1 ? all_parts_wall_seconds : wall_seconds;
    return wall > 0 ? samples / wall : 0.0;
  }
  std::string brief_report() const;
  std::string full_report() const;
};

}  // namespace hps::uq
