#include "hps/uq/gpc_reducer.hpp"

#include <algorithm>
#include <limits>

#include "hps/chaos/moment_error.hpp"

namespace hps::uq {

GpcReducer::GpcReducer(const chaos::PolynomialBasis& basis, const chaos::PolynomialBasis& resolved, int quantities,
                       int instants, bool keep_samples)
    : projector_(basis, quantities * instants),
      resolved_(resolved),
      quantities_(quantities),
      instants_(instants),
      keep_samples_(keep_samples) {}

void GpcReducer::consume(const SampleResult& sample, Result& result) {
  const Eigen::Map<const Eigen::VectorXd> y(sample.values.data(), sample.values.size());
  projector_.add(sample.xi, sample.weight, y);
  node_xi_.push_back(sample.xi);
  node_weight_.push_back(sample.weight);
  node_values_.emplace_back(y);
  if (sample.failed) {
    const int instant = std::max(0, sample.failed_step);
    first_invalid_instant_ = first_invalid_instant_ < 0 ? instant : std::min(first_invalid_instant_, instant);
  }
  // Every node's record is kept (there are few; the terminal-set figure uses
  // them), its trajectory only when asked.
  result.samples.push_back({sample.index, sample.xi, sample.theta, sample.weight,
                            keep_samples_ ? sample.values : Eigen::MatrixXd(),
                            sample.terminal_p, sample.terminal_level, sample.terminal_max_level, sample.failed});
}

void GpcReducer::finish(Result& result) const {
  const chaos::Expansion expansion = projector_.expansion();
  const auto reshape = [&](const Eigen::VectorXd& v) {
    Eigen::MatrixXd m = Eigen::Map<const Eigen::MatrixXd>(v.data(), quantities_, instants_);
    if (first_invalid_instant_ >= 0) {
      m.rightCols(instants_ - first_invalid_instant_).setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    return m;
  };
  result.mean = reshape(expansion.mean());
  result.variance = reshape(expansion.variance());
  const chaos::HigherMoments higher = expansion.higher_moments();
  result.skewness = reshape(higher.skewness);
  result.kurtosis = reshape(higher.kurtosis);
  const Eigen::MatrixXd first = expansion.first_order_sobol(), total = expansion.total_sobol();
  result.first_order_sobol.clear();
  result.total_sobol.clear();
  for (Eigen::Index d = 0; d < first.rows(); ++d) {
    result.first_order_sobol.push_back(reshape(first.row(d).transpose()));
    result.total_sobol.push_back(reshape(total.row(d).transpose()));
  }
  // The error estimate of mean and variance from the same nodes.
  chaos::Grid grid;
  grid.nodes.resize(resolved_.dim(), static_cast<Eigen::Index>(node_xi_.size()));
  grid.weights.resize(static_cast<Eigen::Index>(node_xi_.size()));
  Eigen::MatrixXd values(quantities_ * instants_, static_cast<Eigen::Index>(node_xi_.size()));
  for (std::size_t j = 0; j < node_xi_.size(); ++j) {
    const auto col = static_cast<Eigen::Index>(j);
    grid.nodes.col(col) = node_xi_[j];
    grid.weights(col) = node_weight_[j];
    values.col(col) = node_values_[j];
  }
  const chaos::MomentErrors errors = chaos::estimate_moment_errors(resolved_, grid, values, expansion);
  result.mean_error = reshape(errors.mean);
  result.variance_error = reshape(errors.variance);
  result.first_invalid_instant = first_invalid_instant_;
  result.used_samples = projector_.samples();
  result.expansion = expansion;
}

}  // namespace hps::uq
