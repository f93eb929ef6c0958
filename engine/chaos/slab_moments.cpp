#include "hps/chaos/slab_moments.hpp"

#include <map>
#include <stdexcept>
#include <vector>

#include "hps/chaos/orthonormal_polynomials.hpp"
#include "hps/chaos/truncated_normal_rule.hpp"

namespace hps::chaos {

SlabMoments slab_moments(const Expansion& expansion, double lower, double upper, const Eigen::VectorXd& centre) {
  const PolynomialBasis& basis = expansion.basis();
  const MultiIndexSet& indices = basis.indices();
  const Eigen::MatrixXd& a = expansion.coefficients();
  if (basis.dim() < 1 || basis.germs()[0].family != GermFamily::Hermite) {
    throw std::invalid_argument("slab_moments: the first germ must be a standard normal (Hermite)");
  }
  if (!(lower < upper)) throw std::invalid_argument("slab_moments: expected lower < upper");
  if (centre.size() != expansion.outputs()) throw std::invalid_argument("slab_moments: one centre per output");

  // The terms grouped by their degrees across the slab (every germ but the first).
  std::map<std::vector<int>, std::vector<int>> groups;
  const std::vector<int> constant_group(static_cast<std::size_t>(indices.dim() - 1), 0);
  int degree = 0;
  for (int k = 0; k < indices.size(); ++k) {
    std::vector<int> across(static_cast<std::size_t>(indices.dim() - 1));
    for (int i = 1; i < indices.dim(); ++i) across[static_cast<std::size_t>(i - 1)] = indices(k, i);
    groups[across].push_back(k);
    degree = std::max(degree, indices(k, 0));
  }
  groups[constant_group];  // the constant term's group, where the centre is taken off
  const TruncatedNormalRule along = truncated_normal_rule(lower, upper, degree + 1);
  const Germ& hermite = basis.germs()[0];
  Eigen::VectorXd values(degree + 1);

  SlabMoments m{Eigen::VectorXd::Zero(a.cols()), Eigen::VectorXd::Zero(a.cols())};
  Eigen::VectorXd sum(a.cols());
  for (Eigen::Index node = 0; node < along.rule.nodes.size(); ++node) {
    orthonormal_values(hermite, along.rule.nodes(node), degree, values);
    const double w = along.rule.weights(node);
    for (const auto& [across, terms] : groups) {
      // f̂ − centre at this node, as a function of the other germs, has
      // coefficient `sum` on this group's product of them.
      sum.setZero();
      for (const int k : terms) sum += values(indices(k, 0)) * a.row(k).transpose();
      if (across == constant_group) {
        m.mean += w * sum;
        sum -= centre;
      }
      m.centred_second_moment += w * sum.cwiseAbs2();
    }
  }
  return m;
}

}  // namespace hps::chaos
