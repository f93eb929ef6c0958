#include "hps/chaos/grid.hpp"

#include <string>

#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {

Grid tensor_grid(const std::vector<QuadratureRule>& rules) {
  detail::require(!rules.empty(), "tensor_grid", "rules.size()", ">= 1", rules.size());
  Eigen::Index total = 1;
  for (std::size_t i = 0; i < rules.size(); ++i) {
    const Eigen::Index n = rules[i].nodes.size();
    detail::require(n >= 1 && rules[i].weights.size() == n, "tensor_grid",
                    "rules[" + std::to_string(i) + "]", "non-empty with as many weights as nodes",
                    n);
    total *= n;
  }
  const auto dim = static_cast<Eigen::Index>(rules.size());
  Grid grid{Eigen::MatrixXd(dim, total), Eigen::VectorXd(total)};
  for (Eigen::Index j = 0; j < total; ++j) {
    Eigen::Index rest = j;
    double w = 1;
    for (Eigen::Index i = 0; i < dim; ++i) {
      const QuadratureRule& rule = rules[static_cast<std::size_t>(i)];
      const Eigen::Index k = rest % rule.nodes.size();
      rest /= rule.nodes.size();
      grid.nodes(i, j) = rule.nodes[k];
      w *= rule.weights[k];
    }
    grid.weights[j] = w;
  }
  return grid;
}

Grid tensor_grid(const std::vector<Germ>& germs, const std::vector<int>& points) {
  detail::require(germs.size() == points.size(), "tensor_grid", "points.size()",
                  "equal to germs.size() = " + std::to_string(germs.size()), points.size());
  std::vector<QuadratureRule> rules;
  rules.reserve(germs.size());
  for (std::size_t i = 0; i < germs.size(); ++i) rules.push_back(gauss_rule(germs[i], points[i]));
  return tensor_grid(rules);
}

}  // namespace hps::chaos
