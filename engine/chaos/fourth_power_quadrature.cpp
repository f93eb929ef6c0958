#include "hps/chaos/fourth_power_quadrature.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/smolyak_grid.hpp"

namespace hps::chaos {
namespace {

// Nodes of the rule evaluated at once: bounds the surrogate values held
// (nodes × outputs doubles).
constexpr Eigen::Index kNodesPerBlock = 1024;

}  // namespace

bool FourthPowerQuadrature::fits(const PolynomialBasis& basis) {
  double tensor_nodes = 1;
  for (int i = 0; i < basis.dim(); ++i) tensor_nodes *= 2 * basis.indices().max_degree(i) + 1;
  if (tensor_nodes <= Expansion::max_tensor_moment_nodes) return true;
  // C(d + L, d) for L = 2P, as a running product (no overflow at any size).
  const int level = 2 * basis.indices().max_total_degree();
  double terms = 1;
  for (int k = 1; k <= basis.dim() && terms <= max_sparse_moment_terms; ++k) terms = terms * (level + k) / k;
  return terms <= max_sparse_moment_terms;
}

FourthPowerQuadrature::FourthPowerQuadrature(PolynomialBasis basis) : basis_(std::move(basis)) {
  std::vector<int> points;
  double tensor_nodes = 1;
  for (int i = 0; i < basis_.dim(); ++i) {
    points.push_back(2 * basis_.indices().max_degree(i) + 1);
    tensor_nodes *= points.back();
  }
  sparse_ = tensor_nodes > Expansion::max_tensor_moment_nodes;
  rule_ = sparse_ ? smolyak_grid(basis_.germs(), 2 * basis_.indices().max_total_degree())
                  : tensor_grid(basis_.germs(), points);
  blocks_.reserve(static_cast<std::size_t>((rule_.size() + kNodesPerBlock - 1) / kNodesPerBlock));
  for (Eigen::Index first = 0; first < rule_.size(); first += kNodesPerBlock) {
    const Eigen::Index nodes = std::min<Eigen::Index>(kNodesPerBlock, rule_.size() - first);
    blocks_.emplace_back(basis_, nodes);
    blocks_.back().set_samples(0, rule_.nodes.middleCols(first, nodes));
  }
}

HigherMoments FourthPowerQuadrature::moments(const Expansion& expansion) const {
  detail::require(expansion.coefficients().rows() == basis_.size(), "FourthPowerQuadrature::moments",
                  "expansion.coefficients().rows()", "equal to the basis size " + std::to_string(basis_.size()),
                  expansion.coefficients().rows());
  const int outputs = expansion.outputs();
  const Eigen::VectorXd mu = expansion.mean();
  Eigen::ArrayXd third = Eigen::ArrayXd::Zero(outputs);
  Eigen::ArrayXd fourth = Eigen::ArrayXd::Zero(outputs);
  BasisSamples::Workspace workspace;
  Eigen::MatrixXd surrogate;
  Eigen::Index first = 0;
  for (const BasisSamples& block : blocks_) {
    surrogate.resize(block.samples(), outputs);
    block.evaluate(expansion.coefficients(), surrogate, workspace);
    for (int q = 0; q < outputs; ++q) {
      for (Eigen::Index j = 0; j < block.samples(); ++j) {
        const double deviation = surrogate(j, q) - mu[q], squared = deviation * deviation;
        third[q] += rule_.weights[first + j] * squared * deviation;
        fourth[q] += rule_.weights[first + j] * (squared * squared);
      }
    }
    first += block.samples();
  }

  HigherMoments result;
  result.sparse = sparse_;
  result.quadrature_nodes = rule_.size();
  const Eigen::ArrayXd var = expansion.variance().array();
  result.skewness = (third / var.pow(1.5)).matrix();
  result.kurtosis = (fourth / var.square()).matrix();
  const auto zero = expansion.zero_variance();
  for (int q = 0; q < outputs; ++q)
    if (zero[q]) result.skewness[q] = result.kurtosis[q] = std::numeric_limits<double>::quiet_NaN();
  return result;
}

}  // namespace hps::chaos
