#include "hps/chaos/leja.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <boost/math/tools/minima.hpp>

#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {
namespace {

// log of the Leja weight up to a constant (the argmax does not see
// constants); −∞ off the support. Written out rather than taken from
// germ_pdf() because the density of the far Leja points of a Hermite germ
// underflows a double.
double log_leja_weight(const Germ& germ, double xi) {
  constexpr double minus_infinity = -std::numeric_limits<double>::infinity();
  switch (germ.family) {
    case GermFamily::Hermite: return -0.25 * xi * xi;
    case GermFamily::Laguerre:
      if (xi <= 0) return germ.alpha == 0 && xi == 0 ? 0.0 : minus_infinity;
      return 0.5 * (germ.alpha * std::log(xi) - xi);
    case GermFamily::Jacobi:
      if (xi <= -1 || xi >= 1) return minus_infinity;
      return 0.5 * (germ.alpha * std::log1p(-xi) + germ.beta * std::log1p(xi)) + 0.25 * std::log1p(-xi * xi);
    default:
      if (xi <= -1 || xi >= 1) return minus_infinity;
      return 0.25 * std::log1p(-xi * xi);
  }
}

// The search interval: the support, or for unbounded germs far enough out
// that √ρ has killed every product up to leja_max_points points (the 100th
// Hermite point is at 19.7, the 100th Laguerre one at 361). Fixed,
// so that the first n points do not depend on how many are asked for.
std::pair<double, double> search_interval(const Germ& germ) {
  switch (germ.family) {
    case GermFamily::Hermite: return {-32.0, 32.0};
    case GermFamily::Laguerre: return {0.0, 600.0 + 8.0 * std::abs(germ.alpha)};
    default: return {-1.0, 1.0};
  }
}

double log_objective(const Germ& germ, const std::vector<double>& x, double candidate) {
  double value = log_leja_weight(germ, candidate);
  for (const double xj : x) value += std::log(std::abs(candidate - xj));
  return std::isnan(value) ? -std::numeric_limits<double>::infinity() : value;
}

}  // namespace

std::vector<double> leja_points(const Germ& germ, int points) {
  validate(germ);
  detail::require(points >= 1 && points <= leja_max_points, "leja_points", "points",
                  "in [1, " + std::to_string(leja_max_points) + "]", points);
  std::vector<double> x{germ_mean(germ)};
  const auto [lo, hi] = search_interval(germ);
  constexpr int lattice = 30000;
  const double step = (hi - lo) / lattice;
  // The objective on the lattice, updated by one factor per new point.
  std::vector<double> lattice_value(lattice + 1);
  for (int i = 0; i <= lattice; ++i) lattice_value[i] = log_objective(germ, x, lo + step * i);
  while (static_cast<int>(x.size()) < points) {
    int best = -1;
    double best_value = -std::numeric_limits<double>::infinity();
    for (int i = 0; i <= lattice; ++i) {
      if (lattice_value[i] > best_value) best_value = lattice_value[i], best = i;
    }
    // The maximum lies within one lattice step of the best lattice point
    // (the lattice's ends carry a zero weight: never the best).
    double next = lo + step * best;
    if (best > 0 && best < lattice) {
      const auto negative = [&](double c) { return -log_objective(germ, x, c); };
      const auto [arg, value] = boost::math::tools::brent_find_minima(negative, next - step, next + step, 50);
      if (-value >= best_value) next = arg;
    }
    x.push_back(next);
    for (int i = 0; i <= lattice; ++i) {
      const double factor = std::log(std::abs(lo + step * i - next));
      lattice_value[i] = std::isnan(factor) ? -std::numeric_limits<double>::infinity() : lattice_value[i] + factor;
    }
  }
  return x;
}

Eigen::VectorXd interpolatory_weights(const Germ& germ, const std::vector<double>& x) {
  // w_i = E[ℓ_i(ξ)], ℓ_i the Lagrange polynomial of node i (degree n − 1),
  // by a Gauss rule exact to that degree, ℓ_i in product form. Not by
  // solving the orthonormal Vandermonde system: at 50 Hermite Leja points
  // that system is singular to double precision (its weights came out
  // summing to 1e-10), while the product form stays accurate.
  const int n = static_cast<int>(x.size());
  const QuadratureRule gauss = gauss_rule(germ, n / 2 + 1);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    for (Eigen::Index g = 0; g < gauss.nodes.size(); ++g) {
      double l = gauss.weights(g);
      for (int j = 0; j < n; ++j) {
        if (j != i) l *= (gauss.nodes(g) - x[static_cast<std::size_t>(j)]) / (x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]);
      }
      w(i) += l;
    }
  }
  return w;
}

QuadratureRule leja_rule(const Germ& germ, int points) {
  const std::vector<double> x = leja_points(germ, points);
  QuadratureRule rule;
  rule.nodes = Eigen::Map<const Eigen::VectorXd>(x.data(), points);
  rule.weights = interpolatory_weights(germ, x);
  return rule;
}

}  // namespace hps::chaos
