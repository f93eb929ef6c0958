#pragma once

// The mean and second moment of an expansion's outputs when its first germ,
// a standard normal (Hermite), is restricted to lower < ξ_0 ≤ upper and the
// others keep their own measures: a global surrogate's expectations in one
// slab of a split at a switch (engine/uq/methods/stratified_control_variate.hpp).
//
// Across the slab the other germs are orthonormal as everywhere, so only
// terms that differ in ξ_0 alone meet in the second moment. Along it a
// Gauss rule of the truncated normal (truncated_normal_rule.hpp) with
// max degree + 1 points integrates every product of two terms exactly.

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"

namespace hps::chaos {

struct SlabMoments {
  // Per output: E f̂ and E (f̂ − centre)² in the slab.
  Eigen::VectorXd mean, centred_second_moment;
};

// centre: one value per output (a shift against rounding: the second moment
// is about it). Throws std::invalid_argument unless germ 0 is Hermite,
// lower < upper and centre has one value per output.
SlabMoments slab_moments(const Expansion& expansion, double lower, double upper, const Eigen::VectorXd& centre);

}  // namespace hps::chaos
