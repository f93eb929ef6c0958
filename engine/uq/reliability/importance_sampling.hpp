#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "hps/uq/reliability/limit_state.hpp"
#include "hps/uq/reliability/risk_estimate.hpp"

namespace hps::uq::reliability {

// A Gaussian biasing density N(mean, covariance) on the standard-normal space.
class BiasingDensity {
 public:
  BiasingDensity(Eigen::VectorXd mean, Eigen::MatrixXd covariance);
  static BiasingDensity standard(int dimension);
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  double log_density(const Eigen::Ref<const Eigen::VectorXd>& z) const;
  Eigen::VectorXd draw(std::mt19937_64& rng) const;

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd covariance_, lower_;  // covariance = lower lowerᵀ
  double log_normalisation_ = 0.0;
};

// How the biasing density is found on a cheap limit state (the surrogate):
// the cross-entropy method. Each iteration samples the current density,
// takes the elite_fraction of points with the largest g̃ (or every point with
// g̃ > 0 once there are that many), and refits the Gaussian to them weighted
// by φ/h, until the elite level reaches the event. A last update fits it to
// the event enlarged until the cheap limit state gives it `widening` times
// its probability, so that a surrogate that underestimates P by up to that
// factor still has the true event inside the density's bulk. The final
// density keeps the fit's mean and its covariance with every eigenvalue
// raised to at least 1, so that it is nowhere narrower than the standard
// normal.
struct BiasingOptions {
  std::int64_t samples = 20000;  // surrogate points per iteration
  double elite_fraction = 0.1;
  int max_iterations = 30;
  double widening = 3.0;  // ≥ 1; 1: the surrogate's event itself
  std::uint64_t seed = 1;
};

struct BiasingFit {
  BiasingDensity density = BiasingDensity::standard(1);
  int iterations = 0;
  bool reached_event = false;   // the elites' level reached g̃ > 0
  double probability = 0.0;     // the cheap limit state's own P, by importance sampling on the fit
  // CoV² of one weighted point, E_h[I w²]/P² − 1 on the cheap limit state:
  // n points give a CoV of √(unit_cov2 / n) if the true limit state is alike.
  double unit_cov2 = 0.0;
};

BiasingFit fit_biasing_density(LimitState& cheap, const BiasingOptions& options);

struct ImportanceOptions {
  std::int64_t runs = 2000;
  double confidence = 0.95;
  std::uint64_t seed = 1;
  std::int64_t batch = 1024;  // points per call of the limit state (no effect on the estimate)
  std::int64_t max_recorded_hits = 1000;
};

// P = (1/n) Σ I(g(z_i) > 0) φ(z_i)/h(z_i) with z_i ~ h: unbiased for any h
// that covers the event; CoV from the weighted sample's variance, the
// interval lognormal from the CoV.
RiskEstimate estimate_importance(LimitState& g, const BiasingDensity& h, const ImportanceOptions& options);

}  // namespace hps::uq::reliability
