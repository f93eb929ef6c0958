#include "hps/chaos/adaptive_sparse_grid.hpp"

#include <algorithm>
#include <string>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/leja.hpp"

namespace hps::chaos {
namespace {

using Index = std::vector<int>;

struct Surplus {
  Eigen::VectorXd mean, variance;  // per output, signed
};

// The Leja points of 1-D level l (see the header).
int points_of_level(int level) { return 2 * level + 1; }

// The point multi-indices of a set of levels: the union of the boxes
// {α : α_i < points_of_level(ℓ_i)} (downward closed when the levels are).
std::set<Index> points_of(const std::vector<Index>& levels) {
  std::set<Index> points;
  for (const Index& ell : levels) {
    Index alpha(ell.size(), 0);
    while (true) {
      points.insert(alpha);
      std::size_t i = 0;
      for (; i < ell.size(); ++i) {
        if (++alpha[i] < points_of_level(ell[i])) break;
        alpha[i] = 0;
      }
      if (i == ell.size()) break;
    }
  }
  return points;
}

// The grid as it grows: every evaluated point with its values.
class GridState {
 public:
  GridState(const LejaInterpolation& leja, const BatchEvaluator& evaluate) : leja_(leja), evaluate_(evaluate) {}

  // Evaluates the new indices in one batch; false if any value is not finite.
  bool evaluate(const std::vector<Index>& indices) {
    if (indices.empty()) return true;
    Eigen::MatrixXd x(leja_.dim(), static_cast<Eigen::Index>(indices.size()));
    for (std::size_t k = 0; k < indices.size(); ++k) x.col(static_cast<Eigen::Index>(k)) = leja_.node(indices[k]);
    const Eigen::MatrixXd y = evaluate_(x);
    detail::require(y.cols() == x.cols() && (values_.empty() || y.rows() == outputs_), "adapt_sparse_grid",
                    "the evaluator's result", "outputs × nodes, the same outputs every call", y.rows());
    outputs_ = static_cast<int>(y.rows());
    for (std::size_t k = 0; k < indices.size(); ++k) values_[indices[k]] = y.col(static_cast<Eigen::Index>(k));
    return y.allFinite();
  }

  int nodes() const { return static_cast<int>(values_.size()); }
  int outputs() const { return outputs_; }

  // Evaluates the points of the levels not evaluated yet.
  bool evaluate_levels(const std::vector<Index>& levels) {
    std::vector<Index> fresh;
    for (const Index& alpha : points_of(levels))
      if (values_.count(alpha) == 0) fresh.push_back(alpha);
    return evaluate(fresh);
  }

  static MultiIndexSet point_set(const std::vector<Index>& levels) {
    const std::set<Index> points = points_of(levels);
    return MultiIndexSet::from_indices(std::vector<Index>(points.begin(), points.end()));
  }

  Expansion interpolant(const std::vector<Index>& levels) const {
    const MultiIndexSet set = point_set(levels);
    return leja_.interpolate(set, values_of(set));
  }

  // The sparse quadrature's mean Q[y] and variance Q[(y − c)²] − (Q[y] − c)²,
  // c the values at the first node (the germs' mean): the shift cancels the
  // outputs' offsets before they are squared.
  Surplus moments(const std::vector<Index>& levels) const {
    const MultiIndexSet set = point_set(levels);
    const Eigen::VectorXd w = leja_.quadrature_weights(set);
    const Eigen::MatrixXd y = values_of(set);
    const Eigen::VectorXd c = y.col(0);  // row 0 of a graded set is α = 0
    const Eigen::MatrixXd shifted = y.colwise() - c;
    const Eigen::VectorXd mean = shifted * w;
    const Eigen::VectorXd second = shifted.array().square().matrix() * w;
    return {mean + c, second - mean.cwiseAbs2()};
  }

  Eigen::MatrixXd values_of(const MultiIndexSet& set) const {
    Eigen::MatrixXd y(outputs_, set.size());
    for (int k = 0; k < set.size(); ++k) y.col(k) = values_.at(Index(set.indices().row(k).begin(), set.indices().row(k).end()));
    return y;
  }

 private:
  const LejaInterpolation& leja_;
  const BatchEvaluator& evaluate_;
  std::map<Index, Eigen::VectorXd> values_;
  int outputs_ = 0;
};

// Per output, the scale s_g of its group: the group's largest standard
// deviation, floored so that a constant output cannot demand an error below
// rounding.
Eigen::VectorXd group_scales(const Surplus& m, const std::vector<int>& group) {
  const Eigen::VectorXd sd = m.variance.cwiseMax(0.0).cwiseSqrt(), mean = m.mean;
  const int outputs = static_cast<int>(sd.size());
  std::map<int, double> largest;
  const auto group_of = [&](int o) { return group.empty() ? o : group[static_cast<std::size_t>(o)]; };
  for (int o = 0; o < outputs; ++o) {
    const double floor = 1e-12 * std::abs(mean(o)) + 1e-300;
    double& s = largest[group_of(o)];
    s = std::max({s, std::isfinite(sd(o)) ? sd(o) : 0.0, floor});
  }
  Eigen::VectorXd scale(outputs);
  for (int o = 0; o < outputs; ++o) scale(o) = largest[group_of(o)];
  return scale;
}

// max over outputs of |mean| / s and |variance| / s².
std::pair<double, double> relative(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance,
                                   const Eigen::VectorXd& scale) {
  return {(mean.cwiseAbs().array() / scale.array()).maxCoeff(),
          (variance.cwiseAbs().array() / scale.array().square()).maxCoeff()};
}

}  // namespace

const char* adaptive_stop_name(AdaptiveStop stop) {
  switch (stop) {
    case AdaptiveStop::Budget: return "budget";
    case AdaptiveStop::NonFinite: return "non-finite";
    case AdaptiveStop::Exhausted: return "exhausted";
    case AdaptiveStop::Fixed: return "fixed";
    default: return "tolerance";
  }
}

AdaptiveSparseGridResult adapt_sparse_grid(const LejaInterpolation& leja, const BatchEvaluator& evaluate,
                                           const AdaptiveSparseGridOptions& options) {
  detail::require(std::isfinite(options.tolerance) && options.tolerance > 0, "adapt_sparse_grid", "tolerance",
                  "finite and > 0", options.tolerance);
  detail::require(options.max_nodes >= 1, "adapt_sparse_grid", "max_nodes", ">= 1", options.max_nodes);
  detail::require(options.max_level >= 1 && 2 * options.max_level + 1 <= leja_max_points, "adapt_sparse_grid",
                  "max_level", "in [1, " + std::to_string((leja_max_points - 1) / 2) + "]", options.max_level);
  const int dim = leja.dim();
  GridState grid(leja, evaluate);
  const MultiIndexSet origin = MultiIndexSet::total_degree(dim, 0);
  AdaptiveSparseGridResult result{origin, origin, {}, {}, Expansion(PolynomialBasis(leja.germs(), origin), Eigen::MatrixXd::Zero(1, 1)),
                                  {}, {}, {}, {}, {}, AdaptiveStop::Tolerance};

  std::vector<Index> old{Index(static_cast<std::size_t>(dim), 0)};
  std::map<Index, Surplus> active;  // ordered: ties go to the first in lexicographic order
  bool finite = grid.evaluate_levels(old);
  if (finite) {
    detail::require(options.output_group.empty() || static_cast<int>(options.output_group.size()) == grid.outputs(),
                    "adapt_sparse_grid", "output_group.size()", "0 or the evaluator's outputs", options.output_group.size());
  }

  // Activates the admissible new indices: evaluates them, then their surpluses over O.
  const auto activate = [&](const std::vector<Index>& fresh) {
    if (!grid.evaluate_levels(fresh)) return false;
    const Surplus base = grid.moments(old);
    for (const Index& beta : fresh) {
      std::vector<Index> with = old;
      with.push_back(beta);
      const Surplus m = grid.moments(with);
      active[beta] = {m.mean - base.mean, m.variance - base.variance};
    }
    return true;
  };
  // The forward neighbours of ℓ whose backward neighbours are all in O.
  const auto admissible_neighbours = [&](const Index& ell) {
    const std::set<Index> in_old(old.begin(), old.end());
    std::vector<Index> fresh;
    for (int i = 0; i < dim; ++i) {
      Index beta = ell;
      if (++beta[static_cast<std::size_t>(i)] > options.max_level) continue;
      bool ok = true;
      for (int j = 0; j < dim && ok; ++j) {
        if (beta[static_cast<std::size_t>(j)] == 0) continue;
        Index back = beta;
        --back[static_cast<std::size_t>(j)];
        ok = in_old.count(back) > 0;
      }
      if (ok && active.count(beta) == 0) fresh.push_back(beta);
    }
    return fresh;
  };

  // The points the grid would have with these levels active too.
  const auto new_points = [&](const std::vector<Index>& fresh) {
    std::vector<Index> all = old;
    for (const auto& [ell, surplus] : active) all.push_back(ell);
    all.insert(all.end(), fresh.begin(), fresh.end());
    return static_cast<int>(points_of(all).size());
  };

  std::vector<int> refined;
  if (finite) {
    const std::vector<Index> first = admissible_neighbours(old.front());
    if (new_points(first) > options.max_nodes) {
      result.stop = AdaptiveStop::Budget;
    } else {
      finite = activate(first);
    }
  }
  if (!finite) result.stop = AdaptiveStop::NonFinite;

  while (true) {
    std::vector<Index> all = old;
    for (const auto& [ell, surplus] : active) all.push_back(ell);
    const Expansion full = grid.interpolant(all);
    const Surplus reported = grid.moments(all);
    Eigen::VectorXd mean_error = Eigen::VectorXd::Zero(full.outputs()), variance_error = mean_error;
    const auto count = [&](const Surplus& surplus) {
      mean_error += surplus_tail_factor * surplus.mean.cwiseAbs();
      variance_error += surplus_tail_factor * surplus.variance.cwiseAbs();
    };
    for (const auto& [ell, surplus] : active) count(surplus);
    const Eigen::VectorXd scale = group_scales(reported, options.output_group);
    const auto [mean_relative, variance_relative] = relative(mean_error, variance_error, scale);
    result.history.push_back({refined, grid.nodes(), mean_relative, variance_relative});
    result.set = GridState::point_set(all);
    result.levels = MultiIndexSet::from_indices(all);
    result.values = grid.values_of(result.set);
    result.nodes = leja.nodes(result.set);
    result.expansion = full;
    result.mean = reported.mean;
    result.variance = reported.variance.cwiseMax(0.0);
    result.mean_error = mean_error;
    result.variance_error = variance_error;
    if (!finite || result.stop == AdaptiveStop::Budget) break;
    if (mean_relative <= options.tolerance && variance_relative <= options.tolerance) {
      result.stop = AdaptiveStop::Tolerance;
      break;
    }
    if (active.empty()) {
      result.stop = AdaptiveStop::Exhausted;
      break;
    }
    // The active index with the largest relative surplus (first on ties).
    auto best = active.begin();
    double best_value = -1;
    for (auto it = active.begin(); it != active.end(); ++it) {
      // An index with every coordinate at the cap cannot grow: it stays
      // active, its surplus in the estimate.
      if (*std::min_element(it->first.begin(), it->first.end()) >= options.max_level) continue;
      const auto [m, v] = relative(it->second.mean, it->second.variance, scale);
      const double value = std::isnan(std::max(m, v)) ? 0.0 : std::max(m, v);
      if (value > best_value) best_value = value, best = it;
    }
    if (best_value < 0) {
      result.stop = AdaptiveStop::Exhausted;
      break;
    }
    const Index ell = best->first;
    const Surplus kept = best->second;
    old.push_back(ell);
    active.erase(best);
    const std::vector<Index> fresh = admissible_neighbours(ell);
    if (new_points(fresh) > options.max_nodes) {
      // Undo: the reported grid stays the one whose estimate was computed.
      active[ell] = kept;
      old.pop_back();
      result.stop = AdaptiveStop::Budget;
      break;
    }
    refined = ell;
    // A non-finite value (a failed closed loop) ends the refinement; the
    // grid reported is the one without the failed nodes.
    if (!activate(fresh)) {
      result.stop = AdaptiveStop::NonFinite;
      finite = false;
    }
  }
  return result;
}

AdaptiveSparseGridResult leja_grid(const LejaInterpolation& leja, const MultiIndexSet& points,
                                   const std::vector<std::vector<int>>& lower, const BatchEvaluator& evaluate) {
  detail::require(points.downward_closed(), "leja_grid", "points", "downward closed", "a set with a gap");
  const Eigen::MatrixXd x = leja.nodes(points);
  const Eigen::MatrixXd y = evaluate(x);
  detail::require(y.cols() == x.cols() && y.rows() >= 1, "leja_grid", "the evaluator's result", "outputs × nodes",
                  y.rows());
  // The sparse quadrature's mean and (shifted) variance, as in GridState::moments.
  const auto moments = [&](const MultiIndexSet& set, const Eigen::MatrixXd& values) {
    const Eigen::VectorXd w = leja.quadrature_weights(set);
    const Eigen::VectorXd c = values.col(0);
    const Eigen::MatrixXd shifted = values.colwise() - c;
    const Eigen::VectorXd mean = shifted * w;
    const Eigen::VectorXd second = shifted.array().square().matrix() * w;
    return std::pair<Eigen::VectorXd, Eigen::VectorXd>{mean + c, second - mean.cwiseAbs2()};
  };
  const auto [mean, variance] = moments(points, y);
  AdaptiveSparseGridResult result{points, points, x, y, leja.interpolate(points, y), mean, variance.cwiseMax(0.0),
                                  Eigen::VectorXd::Zero(y.rows()), Eigen::VectorXd::Zero(y.rows()), {},
                                  AdaptiveStop::Fixed};
  if (!lower.empty()) {
    const MultiIndexSet low = MultiIndexSet::from_indices(lower);
    std::map<Index, Eigen::Index> column;
    for (int k = 0; k < points.size(); ++k) column[Index(points.indices().row(k).begin(), points.indices().row(k).end())] = k;
    Eigen::MatrixXd low_values(y.rows(), low.size());
    for (int k = 0; k < low.size(); ++k) {
      const auto it = column.find(Index(low.indices().row(k).begin(), low.indices().row(k).end()));
      detail::require(it != column.end(), "leja_grid", "lower", "a subset of points", "an index outside it");
      low_values.col(k) = y.col(it->second);
    }
    const auto [low_mean, low_variance] = moments(low, low_values);
    result.mean_error = (mean - low_mean).cwiseAbs();
    result.variance_error = (variance - low_variance).cwiseAbs();
  }
  return result;
}

}  // namespace hps::chaos
