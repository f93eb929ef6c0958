#pragma once

// A sparse polynomial chaos expansion of many outputs fitted to runs at any
// design: the outputs fall into groups (the instants of one quantity), each
// group chooses its own terms by sparse regression (sparse_regression.hpp)
// on the principal components of its outputs, and the expansion holds the
// union of the groups' terms (a group's coefficient is zero on a term it did
// not choose).
//
// Within a group each output is first divided by its own spread (floored at
// a share of the group's largest), so that an instant of small variance is
// fitted as carefully, relative to its spread, as the instant of largest
// variance; the principal components then capture the trajectories' shapes
// in a few scores, which is what makes one choice for 100+ instants cheap.
//
// The candidate basis is the hyperbolic cross (Σ α_i^q)^{1/q} ≤ p of the
// germs' orthonormal polynomials; the degree p grows from 1 while the
// corrected leave-one-out error falls (Blatman & Sudret's degree-adaptive
// scheme).

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "hps/chaos/expansion.hpp"
#include "hps/chaos/germ.hpp"
#include "hps/chaos/sparse_regression.hpp"

namespace hps::chaos {

// Runs body(0), ..., body(n − 1), in any order and possibly at once; each
// call writes only its own results. The caller's threads (the study's), or
// one after the other when empty.
using ParallelFor = std::function<void(int n, const std::function<void(int)>& body)>;

struct SparseExpansionOptions {
  int max_degree = 6;          // the largest p tried
  double q = 0.75;             // hyperbolic-cross exponent, 0 < q ≤ 1
  int max_candidates = 4000;   // a degree whose candidate set is larger is not tried
  // Principal components kept per group: enough for this share of the
  // scaled outputs' variance, at most max_components.
  double retained_variance = 1.0 - 1e-6;
  int max_components = 30;
  // An output's spread is floored at this share of its group's largest.
  double spread_floor = 1e-2;
  SparseRegressionOptions regression;
  // The groups are fitted independently: by this, when set. The result does
  // not depend on it.
  ParallelFor parallel_for;
};

struct SparseGroupFit {
  int degree = 0;             // the p whose candidates won
  int components = 0;         // principal components the choice used
  double loo_error = 1.0;     // corrected leave-one-out error (relative)
  std::vector<int> terms;     // rows of the expansion's basis this group uses
};

struct SparseExpansionFit {
  Expansion expansion;
  std::vector<SparseGroupFit> groups;
};

// xi: dim × N germ points of the runs; values: Q × N (column n the outputs of
// run n); group[o] in [0, G) the group of output o. Throws
// std::invalid_argument for mismatched sizes, bad options, or non-finite
// values.
SparseExpansionFit fit_sparse_expansion(const std::vector<Germ>& germs, const Eigen::MatrixXd& xi,
                                        const Eigen::MatrixXd& values, const std::vector<int>& group,
                                        const SparseExpansionOptions& options = {});

}  // namespace hps::chaos
