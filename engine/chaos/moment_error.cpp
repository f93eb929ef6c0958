#include "hps/chaos/moment_error.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "hps/chaos/detail/checks.hpp"
#include "hps/chaos/projection.hpp"

namespace hps::chaos {

MultiIndexSet resolved_by_tensor_grid(const std::vector<int>& points) {
  std::vector<int> degree;
  for (const int n : points) {
    detail::require(n >= 1, "resolved_by_tensor_grid", "points", ">= 1 per dimension", n);
    degree.push_back(n - 1);
  }
  return MultiIndexSet::tensor(degree);
}

MultiIndexSet resolved_by_smolyak_grid(int dim, int level) {
  detail::require(level >= 0, "resolved_by_smolyak_grid", "level", ">= 0", level);
  return MultiIndexSet::total_degree(dim, level);
}

MomentErrors estimate_moment_errors(const DiscreteSpectrum& resolved, const Eigen::Ref<const Eigen::MatrixXd>& values,
                                    const Expansion& reported) {
  detail::require(values.cols() == resolved.nodes(), "estimate_moment_errors", "values.cols()",
                  "equal to the grid size " + std::to_string(resolved.nodes()), values.cols());
  detail::require(values.rows() == reported.outputs(), "estimate_moment_errors", "values.rows()",
                  "equal to the expansion's outputs " + std::to_string(reported.outputs()), values.rows());

  // The upper half of the resolved degrees and the top two, per dimension.
  const MultiIndexSet& alpha = resolved.basis().indices();
  std::vector<int> highest, half_shell, top_shell;
  for (int i = 0; i < alpha.dim(); ++i) highest.push_back(alpha.max_degree(i));
  for (int k = 0; k < alpha.size(); ++k) {
    bool half = false, top = false;
    for (int i = 0; i < alpha.dim(); ++i) {
      const int m = highest[static_cast<std::size_t>(i)];
      half = half || (m > 0 && alpha(k, i) >= (m + 1) / 2);
      top = top || (m > 0 && alpha(k, i) >= m - 1);
    }
    if (half) half_shell.push_back(k);
    if (top) top_shell.push_back(k);
  }
  const auto energy = [&](const Eigen::Ref<const Eigen::MatrixXd>& s, const std::vector<int>& shell) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(s.cols());
    for (const int k : shell) e += s.row(k).transpose().cwiseAbs2();
    return Eigen::VectorXd(e.cwiseSqrt());
  };
  const auto estimate = [&](const Eigen::Ref<const Eigen::MatrixXd>& s) {
    return Eigen::VectorXd(energy(s, half_shell).cwiseMin(top_energy_factor * energy(s, top_shell)));
  };

  // Discrete spectra of y and of (y − μ)² over the resolved set, in one product.
  const Eigen::Index outputs = values.rows();
  Eigen::MatrixXd stacked(2 * outputs, values.cols());
  stacked.topRows(outputs) = values;
  stacked.bottomRows(outputs) = (values.colwise() - reported.mean()).array().square().matrix();
  const Eigen::MatrixXd both = resolved.of(stacked);
  const auto spectrum = both.leftCols(outputs);
  const auto squared_spectrum = both.rightCols(outputs);

  MomentErrors errors;
  errors.mean = estimate(spectrum);
  // Row 0 of the squared spectrum is the quadrature variance Q[(y − μ)²].
  errors.variance = estimate(squared_spectrum) + (squared_spectrum.row(0).transpose() - reported.variance()).cwiseAbs();
  return errors;
}

MomentErrors estimate_moment_errors(const PolynomialBasis& resolved, const Grid& grid,
                                    const Eigen::Ref<const Eigen::MatrixXd>& values, const Expansion& reported) {
  detail::require(resolved.dim() == grid.dim(), "estimate_moment_errors", "resolved.dim()",
                  "equal to the grid's dimension " + std::to_string(grid.dim()), resolved.dim());
  return estimate_moment_errors(DiscreteSpectrum(resolved, grid), values, reported);
}

}  // namespace hps::chaos
