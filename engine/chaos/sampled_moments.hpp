#pragma once

// Skewness and kurtosis of an expansion from its values at quasi-random
// points, for bases in many dimensions, where a rule exact for the
// surrogate's fourth power (fourth_power_quadrature.hpp) would need more
// nodes than the study has memory for.

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/sparse_expansion.hpp"

namespace hps::chaos {

// Enough points that the skewness and kurtosis carry little sampling error
// beside an expansion's own.
inline constexpr int kSampledMomentPoints = 1 << 13;

// The expansion at the first `samples` points of the Sobol sequence (Boost's,
// which starts at the centre), mapped by each germ's quantile,
// in chunks, so memory grows with the outputs, not with the samples; the
// chunks by `parallel_for` when set, their sums added in chunk order (the
// result does not depend on it).
// HigherMoments::quadrature_nodes is the sample count; outputs of zero
// variance to rounding get NaN. Throws std::invalid_argument unless
// 2 ≤ samples ≤ 2^24.
HigherMoments sampled_higher_moments(const Expansion& expansion, int samples, const ParallelFor& parallel_for = {});

}  // namespace hps::chaos
