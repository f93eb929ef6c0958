#include "hps/uq/methods/cross_fitted_strata.hpp"

#include <optional>
#include <stdexcept>
#include <string>

#include "hps/chaos/control_variate_coefficient.hpp"
#include "hps/uq/methods/sparse_fit.hpp"

namespace hps::uq {
namespace {

Eigen::MatrixXd columns(const Eigen::MatrixXd& a, const std::vector<Eigen::Index>& members) {
  Eigen::MatrixXd out(a.rows(), static_cast<Eigen::Index>(members.size()));
  for (std::size_t m = 0; m < members.size(); ++m) out.col(static_cast<Eigen::Index>(m)) = a.col(members[m]);
  return out;
}

// Per row, the variance of the mean of the columns (sample variance / n).
Eigen::VectorXd variance_of_mean(const Eigen::MatrixXd& x) {
  const double n = static_cast<double>(x.cols());
  const Eigen::MatrixXd centred = x.colwise() - x.rowwise().mean();
  return centred.rowwise().squaredNorm() / (n - 1.0) / n;
}

}  // namespace

StratifiedMoments cross_fitted_strata(const std::vector<Slab>& slabs, const std::vector<SlabSample>& samples,
                                      const std::vector<chaos::Germ>& germs, int quantities,
                                      const GpcOptions& options, const chaos::ParallelFor& parallel_for) {
  if (samples.empty() || samples.size() != slabs.size()) {
    throw std::invalid_argument("cross_fitted_strata: expected one sample per slab");
  }
  for (const SlabSample& s : samples) {
    if (s.values.cols() < 2 * kCrossFitFolds || s.xi.cols() != s.values.cols() ||
        s.xi.rows() != static_cast<Eigen::Index>(germs.size()) || s.values.rows() != samples.front().values.rows()) {
      throw std::invalid_argument("cross_fitted_strata: expected at least " + std::to_string(2 * kCrossFitFolds) +
                                  " closed loops per slab, each with a germ point and every output");
    }
  }
  // Every slab's closed loops side by side, each in its cell (slab, fold).
  const SlabColumns all = side_by_side(samples);
  const Eigen::MatrixXd &x = all.xi, &y = all.values;
  const Eigen::Index outputs = y.rows(), total = y.cols();
  const std::size_t folds = kCrossFitFolds;
  std::vector<std::vector<Eigen::Index>> cell(samples.size() * folds), in_fold(folds), out_of_fold(folds);
  Eigen::Index column = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const Eigen::Index m = samples[k].values.cols();
    for (Eigen::Index j = 0; j < m; ++j) {
      const std::size_t f = static_cast<std::size_t>(j) % folds;
      cell[k * folds + f].push_back(column + j);
      in_fold[f].push_back(column + j);
      for (std::size_t other = 0; other < folds; ++other) {
        if (other != f) out_of_fold[other].push_back(column + j);
      }
    }
    column += m;
  }

  std::vector<std::optional<chaos::Expansion>> surrogate(folds);
  parallel_for(kCrossFitFolds, [&](int f) {
    const auto& train = out_of_fold[static_cast<std::size_t>(f)];
    surrogate[static_cast<std::size_t>(f)] =
        fit_surrogate(germs, columns(x, train), columns(y, train), quantities, options, parallel_for).expansion;
  });

  // The controls at every closed loop, by its fold's surrogate, centred by
  // that surrogate's exact moments over the whole measure.
  Eigen::VectorXd c = Eigen::VectorXd::Zero(outputs);
  for (std::size_t k = 0; k < samples.size(); ++k) c += slabs[k].mass * samples[k].values.rowwise().mean();
  Eigen::MatrixXd control(outputs, total), second_control(outputs, total);
  for (std::size_t f = 0; f < folds; ++f) {
    const chaos::Expansion& g = *surrogate[f];
    const Eigen::MatrixXd predicted = g.evaluate_batch(columns(x, in_fold[f]));
    const Eigen::VectorXd a0 = g.mean();
    const Eigen::VectorXd exact_second = (a0 - c).array().square().matrix() + g.variance();
    for (std::size_t m = 0; m < in_fold[f].size(); ++m) {
      const auto p = predicted.col(static_cast<Eigen::Index>(m));
      control.col(in_fold[f][m]) = p - a0;
      second_control.col(in_fold[f][m]) = (p - c).array().square().matrix() - exact_second;
    }
  }
  const Eigen::MatrixXd squared = (y.colwise() - c).array().square().matrix();
  const Eigen::VectorXd beta = chaos::control_variate_coefficient(y, control);
  const Eigen::VectorXd second_beta = chaos::control_variate_coefficient(squared, second_control);
  const Eigen::MatrixXd influence = y - (control.array().colwise() * beta.array()).matrix();
  const Eigen::MatrixXd second_influence =
      squared - (second_control.array().colwise() * second_beta.array()).matrix();

  StratifiedMoments out;
  out.mean = Eigen::VectorXd::Zero(outputs);
  Eigen::VectorXd second = Eigen::VectorXd::Zero(outputs);
  const auto weight = [&](std::size_t i) { return slabs[i / folds].mass / static_cast<double>(folds); };
  for (std::size_t i = 0; i < cell.size(); ++i) {
    out.mean += weight(i) * columns(influence, cell[i]).rowwise().mean();
    second += weight(i) * columns(second_influence, cell[i]).rowwise().mean();
  }
  const Eigen::VectorXd offset = out.mean - c;
  out.variance = second - offset.cwiseAbs2();
  // The variance's per-run term, linearized: (f − c)² − 2 (E f − c) f.
  Eigen::VectorXd mean_se2 = Eigen::VectorXd::Zero(outputs), variance_se2 = mean_se2;
  for (std::size_t i = 0; i < cell.size(); ++i) {
    const Eigen::MatrixXd a = columns(influence, cell[i]);
    const Eigen::MatrixXd b =
        columns(second_influence, cell[i]) - (a.array().colwise() * (2.0 * offset.array())).matrix();
    mean_se2 += weight(i) * weight(i) * variance_of_mean(a);
    variance_se2 += weight(i) * weight(i) * variance_of_mean(b);
  }
  out.mean_standard_error = mean_se2.cwiseSqrt();
  out.variance_standard_error = variance_se2.cwiseSqrt();
  return out;
}

}  // namespace hps::uq
