#include "hps/chaos/leja_interpolation.hpp"

#include <algorithm>
#include <map>
#include <string>

#include <Eigen/QR>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/leja.hpp"
#include "hps/chaos/polynomial_basis.hpp"
#include "hps/chaos/quadrature.hpp"

namespace hps::chaos {

LejaInterpolation::LejaInterpolation(std::vector<Germ> germs) : germs_(std::move(germs)), points_(germs_.size()), weights_(germs_.size()) {
  detail::require(!germs_.empty(), "LejaInterpolation", "germs.size()", ">= 1", germs_.size());
  for (const Germ& g : germs_) validate(g);
}

double LejaInterpolation::point(int i, int level) const {
  detail::require(level >= 0 && level < leja_max_points, "LejaInterpolation", "a level",
                  "in [0, " + std::to_string(leja_max_points) + ")", level);
  std::vector<double>& p = points_[static_cast<std::size_t>(i)];
  if (level >= static_cast<int>(p.size())) {
    const int wanted = std::min(leja_max_points, std::max({level + 1, 2 * static_cast<int>(p.size()), 8}));
    p = leja_points(germs_[static_cast<std::size_t>(i)], wanted);
  }
  return p[static_cast<std::size_t>(level)];
}

Eigen::VectorXd LejaInterpolation::node(const std::vector<int>& alpha) const {
  detail::require(static_cast<int>(alpha.size()) == dim(), "LejaInterpolation::node", "alpha.size()",
                  "the dimension " + std::to_string(dim()), alpha.size());
  Eigen::VectorXd x(dim());
  for (int i = 0; i < dim(); ++i) x(i) = point(i, alpha[static_cast<std::size_t>(i)]);
  return x;
}

Eigen::MatrixXd LejaInterpolation::nodes(const MultiIndexSet& set) const {
  detail::require(set.dim() == dim(), "LejaInterpolation::nodes", "set.dim()", "the dimension " + std::to_string(dim()),
                  set.dim());
  Eigen::MatrixXd x(dim(), set.size());
  for (int k = 0; k < set.size(); ++k)
    for (int i = 0; i < dim(); ++i) x(i, k) = point(i, set(k, i));
  return x;
}

Eigen::MatrixXd LejaInterpolation::vandermonde(const MultiIndexSet& set) const {
  detail::require(set.downward_closed(), "LejaInterpolation", "the multi-index set", "downward closed",
                  "a set with a gap");
  const Eigen::MatrixXd x = nodes(set);
  const PolynomialBasis basis(germs_, set);
  // V(j, k) = Φ_k(node j).
  Eigen::MatrixXd v(set.size(), set.size());
  Eigen::VectorXd phi(set.size());
  PolynomialBasis::Workspace workspace = basis.make_workspace();
  for (int j = 0; j < set.size(); ++j) {
    basis.evaluate(x.col(j), phi, workspace);
    v.row(j) = phi.transpose();
  }
  return v;
}

Expansion LejaInterpolation::interpolate(const MultiIndexSet& set, const Eigen::MatrixXd& values) const {
  detail::require(values.cols() == set.size(), "LejaInterpolation::interpolate", "values.cols()",
                  "the set's size " + std::to_string(set.size()), values.cols());
  const Eigen::MatrixXd v = vandermonde(set);
  Eigen::MatrixXd coefficients = v.colPivHouseholderQr().solve(values.transpose());
  return Expansion(PolynomialBasis(germs_, set), std::move(coefficients));
}

Eigen::VectorXd LejaInterpolation::quadrature_weights(const MultiIndexSet& set) const {
  // The combination technique over the point set, one point per 1-D level:
  // Q = Σ_{α ∈ I} c_α ⊗_i Q^{(i)}_{α_i + 1}, c_α = Σ_{z ∈ {0,1}^d, α + z ∈ I} (−1)^{|z|},
  // which is the interpolant's integral on a downward-closed I of nested
  // nodes, computed from 1-D weights alone (no d-dimensional solve, whose
  // conditioning is that of the Vandermonde matrix: lost at high degree).
  detail::require(set.downward_closed(), "LejaInterpolation", "the multi-index set", "downward closed",
                  "a set with a gap");
  std::map<std::vector<int>, int> row;
  for (int k = 0; k < set.size(); ++k) row[std::vector<int>(set.indices().row(k).begin(), set.indices().row(k).end())] = k;
  const auto one_d = [&](int i, int n) -> const Eigen::VectorXd& {
    auto& cache = weights_[static_cast<std::size_t>(i)];
    auto it = cache.find(n);
    if (it == cache.end()) {
      std::vector<double> x(static_cast<std::size_t>(n));
      for (int l = 0; l < n; ++l) x[static_cast<std::size_t>(l)] = point(i, l);
      it = cache.emplace(n, interpolatory_weights(germs_[static_cast<std::size_t>(i)], x)).first;
    }
    return it->second;
  };
  Eigen::VectorXd w = Eigen::VectorXd::Zero(set.size());
  const int d = dim();
  for (const auto& [alpha, k] : row) {
    int c = 0;
    for (int z = 0; z < (1 << d); ++z) {
      std::vector<int> beta = alpha;
      int sign = 1;
      for (int i = 0; i < d; ++i) {
        if (z & (1 << i)) ++beta[static_cast<std::size_t>(i)], sign = -sign;
      }
      if (row.count(beta)) c += sign;
    }
    if (c == 0) continue;
    // Every node of the box ≤ α, weight c Π_i w^{(α_i + 1)}_{β_i}.
    std::vector<int> beta(static_cast<std::size_t>(d), 0);
    while (true) {
      double product = c;
      for (int i = 0; i < d; ++i) product *= one_d(i, alpha[static_cast<std::size_t>(i)] + 1)(beta[static_cast<std::size_t>(i)]);
      w(row.at(beta)) += product;
      int i = 0;
      for (; i < d; ++i) {
        if (++beta[static_cast<std::size_t>(i)] <= alpha[static_cast<std::size_t>(i)]) break;
        beta[static_cast<std::size_t>(i)] = 0;
      }
      if (i == d) break;
    }
  }
  return w;
}

}  // namespace hps::chaos
