#pragma once

// Sobol indices by Monte Carlo, assuming nothing of the function: the
// pick-freeze design of Saltelli (2002). Two independent samples A and B of
// N points each, and for every input i the matrix A_B^i, A with its column i
// taken from B; N(d + 2) evaluations in all. Per output, with V the variance
// of the 2N values of A and B:
//   first order (Saltelli et al. 2010)  S_i  = mean_j (f(B)_j − m) (f(A_B^i)_j − f(A)_j) / V
//   total (Jansen 1999)                 ST_i = mean_j (f(A)_j − f(A_B^i)_j)² / (2V)
// (m the mean of A and B: centring makes the estimate invariant to a shift of
// the output and changes it by O(1/N) only), and their confidence intervals
// by the percentile bootstrap over the N rows j (a row's d + 2 values are
// resampled together; one set of resamples for every output, so the
// intervals do not depend on how outputs are split).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hps/chaos/sparse_expansion.hpp"

namespace hps::chaos {

struct PickFreezeOptions {
  int bootstrap_resamples = 200;
  double confidence = 0.95;
  std::uint64_t seed = 1;  // the resamples' stream
  // Outputs are independent: by this, when set. The result does not depend on it.
  ParallelFor parallel_for;
};

struct PickFreezeSobol {
  // outputs × inputs; NaN where the output's variance is zero to rounding.
  Eigen::MatrixXd first, total;
  Eigen::MatrixXd first_low, first_high, total_low, total_high;
};

// f_a, f_b: outputs × N; f_ab[i]: outputs × N, the values at A_B^i. Throws
// std::invalid_argument for mismatched sizes, N < 2, or settings out of range.
PickFreezeSobol pick_freeze_sobol(const Eigen::MatrixXd& f_a, const Eigen::MatrixXd& f_b,
                                  const std::vector<Eigen::MatrixXd>& f_ab, const PickFreezeOptions& options = {});

}  // namespace hps::chaos
