#pragma once

// The sparse polynomial chaos of a study's closed loops, one choice of terms
// per quantity shared by its instants (engine/chaos/sparse_expansion.hpp),
// and the moments it gives as a cross-fitted control variate
// (engine/chaos/control_variate.hpp). Sparse-regression gPC reports the
// expansion's moments and takes its error estimate from the control
// variate; Monte Carlo with a control variate reports the control variate's.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hps/chaos/control_variate.hpp"
#include "hps/chaos/germ.hpp"
#include "hps/chaos/sparse_expansion.hpp"
#include "hps/uq/study/run_options.hpp"
#include "hps/uq/study/run_summary.hpp"

namespace hps::uq {

struct SparseStudyFit {
  chaos::SparseExpansionFit fit;         // on every run
  chaos::ControlVariateEstimate moments;  // per output, cross-fitted
};

// The folds of the cross-fitting: run n is in fold n mod kFolds.
inline constexpr int kCrossFitFolds = 5;

// xi: dim × N germ points of the runs that did not fail, values: Q × N with
// output q + quantities·k quantity q at instant k. The surrogate of fold k
// is a whole fit without fold k, its terms chosen again: a surrogate whose
// terms were chosen on every run follows fold k's runs too, and the control
// variate's standard errors then come out several times too small
// (BENCHMARKS.md, "Unseen many-parameter variants").
SparseStudyFit fit_closed_loops(const std::vector<chaos::Germ>& germs, const Eigen::MatrixXd& xi,
                                const Eigen::MatrixXd& values, int quantities, const GpcOptions& options,
                                const chaos::ParallelFor& parallel_for);

// The expansion alone, where no moments are taken from the control variate
// (the split at kinks' surrogate of every run): the same terms and
// coefficients as fit_closed_loops' `fit`, without the five refits.
chaos::SparseExpansionFit fit_surrogate(const std::vector<chaos::Germ>& germs, const Eigen::MatrixXd& xi,
                                        const Eigen::MatrixXd& values, int quantities, const GpcOptions& options,
                                        const chaos::ParallelFor& parallel_for);

// A ParallelFor on `threads` oneTBB workers (at least one), for the fits.
chaos::ParallelFor parallel_for_on_threads(int threads);

// The fit per quantity, for the summary.
std::vector<RunSummary::SparseFit> sparse_fit_report(const chaos::SparseExpansionFit& fit, const std::vector<std::string>& names);

}  // namespace hps::uq
