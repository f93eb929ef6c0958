#pragma once

// The gPC study refined to a tolerance: a dimension-adaptive sparse grid on
// Leja points (engine/chaos/adaptive_sparse_grid.hpp) whose every node is one
// closed loop. Each refinement step runs only its new nodes, in parallel;
// every closed loop already run stays in the grid (one run per node, never
// repeated). The outputs of one quantity over time share a scale: the
// refinement stops when, for every quantity q and instant t, the estimated
// mean error is ≤ tolerance × max_t σ_q(t) and the variance error ≤
// tolerance × max_t σ²_q(t), or when the next step would exceed max_runs.
//
// The Result's mean and variance are the sparse quadrature's, their errors
// the estimate (twice the surpluses of the active indices, plus what the
// closed loops' own accuracy allows); the expansion is the Leja interpolant
// (surrogate, Sobol indices, skewness, kurtosis). A failed closed loop stops
// the refinement; the grid reported is the one before the failed step, and
// the failure is recorded like any other. Same bits for any thread count.

#include "hps/uq/study/result.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// Called by run() for gPC by GpcAlgorithm::Adaptive, and by a Grid on Leja
// rules (options already validated).
Result run_adaptive_gpc(const Scenario& scenario, const RunOptions& options, RunSummary* summary);

}  // namespace hps::uq
