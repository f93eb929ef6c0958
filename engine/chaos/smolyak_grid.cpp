#include "hps/chaos/smolyak_grid.hpp"

#include <map>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {
namespace {

double binomial(int n, int k) {
  double c = 1;
  for (int j = 1; j <= k; ++j) c = c * (n - k + j) / j;
  return c;
}

}  // namespace

int smolyak_points(SmolyakGrowth growth, int level_1d) {
  detail::require(level_1d >= 1, "smolyak_points", "level_1d", ">= 1", level_1d);
  switch (growth) {
    case SmolyakGrowth::Linear: return level_1d;
    case SmolyakGrowth::Exponential:
      detail::require(level_1d <= 20, "smolyak_points", "level_1d", "<= 20 for exponential growth",
                      level_1d);
      return (1 << level_1d) - 1;
  }
  return 0;
}

Grid smolyak_grid(const std::vector<Germ>& germs, int level, const SmolyakOptions& options) {
  detail::require(!germs.empty(), "smolyak_grid", "germs.size()", ">= 1", germs.size());
  detail::require(level >= 0, "smolyak_grid", "level", ">= 0", level);
  const std::size_t d = germs.size();

  // rules[i][ℓ - 1]: the 1-D rule of dimension i at 1-D level ℓ.
  std::vector<std::vector<QuadratureRule>> rules(d);
  for (std::size_t i = 0; i < d; ++i)
    for (int l = 1; l <= level + 1; ++l)
      rules[i].push_back(gauss_rule(germs[i], smolyak_points(options.growth, l)));

  // ℓ - 1 runs over the total-degree set of order `level`; only its last d
  // layers have non-zero combination coefficients.
  const MultiIndexSet offsets = MultiIndexSet::total_degree(static_cast<int>(d), level);
  // Merging by exact coordinates is sound because every 1-D rule is computed
  // once above, so a node that two tensor grids share is bitwise the same.
  std::map<std::vector<double>, double> merged;
  std::vector<QuadratureRule> factors(d);
  std::vector<double> node(d);
  for (int r = 0; r < offsets.size(); ++r) {
    const int gap = level - offsets.total_degree_of(r);  // k + d - |ℓ|
    if (gap > static_cast<int>(d) - 1) continue;
    const double coefficient = (gap % 2 == 0 ? 1.0 : -1.0) * binomial(static_cast<int>(d) - 1, gap);
    for (std::size_t i = 0; i < d; ++i)
      factors[i] = rules[i][static_cast<std::size_t>(offsets(r, static_cast<int>(i)))];
    const Grid product = tensor_grid(factors);
    for (int j = 0; j < product.size(); ++j) {
      Eigen::Map<Eigen::VectorXd>(node.data(), product.dim()) = product.nodes.col(j);
      merged[node] += coefficient * product.weights[j];
    }
  }

  Grid grid{Eigen::MatrixXd(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(merged.size())),
            Eigen::VectorXd(static_cast<Eigen::Index>(merged.size()))};
  Eigen::Index j = 0;
  for (const auto& [coordinates, weight] : merged) {
    grid.nodes.col(j) = Eigen::Map<const Eigen::VectorXd>(coordinates.data(), grid.dim());
    grid.weights[j] = weight;
    ++j;
  }
  return grid;
}

}  // namespace hps::chaos
