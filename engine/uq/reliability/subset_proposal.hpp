#pragma once

// How a subset simulation's Markov chains propose their next state. Both
// proposals leave the standard normal invariant, so a candidate inside the
// level's region g > b_j is the chain's next state and one outside is not.
//
// Component-wise ("modified") Metropolis (Au & Beck 2001): per component
// ẑ_k = z_k + spread·N(0, 1), kept with probability min(1, φ(ẑ_k)/φ(z_k)).
//
// Adaptive conditional sampling (Papaioannou, Betz, Zwirglmaier & Straub
// 2015): the whole point moves, ẑ_k ~ N(ρ_k z_k, σ_k²) with σ_k = min(1,
// λ σ̂_k), ρ_k = √(1 − σ_k²), σ̂_k the standard deviation of the level's
// seeds along k. λ steers the share of candidates inside the region
// towards 0.44: after each step of all chains, log λ += (a − 0.44)/√i with
// a that step's share and i the step's number in the simulation. The
// chains of one step are one batch, so λ follows from the batch's values in
// chain order and is the same on any thread count, rank count or resume.

#include <cstdint>
#include <random>
#include <string>

#include <Eigen/Core>

namespace hps::uq::reliability {

enum class SubsetProposal { ComponentwiseMetropolis, AdaptiveConditional };
const char* subset_proposal_name(SubsetProposal proposal);  // "metropolis", "adaptive-conditional"
// Throws std::invalid_argument for another name.
SubsetProposal parse_subset_proposal(const std::string& name);

class ConditionalSampler {
 public:
  static constexpr double kTargetAcceptance = 0.44;
  static constexpr double kInitialScale = 0.6;

  // Starts a level at its seeds (columns), keeping λ from the level before.
  void start_level(const Eigen::MatrixXd& seeds);
  // A candidate for the state z (every component moves).
  Eigen::VectorXd propose(const Eigen::Ref<const Eigen::VectorXd>& z, std::mt19937_64& rng) const;
  // After one step of all chains: `accepted` of `proposed` candidates were inside.
  void adapt(std::int64_t accepted, std::int64_t proposed);
  double scale() const { return scale_; }

 private:
  Eigen::VectorXd sigma_, rho_;
  Eigen::VectorXd seed_spread_;
  double scale_ = kInitialScale;
  std::int64_t updates_ = 0;
  void set_sigma();
};

// Component-wise Metropolis's candidate for z; *moved says whether any
// component changed (a candidate equal to z needs no evaluation).
Eigen::VectorXd componentwise_metropolis(const Eigen::Ref<const Eigen::VectorXd>& z, double spread,
                                         std::mt19937_64& rng, bool* moved);

}  // namespace hps::uq::reliability
