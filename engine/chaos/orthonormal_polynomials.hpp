#pragma once

// Orthonormal polynomial families of the Wiener–Askey scheme, from their
// three-term recurrences. "Orthonormal" is with respect to the germ's
// probability measure: E[Φ_j(ξ) Φ_k(ξ)] = δ_jk and Φ_0 = 1, so that the
// chaos coefficient a_0 is the mean and Σ_{k≥1} a_k² the variance.
//
// Recurrence (orthonormal form, Gautschi's notation):
//   √b_{n+1} Φ_{n+1}(ξ) = (ξ - a_n) Φ_n(ξ) - √b_n Φ_{n-1}(ξ),  Φ_{-1} = 0, Φ_0 = 1,
// where a_n, b_n are the coefficients of the monic recurrence
//   π_{n+1} = (ξ - a_n) π_n - b_n π_{n-1}, and b_0 = 1 (the measure's mass).

#include <Eigen/Core>

#include "hps/chaos/germ.hpp"

namespace hps::chaos {

// Monic recurrence coefficients a_0..a_{n-1} and b_0..b_{n-1}; the Jacobi
// matrix of an n-point Gauss rule has diagonal a_0..a_{n-1} and off-diagonal
// √b_1..√b_{n-1}.
struct RecurrenceCoefficients {
  Eigen::VectorXd a;
  Eigen::VectorXd b;
};

RecurrenceCoefficients recurrence_coefficients(const Germ& germ, int n);

// One coefficient pair (n ≥ 0), closed forms; cheap enough for a hot loop.
double recurrence_a(const Germ& germ, int n);
double recurrence_b(const Germ& germ, int n);

// Φ_0(ξ) .. Φ_p(ξ) in one pass of the recurrence; out.size() must be p + 1.
// Does not allocate.
void orthonormal_values(const Germ& germ, double xi, int max_degree,
                        Eigen::Ref<Eigen::VectorXd> out);

}  // namespace hps::chaos
