#include "hps/uq/gpc_reducer.hpp"

#include <limits>
#include <utility>

#include "hps/chaos/expansion_projector.hpp"
#include "hps/chaos/moment_error.hpp"

namespace hps::uq {

void finish_gpc(const chaos::PolynomialBasis& basis, const chaos::PolynomialBasis& resolved, BlockState&& root,
                bool keep_samples, Result& result) {
  const int quantities = result.quantity_count(), instants = result.instant_count();
  const auto nodes = static_cast<Eigen::Index>(root.records.size());
  chaos::Grid grid;
  grid.nodes.resize(resolved.dim(), nodes);
  grid.weights.resize(nodes);
  Eigen::MatrixXd values(quantities * instants, nodes);
  for (Eigen::Index j = 0; j < nodes; ++j) {
    const SampleRecord& node = root.records[static_cast<std::size_t>(j)];
    grid.nodes.col(j) = node.xi;
    grid.weights(j) = node.weight;
    values.col(j) = Eigen::Map<const Eigen::VectorXd>(node.values.data(), node.values.size());
  }
  const chaos::Expansion expansion = chaos::project(basis, grid, values);
  const int first_invalid = root.first_invalid_instant;
  const auto reshape = [&](const Eigen::VectorXd& v) {
    Eigen::MatrixXd m = Eigen::Map<const Eigen::MatrixXd>(v.data(), quantities, instants);
    if (first_invalid >= 0) {
      m.rightCols(instants - first_invalid).setConstant(std::numeric_limits<double>::quiet_NaN());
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
  const chaos::MomentErrors errors = chaos::estimate_moment_errors(resolved, grid, values, expansion);
  result.mean_error = reshape(errors.mean);
  result.variance_error = reshape(errors.variance);
  result.first_invalid_instant = first_invalid;
  result.used_samples = nodes;
  result.expansion = expansion;
  if (!keep_samples) {
    for (SampleRecord& node : root.records) node.values = Eigen::MatrixXd();
  }
  result.samples = std::move(root.records);
}

}  // namespace hps::uq
