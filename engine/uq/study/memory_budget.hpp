#pragma once

#include <cstdint>

#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/scenario.hpp"

namespace hps::uq {

// What one study may ask of the memory. The demands that grow with a
// setting (a Latin hypercube design, a tensor grid's node values, kept
// trajectories, the surrogate's samples) are checked against it before they
// are made, and refused with what they would need: a request beyond it is
// far more likely a slip of the keyboard than a study, and a refusal beats
// the system's out-of-memory killer an hour later.
inline constexpr double kMemoryBudgetBytes = 2.0 * 1024 * 1024 * 1024;

// Throws InvalidSetting naming the setting whose demand exceeds the
// budget, what it would need, and what to do instead.
void check_study_memory(const Scenario& scenario, const RunOptions& options);

// The memory of sampling a gPC surrogate `samples` times (surrogate_analysis.hpp):
// per sample its germ, its basis table (`basis_rows` values: Σ_d of the
// largest degree in d plus one) and its values over a block of instants.
double surrogate_memory_bytes(int dimension, int basis_rows, int quantities, std::int64_t samples);
// Throws InvalidSetting with key `key` when that exceeds the budget.
void check_surrogate_memory(const char* key, int dimension, int basis_rows, int quantities, std::int64_t samples);

}  // namespace hps::uq
