#pragma once

// The mean and variance over the slabs of a split at a switch, from each
// slab's unbiased control-variate estimate, with their standard errors: the
// stratified control variate's answer, and the yardstick of the split at
// kinks' error estimate.
//
// Mean Σ w_k μ_k and variance Σ w_k (σ²_k + (μ_k − μ)²) over the slabs of
// mass w_k. The slabs' closed loops are independent, so their squared
// standard errors add up weighted by w_k². The variance's carry the
// offset's share: with d_k = μ_k − μ, the slab's term of the linearized
// variance is w_k (σ²_k + 2 d_k μ_k), of variance
// w_k² (s.e.(σ²_k)² + 4 d_k² s.e.(μ_k)² + 4 d_k cov(μ_k, σ²_k)).

#include <vector>

#include <Eigen/Core>

#include "hps/chaos/control_variate.hpp"

namespace hps::uq {

struct MixtureMoments {
  // Per output.
  Eigen::VectorXd mean, variance;
};

// The mixture's mean Σ w_k μ_k and variance Σ w_k (σ²_k + (μ_k − μ)²) over
// the slabs of mass masses[k], a negative slab variance (an unbiased
// estimate's noise) taken as 0. Throws std::invalid_argument unless there
// is one mean and one variance of one output count per slab.
MixtureMoments mixture_moments(const std::vector<double>& masses, const std::vector<Eigen::VectorXd>& means,
                               const std::vector<Eigen::VectorXd>& variances);

struct StratifiedMoments {
  // Per output.
  Eigen::VectorXd mean, variance, mean_standard_error, variance_standard_error;
};

// per_slab[k] is the estimate in the slab of mass masses[k] (the masses sum
// to 1), all of one output count. Throws std::invalid_argument otherwise.
StratifiedMoments stratified_moments(const std::vector<double>& masses,
                                     const std::vector<chaos::ControlVariateEstimate>& per_slab);

}  // namespace hps::uq
