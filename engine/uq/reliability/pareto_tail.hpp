#pragma once

// How heavy the tail of a sample of positive values is: the shape k of the
// generalized Pareto distribution fitted to its largest values, as Pareto
// smoothed importance sampling diagnoses importance weights (Vehtari,
// Simpson, Gelman, Yao & Gabry, JMLR 25, 2024). For weights, k < 0.5 means a
// finite variance, so the sample's CoV can be trusted; 0.5 ≤ k < 0.7 an
// infinite variance but a mean that still converges at a usable rate;
// k ≥ 0.7 a mean too unreliable for any interval from the sample's own
// spread: the few weights that would dominate it have not been drawn yet.

#include <vector>

namespace hps::uq::reliability {

// k̂ of the M = ⌊min(n / 5, 3√n)⌋ largest of the n values, as exceedances
// over the next largest one: Zhang & Stephens' (Technometrics 51, 2009)
// estimate, shrunk towards 0.5 by ten pseudo-observations as PSIS does. NaN
// for fewer than 25 values (M < 5) or a tail of equal values. Throws
// std::invalid_argument for a value that is not finite and positive.
double pareto_tail_shape(std::vector<double> values);

// The k̂ from which importance weights' own spread no longer bounds the error.
inline constexpr double kUnreliableParetoShape = 0.7;

}  // namespace hps::uq::reliability
