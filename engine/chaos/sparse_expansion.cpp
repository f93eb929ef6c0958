#include "hps/chaos/sparse_expansion.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "hps/chaos/multi_index_set.hpp"
#include "hps/chaos/polynomial_basis.hpp"

namespace hps::chaos {
namespace {

void check(const std::vector<Germ>& germs, const Eigen::MatrixXd& xi, const Eigen::MatrixXd& values,
           const std::vector<int>& group, const SparseExpansionOptions& options) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("fit_sparse_expansion: " + what); };
  if (germs.empty() || xi.rows() != static_cast<Eigen::Index>(germs.size())) fail("expected one germ per row of xi");
  if (xi.cols() != values.cols()) fail("expected one column of values per run");
  if (static_cast<Eigen::Index>(group.size()) != values.rows()) fail("expected one group per output");
  if (std::any_of(group.begin(), group.end(), [](int g) { return g < 0; })) fail("expected groups >= 0");
  if (options.max_degree < 1 || options.max_degree > 30) fail("max_degree must be in [1, 30]");
  if (!(options.q > 0.0 && options.q <= 1.0)) fail("q must be in (0, 1]");
  if (options.max_candidates < 2) fail("max_candidates must be at least 2");
  if (!(options.retained_variance > 0.0 && options.retained_variance <= 1.0)) fail("retained_variance must be in (0, 1]");
  if (options.max_components < 1) fail("max_components must be at least 1");
  if (!(options.spread_floor > 0.0 && options.spread_floor <= 1.0)) fail("spread_floor must be in (0, 1]");
  if (!xi.allFinite() || !values.allFinite()) fail("a run's point or value is not finite");
}

Eigen::MatrixXd basis_at(const PolynomialBasis& basis, const Eigen::MatrixXd& xi) {
  Eigen::MatrixXd psi(xi.cols(), basis.size());
  PolynomialBasis::Workspace workspace = basis.make_workspace();
  Eigen::VectorXd phi(basis.size());
  for (Eigen::Index n = 0; n < xi.cols(); ++n) {
    basis.evaluate(xi.col(n), phi, workspace);
    psi.row(n) = phi.transpose();
  }
  return psi;
}

// The rows of `values` in group g, as N × K columns.
Eigen::MatrixXd group_outputs(const Eigen::MatrixXd& values, const std::vector<int>& group, int g) {
  std::vector<Eigen::Index> rows;
  for (std::size_t o = 0; o < group.size(); ++o) {
    if (group[o] == g) rows.push_back(static_cast<Eigen::Index>(o));
  }
  Eigen::MatrixXd y(values.cols(), static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) y.col(static_cast<Eigen::Index>(k)) = values.row(rows[k]).transpose();
  return y;
}

// The principal-component scores of the spread-scaled outputs.
Eigen::MatrixXd component_scores(const Eigen::MatrixXd& y, const SparseExpansionOptions& options) {
  const Eigen::RowVectorXd mean = y.colwise().mean();
  Eigen::MatrixXd centred = y.rowwise() - mean;
  const Eigen::RowVectorXd spread =
      (centred.colwise().squaredNorm() / static_cast<double>(y.rows() - 1)).cwiseSqrt();
  if (!(spread.maxCoeff() > 0.0)) return Eigen::MatrixXd(y.rows(), 0);  // constant outputs
  const double floor = options.spread_floor * spread.maxCoeff();
  for (Eigen::Index k = 0; k < centred.cols(); ++k) centred.col(k) /= std::max(spread(k), floor);
  // The scores U·S of the thin SVD are centred·V, with V the eigenvectors of
  // the K × K Gram matrix and S² its eigenvalues, which is cheaper than the
  // SVD of the N × K matrix. A component of power p is accurate to about
  // 1e-16 / p of the total's; the least accurate are the last kept, whose
  // share of the scores is as small as p. The term choice depends only on
  // the span of the kept scores, not on their signs or order.
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(centred.cols(), centred.cols());
  gram.selfadjointView<Eigen::Lower>().rankUpdate(centred.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  const Eigen::VectorXd power = eigen.eigenvalues().reverse().cwiseMax(0.0);  // largest first
  const double total = power.sum();
  Eigen::Index kept = 0;
  double sum = 0.0;
  while (kept < power.size() && kept < options.max_components && sum < options.retained_variance * total) {
    sum += power(kept++);
  }
  return centred * eigen.eigenvectors().rightCols(kept).rowwise().reverse();
}

// Writes group g's coefficients c (|rows| × its outputs) into the
// expansion's rows `rows`, at the columns of the group's outputs.
void place(const Eigen::MatrixXd& c, const std::vector<int>& rows, const std::vector<int>& group, int g,
           Eigen::MatrixXd& coefficients) {
  Eigen::Index column = 0;
  for (std::size_t o = 0; o < group.size(); ++o) {
    if (group[o] != g) continue;
    for (std::size_t t = 0; t < rows.size(); ++t) {
      coefficients(rows[t], static_cast<Eigen::Index>(o)) = c(static_cast<Eigen::Index>(t), column);
    }
    ++column;
  }
}

}  // namespace

SparseExpansionFit fit_sparse_expansion(const std::vector<Germ>& germs, const Eigen::MatrixXd& xi,
                                        const Eigen::MatrixXd& values, const std::vector<int>& group,
                                        const SparseExpansionOptions& options) {
  check(germs, xi, values, group, options);
  const int dim = static_cast<int>(germs.size());
  const int groups = group.empty() ? 0 : *std::max_element(group.begin(), group.end()) + 1;
  int top_degree = options.max_degree;
  while (top_degree > 1 && MultiIndexSet::hyperbolic(dim, top_degree, options.q).size() > options.max_candidates) {
    --top_degree;
  }
  const MultiIndexSet top = MultiIndexSet::hyperbolic(dim, top_degree, options.q);
  const Eigen::MatrixXd psi = basis_at(PolynomialBasis(germs, top), xi);
  // Each candidate's hyperbolic norm: the candidates of degree p are those
  // with norm ≤ p (the set at p is a subset of the set at p + 1).
  Eigen::VectorXd norm(top.size());
  for (int k = 0; k < top.size(); ++k) {
    double s = 0.0;
    for (int i = 0; i < dim; ++i) s += std::pow(static_cast<double>(top(k, i)), options.q);
    norm(k) = std::pow(s, 1.0 / options.q);
  }

  std::vector<SparseGroupFit> fits(static_cast<std::size_t>(groups));
  std::vector<std::vector<int>> top_terms(static_cast<std::size_t>(groups));
  std::vector<Eigen::MatrixXd> outputs(static_cast<std::size_t>(groups));
  const auto fit_group = [&](int g) {
    outputs[g] = group_outputs(values, group, g);
    const Eigen::MatrixXd scores = component_scores(outputs[g], options);
    SparseGroupFit& fit = fits[g];
    fit.components = static_cast<int>(scores.cols());
    top_terms[g] = {0};
    if (scores.cols() == 0) return;  // constant outputs: the mean is the fit
    int worse = 0;
    for (int p = 1; p <= top_degree; ++p) {
      std::vector<int> columns;
      for (int k = 0; k < top.size(); ++k) {
        if (norm(k) <= p + 1e-9) columns.push_back(k);
      }
      Eigen::MatrixXd candidates(psi.rows(), static_cast<Eigen::Index>(columns.size()));
      for (std::size_t c = 0; c < columns.size(); ++c) candidates.col(static_cast<Eigen::Index>(c)) = psi.col(columns[c]);
      const SparseSelection selection = select_terms(candidates, scores, options.regression);
      if (fit.degree == 0 || selection.loo_error < fit.loo_error) {
        fit.degree = p;
        fit.loo_error = selection.loo_error;
        top_terms[g].clear();
        for (const int t : selection.terms) top_terms[g].push_back(columns[static_cast<std::size_t>(t)]);
        worse = 0;
      } else if (++worse >= 2) {
        break;
      }
    }
  };
  if (options.parallel_for) {
    options.parallel_for(groups, fit_group);
  } else {
    for (int g = 0; g < groups; ++g) fit_group(g);
  }

  // The union of the groups' terms, in the candidate set's (graded) order.
  std::vector<int> used;
  for (const auto& terms : top_terms) used.insert(used.end(), terms.begin(), terms.end());
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::vector<std::vector<int>> indices;
  std::map<int, int> row_of;
  for (const int k : used) {
    row_of[k] = static_cast<int>(indices.size());
    indices.emplace_back(top.indices().row(k).begin(), top.indices().row(k).end());
  }
  const MultiIndexSet set = MultiIndexSet::from_indices(indices);
  for (int k = 0; k < set.size(); ++k) {
    for (int i = 0; i < dim; ++i) {
      if (set(k, i) != indices[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)]) {
        throw std::logic_error("fit_sparse_expansion: the union of terms is not in graded order");
      }
    }
  }
  Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero(set.size(), values.rows());
  for (int g = 0; g < groups; ++g) {
    const Eigen::MatrixXd c = least_squares(psi, top_terms[g], outputs[g]);
    std::vector<int> rows;
    for (const int t : top_terms[g]) rows.push_back(row_of.at(t));
    place(c, rows, group, g, coefficients);
    fits[g].terms = std::move(rows);
  }
  return {Expansion(PolynomialBasis(germs, set), std::move(coefficients)), std::move(fits)};
}

}  // namespace hps::chaos
