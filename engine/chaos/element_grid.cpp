#include "hps/chaos/element_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/QR>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/orthonormal_polynomials.hpp"

namespace hps::chaos {
namespace {

// Gauss–Hermite tensor rule of the d − 1 directions across the cuts.
Grid across_rule(int dim, int points) {
  if (dim == 1) {
    Grid g;
    g.nodes.resize(0, 1);
    g.weights = Eigen::VectorXd::Ones(1);
    return g;
  }
  return tensor_grid(std::vector<Germ>(static_cast<std::size_t>(dim - 1), Germ::hermite()),
                     std::vector<int>(static_cast<std::size_t>(dim - 1), points));
}

}  // namespace

ElementGrid element_grid(const Eigen::VectorXd& direction, const std::vector<double>& cuts,
                         const std::vector<int>& points_along, int across) {
  const auto dim = static_cast<int>(direction.size());
  detail::require(dim >= 1 && direction.allFinite() && direction.norm() > 0, "element_grid", "direction",
                  "a finite non-zero vector", direction.norm());
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    detail::require(std::isfinite(cuts[i]) && (i == 0 || cuts[i] > cuts[i - 1]), "element_grid", "cuts",
                    "finite and strictly increasing", cuts[i]);
  }
  detail::require(points_along.size() == cuts.size() + 1, "element_grid", "points_along.size()",
                  "cuts.size() + 1 = " + std::to_string(cuts.size() + 1), points_along.size());
  detail::require(across >= 1, "element_grid", "across", ">= 1", across);

  ElementGrid out;
  out.across = across;
  // Householder QR of n: Q is orthogonal with first column ±n/|n|; the sign
  // is made + so that η_1 = n·ξ as the cuts say.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(direction.normalized());
  out.rotation = qr.householderQ() * Eigen::MatrixXd::Identity(dim, dim);
  if (out.rotation.col(0).dot(direction) < 0) out.rotation.col(0) *= -1.0;

  const Grid others = across_rule(dim, across);
  int total = 0;
  for (std::size_t e = 0; e <= cuts.size(); ++e) {
    Element element;
    element.lower = e == 0 ? -std::numeric_limits<double>::infinity() : cuts[e - 1];
    element.upper = e == cuts.size() ? std::numeric_limits<double>::infinity() : cuts[e];
    element.along = truncated_normal_rule(element.lower, element.upper, points_along[e]);
    element.first_node = total;
    element.nodes = points_along[e] * others.size();
    total += element.nodes;
    out.elements.push_back(std::move(element));
  }
  out.grid.nodes.resize(dim, total);
  out.grid.weights.resize(total);
  Eigen::VectorXd eta(dim);
  for (const Element& element : out.elements) {
    int j = element.first_node;
    for (Eigen::Index i = 0; i < element.along.rule.nodes.size(); ++i) {
      for (int k = 0; k < others.size(); ++k, ++j) {
        eta(0) = element.along.rule.nodes(i);
        eta.tail(dim - 1) = others.nodes.col(k);
        out.grid.nodes.col(j) = out.rotation * eta;
        out.grid.weights(j) = element.along.mass * element.along.rule.weights(i) * others.weights(k);
      }
    }
  }
  return out;
}

MomentErrors element_moment_errors(const ElementGrid& g, const Eigen::MatrixXd& values, const Eigen::VectorXd& mean) {
  detail::require(values.cols() == g.grid.size(), "element_moment_errors", "values.cols()",
                  "equal to the grid size " + std::to_string(g.grid.size()), values.cols());
  const int dim = g.grid.dim();
  MomentErrors errors{Eigen::VectorXd::Zero(values.rows()), Eigen::VectorXd::Zero(values.rows())};
  Eigen::VectorXd phi_along, phi_across(g.across);
  for (const Element& element : g.elements) {
    const auto along = static_cast<int>(element.along.rule.nodes.size());
    std::vector<int> degrees{along - 1};
    for (int i = 1; i < dim; ++i) degrees.push_back(g.across - 1);
    const MultiIndexSet resolved = MultiIndexSet::tensor(degrees);
    // The shells of estimate_moment_errors (the upper half of the resolved
    // degrees and the top two, in any direction with more than one), except
    // that with 3 or more points the linear term is never charged: every
    // Gauss rule of 2 or more points integrates it exactly, and with the few
    // points per direction of a split grid the upper half would start at
    // degree 1 and charge the whole spread of a smooth output as its error.
    std::vector<int> half_shell, top_shell;
    for (int k = 0; k < resolved.size(); ++k) {
      bool half = false, top = false;
      for (int i = 0; i < dim; ++i) {
        const int m = degrees[static_cast<std::size_t>(i)];
        const int floor = m >= 2 ? 2 : 1;
        half = half || (m > 0 && resolved(k, i) >= std::max((m + 1) / 2, floor));
        top = top || (m > 0 && resolved(k, i) >= std::max(m - 1, floor));
      }
      if (half) half_shell.push_back(k);
      if (top) top_shell.push_back(k);
    }
    Eigen::MatrixXd spectrum = Eigen::MatrixXd::Zero(resolved.size(), values.rows());
    Eigen::MatrixXd squared_spectrum = spectrum;
    Eigen::VectorXd phi(resolved.size());
    phi_along.resize(along);
    std::vector<Eigen::VectorXd> across_values(static_cast<std::size_t>(dim));
    for (int j = element.first_node; j < element.first_node + element.nodes; ++j) {
      const Eigen::VectorXd eta = g.rotation.transpose() * g.grid.nodes.col(j);
      orthonormal_values(element.along.recurrence, eta(0), along - 1, phi_along);
      for (int i = 1; i < dim; ++i) {
        orthonormal_values(Germ::hermite(), eta(i), g.across - 1, phi_across);
        across_values[static_cast<std::size_t>(i)] = phi_across;
      }
      for (int k = 0; k < resolved.size(); ++k) {
        double p = phi_along(resolved(k, 0));
        for (int i = 1; i < dim; ++i) p *= across_values[static_cast<std::size_t>(i)](resolved(k, i));
        phi(k) = p;
      }
      const double w = g.grid.weights(j) / element.along.mass;  // the slab's own rule, summing to 1
      spectrum.noalias() += (w * phi) * values.col(j).transpose();
      squared_spectrum.noalias() += (w * phi) * (values.col(j) - mean).array().square().matrix().transpose();
    }
    const auto energy = [&](const Eigen::MatrixXd& s, const std::vector<int>& shell) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(s.cols());
      for (const int k : shell) e += s.row(k).transpose().cwiseAbs2();
      return Eigen::VectorXd(e.cwiseSqrt());
    };
    const auto estimate = [&](const Eigen::MatrixXd& s) {
      return Eigen::VectorXd(energy(s, half_shell).cwiseMin(top_energy_factor * energy(s, top_shell)));
    };
    errors.mean += element.along.mass * estimate(spectrum);
    errors.variance += element.along.mass * estimate(squared_spectrum);
  }
  return errors;
}

}  // namespace hps::chaos
