#include "hps/uq/methods/strata_control_variates.hpp"

#include <optional>
#include <stdexcept>

#include "hps/chaos/slab_moments.hpp"
#include "hps/uq/methods/sparse_fit.hpp"

namespace hps::uq {

StrataControlVariates strata_control_variates(const std::vector<Slab>& slabs, const std::vector<SlabSample>& samples,
                                              int quantities, const GpcOptions& options,
                                              const chaos::ParallelFor& parallel_for) {
  if (samples.empty() || samples.size() != slabs.size()) {
    throw std::invalid_argument("strata_control_variates: expected one sample per slab");
  }
  for (const SlabSample& s : samples) {
    if (s.along.size() != s.values.cols() || s.coordinates.cols() != s.values.cols() || s.values.cols() < 3) {
      throw std::invalid_argument(
          "strata_control_variates: expected at least 3 closed loops per slab, each with its n·z");
    }
  }
  const Eigen::Index dim = samples.front().coordinates.rows(), outputs = samples.front().values.rows();
  Eigen::Index total = 0;
  for (const SlabSample& s : samples) total += s.values.cols();
  // Every closed loop in (n·z, ζ): the slabs share n and the basis of ζ.
  Eigen::MatrixXd w(dim, total), y(outputs, total);
  Eigen::Index column = 0;
  for (const SlabSample& s : samples) {
    const Eigen::Index m = s.values.cols();
    w.block(0, column, 1, m) = s.along.transpose();
    w.block(1, column, dim - 1, m) = s.coordinates.bottomRows(dim - 1);
    y.middleCols(column, m) = s.values;
    column += m;
  }
  const std::vector<chaos::Germ> germs(static_cast<std::size_t>(dim), chaos::Germ::hermite());
  const auto columns_of_fold = [&](int k, bool in) {
    std::vector<Eigen::Index> members;
    for (Eigen::Index j = 0; j < total; ++j) {
      if ((j % kCrossFitFolds == k) == in) members.push_back(j);
    }
    return members;
  };
  const auto gather = [](const Eigen::MatrixXd& x, const std::vector<Eigen::Index>& members) {
    Eigen::MatrixXd out(x.rows(), static_cast<Eigen::Index>(members.size()));
    for (std::size_t m = 0; m < members.size(); ++m) out.col(static_cast<Eigen::Index>(m)) = x.col(members[m]);
    return out;
  };
  std::vector<std::optional<chaos::Expansion>> folds(kCrossFitFolds);
  std::optional<chaos::SparseExpansionFit> every_run;
  parallel_for(kCrossFitFolds + 1, [&](int k) {
    if (k == kCrossFitFolds) {
      every_run = fit_surrogate(germs, w, y, quantities, options, parallel_for);
      return;
    }
    const std::vector<Eigen::Index> others = columns_of_fold(k, false);
    folds[static_cast<std::size_t>(k)] =
        fit_surrogate(germs, gather(w, others), gather(y, others), quantities, options, parallel_for).expansion;
  });
  // Every run's held-out prediction.
  Eigen::MatrixXd predicted(outputs, total);
  for (int k = 0; k < kCrossFitFolds; ++k) {
    const std::vector<Eigen::Index> members = columns_of_fold(k, true);
    const Eigen::MatrixXd p = folds[static_cast<std::size_t>(k)]->evaluate_batch(gather(w, members));
    for (std::size_t m = 0; m < members.size(); ++m) predicted.col(members[m]) = p.col(static_cast<Eigen::Index>(m));
  }
  // Per slab, the controls f̂ − E f̂ and (f̂ − c)² − E (f̂ − c)² with the
  // slab's expectations of the run's fold surrogate.
  std::vector<chaos::ControlVariateEstimate> out;
  Eigen::Index first = 0;
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Eigen::MatrixXd& values = samples[s].values;
    const Eigen::Index m = values.cols();
    const Eigen::VectorXd c = values.rowwise().mean();
    std::vector<chaos::SlabMoments> exact;
    for (const std::optional<chaos::Expansion>& fold : folds) {
      exact.push_back(chaos::slab_moments(*fold, slabs[s].lower, slabs[s].upper, c));
    }
    Eigen::MatrixXd control(outputs, m), second_control(outputs, m);
    for (Eigen::Index j = 0; j < m; ++j) {
      const chaos::SlabMoments& e = exact[static_cast<std::size_t>((first + j) % kCrossFitFolds)];
      const auto p = predicted.col(first + j);
      control.col(j) = p - e.mean;
      second_control.col(j) = (p - c).array().square().matrix() - e.centred_second_moment;
    }
    out.push_back(chaos::control_variate_moments(values, control, second_control));
    first += m;
  }
  return {std::move(out), std::move(*every_run)};
}

}  // namespace hps::uq
