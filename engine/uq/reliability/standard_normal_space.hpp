#pragma once

// The estimators move in the standard-normal space z of the germs: each
// germ is the image of one independent N(0, 1) coordinate through its CDF,
// ξ = F_ξ⁻¹(Φ(z)) (the identity for a Hermite germ), so Gaussian proposals,
// design points and biasing densities are the same whatever the parameters'
// distributions.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "hps/chaos/germ.hpp"

namespace hps::uq::reliability {

// ξ for one standard-normal coordinate. Only a non-Hermite germ goes
// through Φ(z), whose rounding near 1 moves a bounded or exponential germ by
// far less than the estimators resolve.
double germ_from_standard_normal(const chaos::Germ& germ, double z);
Eigen::VectorXd germs_from_standard_normal(const std::vector<chaos::Germ>& germs,
                                           const Eigen::Ref<const Eigen::VectorXd>& z);

// log φ_d(z) of the d-dimensional standard normal.
double log_standard_normal_density(const Eigen::Ref<const Eigen::VectorXd>& z);

}  // namespace hps::uq::reliability

namespace hps::uq::reliability {

// The random streams of the estimators: point `index` of stream family
// `family` (Monte Carlo, a level's chain, importance sampling) at `level`,
// a pure function of (seed, family, level, index), so that which thread
// evaluates what never matters.
enum class StreamFamily : std::uint64_t { MonteCarlo = 1, Chain = 2, Importance = 3, Surrogate = 4 };
std::mt19937_64 stream_generator(std::uint64_t seed, StreamFamily family, std::uint64_t level, std::uint64_t index);

// One N(0, 1) draw: the normal quantile of a 53-bit uniform in (0, 1).
double standard_normal_draw(std::mt19937_64& rng);
Eigen::VectorXd standard_normal_point(std::mt19937_64& rng, int dimension);

}  // namespace hps::uq::reliability
