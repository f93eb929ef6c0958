#pragma once

// An estimate of how far a quadrature-projected expansion's mean and variance
// are from the true moments, computed from the node values already in hand.
//
// Why not the difference between the expansion and one of lower order: the
// mean is the quadrature Σ_j β_j y_j whatever the order, so an order
// difference says nothing about it, and it is the mean that goes wrong first
// where the output has a kink in θ. What the nodes do tell is the discrete
// spectrum: the grid resolves the polynomials whose products it integrates
// exactly (a tensor Gauss grid of n_i points: degrees < n_i in dimension i;
// a Smolyak grid of level L: total degree ≤ L), and the quadrature's error is
// carried by the part of the function those polynomials resolve worst. The
// estimate is the energy of the upper half of the resolved spectrum,
//
//   mean:     E[y]                         e(f) with f = y
//   variance: e[(y − μ)²] + |Q[(y − μ)²] − σ²_reported|
//   e(f) = min( ‖c[f]‖_S , K ‖c[f]‖_T ),   ‖c‖_X = ( Σ_{α ∈ X} c_α² )^{1/2}
//
// with c_α[f] = Σ_j β_j f(ξ_j) Φ_α(ξ_j), S the resolved α with
// α_i ≥ ⌊(m_i + 1)/2⌋ in some dimension i (m_i the highest resolved degree
// there), T those with α_i ≥ m_i − 1 (the top two degrees) and K = 10. The variance is a quadrature of (y − μ)², whose singularity is
// stronger than y's (a log singularity squared, a kink times |y − μ|), so its
// own spectrum is used; the second term is the variance the reported basis
// leaves out of the quadrature's (the total-degree truncation of a tensor
// grid). Why the upper half and not the last coefficient or two: aliasing damps
// the highest discrete coefficients (for |ξ| the last two fall like n^-3
// while the Gauss error falls like n^-2), so the top alone under-covers as n
// grows; the upper half keeps a stable margin. For a smooth function the
// upper half is dominated by its lowest degree and overstates a geometrically
// small error by orders of magnitude: K times the top two degrees caps it
// there, and K = 10 still lets the upper half through for algebraic spectra
// (it is at most 16 times the top two at kinks up to n = 30). On closed forms
// (|ξ − c|, max(0, ξ − c), -ln(1 − b), smooth functions; Legendre and Hermite)
// it stays above the true error wherever the spectrum has begun to decay; it
// cannot see a function the grid does not resolve at all (cos 2ξ on 4 Hermite
// points). The tests (tests/chaos/test_moment_error.cpp) and
// docs/gpc-error-and-kinks.md hold the numbers.

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/grid.hpp"
#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/polynomial_basis.hpp"
#include "hps/chaos/projection.hpp"

namespace hps::chaos {

// K above: how far the top-two-degree energy is trusted to be exceeded.
inline constexpr double top_energy_factor = 10.0;

struct MomentErrors {
  Eigen::VectorXd mean;      // per output, ≥ 0
  Eigen::VectorXd variance;  // per output, ≥ 0
};

// The polynomials a tensor Gauss grid of points[i] nodes per dimension
// resolves: degree points[i] − 1 in dimension i.
MultiIndexSet resolved_by_tensor_grid(const std::vector<int>& points);
// The polynomials a Smolyak grid of level L (exact to total degree 2L + 1)
// resolves: total degree ≤ L.
MultiIndexSet resolved_by_smolyak_grid(int dim, int level);

// values: Q × M, column j the outputs at grid node j; reported: the expansion
// whose moments are being judged (its mean must be the grid's quadrature of
// the values, as every projection over this grid gives). resolved: the germs
// of the grid and the set from one of the functions above.
MomentErrors estimate_moment_errors(const PolynomialBasis& resolved, const Grid& grid,
                                    const Eigen::Ref<const Eigen::MatrixXd>& values,
                                    const Expansion& reported);
// The same with the resolved set's spectrum over the grid built already (the
// gPC finish estimates blocks of outputs on several threads with one).
MomentErrors estimate_moment_errors(const DiscreteSpectrum& resolved, const Eigen::Ref<const Eigen::MatrixXd>& values,
                                    const Expansion& reported);

}  // namespace hps::chaos
