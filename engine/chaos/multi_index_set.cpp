#include "hps/chaos/multi_index_set.hpp"

#include <cmath>
#include <functional>
#include <algorithm>
#include <numeric>
#include <set>
#include <string>

#include "hps/chaos/detail/checks.hpp"

namespace hps::chaos {
namespace {

using Accept = std::function<bool(const std::vector<int>&)>;

// Appends every α with |α| = remaining, α_i ≤ bound[i], in reverse
// lexicographic order (coordinate `pos` from high to low).
void compositions(std::size_t pos, int remaining, const std::vector<int>& bound,
                  std::vector<int>& alpha, const Accept& accept, std::vector<int>& out) {
  if (pos + 1 == alpha.size()) {
    if (remaining > bound[pos]) return;
    alpha[pos] = remaining;
    if (accept(alpha)) out.insert(out.end(), alpha.begin(), alpha.end());
    return;
  }
  for (int v = std::min(remaining, bound[pos]); v >= 0; --v) {
    alpha[pos] = v;
    compositions(pos + 1, remaining - v, bound, alpha, accept, out);
  }
}

// Graded enumeration: one total degree after another up to max_total.
MultiIndexSet::IndexMatrix graded(const std::vector<int>& bound, int max_total,
                                  const Accept& accept) {
  std::vector<int> flat, alpha(bound.size(), 0);
  for (int t = 0; t <= max_total; ++t) compositions(0, t, bound, alpha, accept, flat);
  const auto dim = static_cast<Eigen::Index>(bound.size());
  const auto rows = static_cast<Eigen::Index>(flat.size()) / dim;
  return Eigen::Map<const MultiIndexSet::IndexMatrix>(flat.data(), rows, dim);
}

void require_dim_and_degree(const char* where, int dim, int p) {
  detail::require(dim >= 1, where, "dim", ">= 1", dim);
  detail::require(p >= 0, where, "p (degree)", ">= 0", p);
}

}  // namespace

MultiIndexSet MultiIndexSet::total_degree(int dim, int p) {
  require_dim_and_degree("MultiIndexSet::total_degree", dim, p);
  const std::vector<int> bound(static_cast<std::size_t>(dim), p);
  return MultiIndexSet(graded(bound, p, [](const std::vector<int>&) { return true; }));
}

MultiIndexSet MultiIndexSet::tensor(const std::vector<int>& max_degree_per_dim) {
  detail::require(!max_degree_per_dim.empty(), "MultiIndexSet::tensor", "max_degree_per_dim.size()",
                  ">= 1", max_degree_per_dim.size());
  for (const int m : max_degree_per_dim)
    detail::require(m >= 0, "MultiIndexSet::tensor", "max_degree_per_dim[i]", ">= 0", m);
  const int max_total = std::accumulate(max_degree_per_dim.begin(), max_degree_per_dim.end(), 0);
  return MultiIndexSet(
      graded(max_degree_per_dim, max_total, [](const std::vector<int>&) { return true; }));
}

MultiIndexSet MultiIndexSet::hyperbolic(int dim, int p, double q) {
  require_dim_and_degree("MultiIndexSet::hyperbolic", dim, p);
  detail::require(q > 0 && q <= 1, "MultiIndexSet::hyperbolic", "q", "in (0, 1]", q);
  // ‖α‖_q ≥ ‖α‖_1 for q ≤ 1, so the set lies inside the total-degree set.
  // Compared as Σ α_i^q ≤ p^q with a relative slack of 1e-12, because the
  // boundary is often hit exactly (e.g. α = (1, 1), p = 4, q = 1/2) and
  // pow() rounds either way.
  const double limit = std::pow(static_cast<double>(p), q) * (1 + 1e-12);
  const std::vector<int> bound(static_cast<std::size_t>(dim), p);
  return MultiIndexSet(graded(bound, p, [&](const std::vector<int>& alpha) {
    double s = 0;
    for (const int a : alpha) s += a > 0 ? std::pow(static_cast<double>(a), q) : 0.0;
    return s <= limit;
  }));
}

MultiIndexSet MultiIndexSet::from_indices(const std::vector<std::vector<int>>& indices) {
  detail::require(!indices.empty(), "MultiIndexSet::from_indices", "indices.size()", ">= 1", indices.size());
  const std::size_t dim = indices.front().size();
  detail::require(dim >= 1, "MultiIndexSet::from_indices", "indices[0].size()", ">= 1", dim);
  std::vector<std::vector<int>> sorted = indices;
  for (const std::vector<int>& alpha : sorted) {
    detail::require(alpha.size() == dim, "MultiIndexSet::from_indices", "indices[k].size()",
                    "the same for every k (" + std::to_string(dim) + ")", alpha.size());
    for (const int a : alpha) detail::require(a >= 0, "MultiIndexSet::from_indices", "indices[k][i]", ">= 0", a);
  }
  // Graded, then reverse lexicographic: the order graded() enumerates in.
  const auto before = [](const std::vector<int>& a, const std::vector<int>& b) {
    const int ta = std::accumulate(a.begin(), a.end(), 0), tb = std::accumulate(b.begin(), b.end(), 0);
    if (ta != tb) return ta < tb;
    return std::lexicographical_compare(b.begin(), b.end(), a.begin(), a.end());
  };
  std::sort(sorted.begin(), sorted.end(), before);
  detail::require(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end(), "MultiIndexSet::from_indices",
                  "indices", "distinct", "a repeated multi-index");
  IndexMatrix matrix(static_cast<Eigen::Index>(sorted.size()), static_cast<Eigen::Index>(dim));
  for (std::size_t k = 0; k < sorted.size(); ++k)
    for (std::size_t i = 0; i < dim; ++i)
      matrix(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) = sorted[k][i];
  return MultiIndexSet(std::move(matrix));
}

bool MultiIndexSet::downward_closed() const {
  std::set<std::vector<int>> members;
  for (int k = 0; k < size(); ++k) members.insert(std::vector<int>(indices_.row(k).begin(), indices_.row(k).end()));
  for (std::vector<int> alpha : members) {
    for (std::size_t i = 0; i < alpha.size(); ++i) {
      if (alpha[i] == 0) continue;
      --alpha[i];
      if (members.count(alpha) == 0) return false;
      ++alpha[i];
    }
  }
  return true;
}

int MultiIndexSet::max_degree(int i) const {
  detail::require(i >= 0 && i < dim(), "MultiIndexSet::max_degree", "i", "in [0, dim)", i);
  return indices_.col(i).maxCoeff();
}

int MultiIndexSet::max_total_degree() const { return indices_.rowwise().sum().maxCoeff(); }

}  // namespace hps::chaos
