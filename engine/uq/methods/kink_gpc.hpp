#pragma once

// The gPC study that splits the germ where the closed loop has kinks
// (`[study.gpc] kinks = true`, `hps run --kinks`) with one or two parameters,
// normal germs only; with more, engine/uq/methods/kink_regression.hpp.
//
//  1. A pilot (pilot_grid below): by default the 2^d corners ξ_i = ±√2.
//  2. From the pilot's inputs, the switch of an input bound whose step
//     depends on θ, its direction n in the germ and the cuts n·ξ = c_k where
//     the switch passes step k (engine/uq/methods/kink_detection.hpp).
//  3. The multi-element grid cut there (engine/chaos/element_grid.hpp):
//     points_along Gauss points of the truncated normals over the slabs,
//     points_across Gauss–Hermite points in each other direction.
//
// The reported mean and variance are that grid's quadrature, their errors
// the slab-by-slab spectral estimate plus the closed loops' resolution; the
// expansion (surrogate, Sobol indices, skewness, kurtosis) is the order-p
// total-degree projection over the same grid. The pilot runs count as
// closed loops but do not enter the moments. No kink in the pilot: one slab,
// a plain Gauss tensor grid of points_along × points_across, and the report
// says so. Runs in one process (no shards, no checkpoints); the same bits for
// any thread count.

#include <Eigen/Core>

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// The pilot's germ points (dim × runs). PilotKind::Corners: the 2^d corners
// ξ_i = ±√2 (for one parameter also ξ = 0, so that the linear fit of the
// switch time keeps a residual). ±√2 gives each coordinate the mean square
// of the 3-point Gauss–Hermite nodes (0, ±√3), so the fit sees the switch
// over the spread a 3 × 3 Gauss pilot does, with 4 runs instead of 9 for two
// parameters (the cuts both find: BENCHMARKS.md, "Measurements moved out of
// code comments"). PilotKind::Gauss: the tensor Gauss–Hermite grid of
// pilot_points per parameter.
Eigen::MatrixXd pilot_grid(const GpcOptions& options, int dim);

// Called by run() for gPC by GpcAlgorithm::KinkSplit (options validated).
Result run_kink_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary);

// How many of points_along each slab gets: at least 2 (a slab with one point
// has no spectrum to estimate its error from), the rest in proportion to the
// square root of the slab's mass. points_along is raised to 2 per slab if
// lower.
std::vector<int> points_per_slab(const std::vector<double>& masses, int points_along);

}  // namespace hps::uq
