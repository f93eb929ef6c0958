#include "hps/uq/methods/sparse_fit.hpp"

#include <algorithm>
#include <memory>
#include <optional>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

namespace hps::uq {

chaos::ParallelFor parallel_for_on_threads(int threads) {
  auto arena = std::make_shared<tbb::task_arena>(std::max(1, threads));
  return [arena](int n, const std::function<void(int)>& body) {
    arena->execute([&] { tbb::parallel_for(0, n, [&](int i) { body(i); }); });
  };
}

namespace {

std::vector<int> groups_of_outputs(Eigen::Index outputs, int quantities) {
  std::vector<int> group(static_cast<std::size_t>(outputs));
  for (std::size_t o = 0; o < group.size(); ++o) group[o] = static_cast<int>(o) % quantities;
  return group;
}

}  // namespace

chaos::SparseExpansionFit fit_surrogate(const std::vector<chaos::Germ>& germs, const Eigen::MatrixXd& xi,
                                        const Eigen::MatrixXd& values, int quantities, const GpcOptions& options,
                                        const chaos::ParallelFor& parallel_for) {
  chaos::SparseExpansionOptions sparse;
  sparse.max_degree = options.max_degree;
  sparse.q = options.q;
  sparse.parallel_for = parallel_for;
  return chaos::fit_sparse_expansion(germs, xi, values, groups_of_outputs(values.rows(), quantities), sparse);
}

SparseStudyFit fit_closed_loops(const std::vector<chaos::Germ>& germs, const Eigen::MatrixXd& xi,
                                const Eigen::MatrixXd& values, int quantities, const GpcOptions& options,
                                const chaos::ParallelFor& parallel_for) {
  SparseStudyFit out{fit_surrogate(germs, xi, values, quantities, options, parallel_for), {}};

  const Eigen::Index n = xi.cols();
  std::vector<int> fold(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) fold[static_cast<std::size_t>(j)] = static_cast<int>(j % kCrossFitFolds);
  std::vector<std::optional<chaos::Expansion>> folds(kCrossFitFolds);
  const auto refit_fold = [&](int k) {
    std::vector<Eigen::Index> others;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (fold[static_cast<std::size_t>(j)] != k) others.push_back(j);
    }
    Eigen::MatrixXd x(xi.rows(), static_cast<Eigen::Index>(others.size()));
    Eigen::MatrixXd y(values.rows(), static_cast<Eigen::Index>(others.size()));
    for (std::size_t m = 0; m < others.size(); ++m) {
      x.col(static_cast<Eigen::Index>(m)) = xi.col(others[m]);
      y.col(static_cast<Eigen::Index>(m)) = values.col(others[m]);
    }
    // The terms (and the principal components behind them) are chosen again
    // without fold k: terms chosen on every run have been chosen to fit fold
    // k's runs too, and its residuals then understate the surrogate's error.
    folds[static_cast<std::size_t>(k)] = fit_surrogate(germs, x, y, quantities, options, parallel_for).expansion;
  };
  parallel_for(kCrossFitFolds, refit_fold);
  std::vector<chaos::Expansion> surrogates;
  for (auto& f : folds) surrogates.push_back(std::move(*f));
  out.moments = chaos::control_variate_moments(surrogates, fold, xi, values);
  return out;
}

std::vector<RunSummary::SparseFit> sparse_fit_report(const chaos::SparseExpansionFit& fit, const std::vector<std::string>& names) {
  std::vector<RunSummary::SparseFit> report;
  for (std::size_t q = 0; q < fit.groups.size() && q < names.size(); ++q) {
    const chaos::SparseGroupFit& g = fit.groups[q];
    report.push_back({names[q], g.degree, static_cast<int>(g.terms.size()), g.components, g.loo_error});
  }
  return report;
}

}  // namespace hps::uq
