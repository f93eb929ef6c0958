#pragma once

// Gauss rules of the standard normal restricted to an interval [lower, upper]
// (either end may be infinite): the 1-D rules of one element of a
// multi-element expansion (engine/chaos/kink_split.hpp), whose elements cut
// the normal germ where the closed loop has a kink. No closed form gives the
// recurrence of a truncated normal, so it comes from the discretized
// Stieltjes procedure (Gautschi) on a 200-point Gauss–Legendre rule of the
// interval (cut at ±12, beyond which the density is below 1e-31) weighted
// by the density: the density is smooth there, so the discretization is
// exact to rounding for the degrees an element needs (≤ 30).

#include <Eigen/Core>

#include "hps/chaos/orthonormal_polynomials.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {

struct TruncatedNormalRule {
  QuadratureRule rule;                  // weights sum to 1 (the truncated measure)
  RecurrenceCoefficients recurrence;    // monic a_k, b_k, k < points (b_0 = 1)
  double mass = 0;                      // P(lower ≤ ξ ≤ upper) for ξ ~ N(0, 1)
};

// points in [1, 30]; lower < upper; the interval must carry mass > 1e-300.
TruncatedNormalRule truncated_normal_rule(double lower, double upper, int points);

// Φ_0(x) .. Φ_p(x), orthonormal against the measure of `recurrence`
// (p < recurrence.b.size()); out.size() must be p + 1.
void orthonormal_values(const RecurrenceCoefficients& recurrence, double x, int max_degree,
                        Eigen::Ref<Eigen::VectorXd> out);

// P(lower ≤ ξ ≤ upper) for the standard normal, from the tail in which the
// difference does not cancel.
double standard_normal_mass(double lower, double upper);

}  // namespace hps::chaos
