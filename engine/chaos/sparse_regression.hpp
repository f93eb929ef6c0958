#pragma once

// Sparse polynomial chaos by greedy regression: from N runs at any design
// (random, Latin hypercube, Sobol points, grid nodes), choose the few terms
// of a large candidate basis that explain the runs, by the corrected
// leave-one-out error (Blatman & Sudret 2011).
//
// The terms are chosen by orthogonal least squares, the form of orthogonal
// matching pursuit that adds, at each step, the candidate whose part
// orthogonal to the terms already chosen lowers the residual sum of squares
// most. Several outputs (the instants of one quantity, or their principal
// components) share one choice: the score of a candidate is the decrease of
// the residual summed over the outputs. After each step the residuals of the
// least-squares fit on the chosen terms give the leave-one-out error in
// closed form, e_i / (1 − h_i) with h the hat matrix's diagonal, which the
// correction factor T(m, N) = N / (N − m) · (1 + tr((ΨᵀΨ)⁻¹)) inflates for
// the m terms fitted (Chapelle, Vapnik & Bengio 2002); the step with the
// lowest corrected error wins.

#include <vector>

#include <Eigen/Core>

namespace hps::chaos {

struct SparseRegressionOptions {
  // At most this many terms (the constant included); 0: N / 2.
  int max_terms = 0;
  // Stop when this many steps in a row have not lowered the corrected
  // leave-one-out error: far past its minimum the error only grows.
  int patience = 20;
};

struct SparseSelection {
  // Columns of the candidate matrix, in the order chosen; column 0 (the
  // constant) first. `path` holds every column chosen before the search
  // stopped, `terms` the prefix of it with the lowest corrected error.
  std::vector<int> path, terms;
  // The corrected leave-one-out error of `terms`, relative to the outputs'
  // summed sample variance (0 perfect, 1 no better than the mean).
  double loo_error = 1.0;
  // The corrected error of each prefix of `path` (entry m − 1 for m terms).
  std::vector<double> loo_path;
};

// psi: N × P, the candidate basis at the N runs, column 0 the constant term;
// y: N × K outputs. Throws std::invalid_argument for mismatched sizes, fewer
// than 3 runs, or a non-finite entry.
SparseSelection select_terms(const Eigen::MatrixXd& psi, const Eigen::MatrixXd& y,
                             const SparseRegressionOptions& options = {});

// The least-squares coefficients (|terms| × K) of y on the columns `terms` of
// psi, by Householder QR.
Eigen::MatrixXd least_squares(const Eigen::MatrixXd& psi, const std::vector<int>& terms, const Eigen::MatrixXd& y);

}  // namespace hps::chaos
