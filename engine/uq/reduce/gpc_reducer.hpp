#pragma once

#include "hps/chaos/polynomial_basis.hpp"
#include "hps/uq/reduce/block_state.hpp"
#include "hps/uq/study/result.hpp"

namespace hps::uq {

// The gPC projection a_k(t) = Σ_i y_i(t) Φ_k(ξ_i) β_i from the reduction of
// a whole study (the root of the merge tree), which holds every node in
// sample-index order: the sum runs in that order, so the coefficients are
// those of chaos::project over the grid, whatever the blocks. A failed node
// cannot be dropped from a quadrature: its NaN values poison the
// coefficients from its failed instant on, and every moment is marked
// invalid (NaN) from the earliest such instant. All nodes' values also feed
// the error estimate of the mean and variance. The node records stay in the
// Result (the terminal-set figure uses them), their trajectories only when
// `keep_samples`. The projection, higher moments and error estimate run on
// `threads` threads, blocks of outputs apart, with the same bits on any
// number.
void finish_gpc(const chaos::PolynomialBasis& basis, const chaos::PolynomialBasis& resolved, BlockState&& root,
                bool keep_samples, int threads, Result& result);

}  // namespace hps::uq
