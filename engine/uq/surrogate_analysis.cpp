#include "hps/uq/surrogate_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hps/chaos/germ.hpp"
#include "hps/uq/sample_plan.hpp"

namespace hps::uq {
namespace {

// Type-7 (linear interpolation) quantiles of `values` at increasing levels,
// by successive partial sorts.
void quantiles_of(std::vector<double>& values, const std::vector<double>& levels, std::vector<double>& out) {
  const std::size_t n = values.size();
  auto begin = values.begin();
  out.resize(levels.size());
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const double position = levels[i] * static_cast<double>(n - 1);
    const auto lo = static_cast<std::size_t>(std::floor(position));
    const std::size_t hi = std::min(lo + 1, n - 1);
    std::nth_element(begin, values.begin() + static_cast<std::ptrdiff_t>(lo), values.end());
    const double a = values[lo];
    const double b = hi == lo ? a : *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(lo) + 1, values.end());
    out[i] = a + (position - static_cast<double>(lo)) * (b - a);
    begin = values.begin() + static_cast<std::ptrdiff_t>(lo);
  }
}

}  // namespace

SurrogateAnalysis analyze_surrogate(const Scenario& scenario, const Result& result, const SurrogateOptions& options) {
  if (!result.expansion) throw std::invalid_argument("analyze_surrogate: needs a gPC result");
  if (options.samples < 2) throw std::invalid_argument("analyze_surrogate: needs at least 2 samples");
  if (!std::is_sorted(options.levels.begin(), options.levels.end()) ||
      std::any_of(options.levels.begin(), options.levels.end(), [](double p) { return !(p >= 0.0 && p <= 1.0); })) {
    throw std::invalid_argument("analyze_surrogate: levels must be increasing probabilities");
  }
  const chaos::Expansion& expansion = *result.expansion;
  const chaos::PolynomialBasis& basis = expansion.basis();
  const int nq = result.quantity_count(), nt = result.instant_count(), dim = basis.dim();
  const auto samples = static_cast<Eigen::Index>(options.samples);
  const mpc::MpcProblem& p = scenario.problem;

  SurrogateAnalysis a;
  a.samples = options.samples;
  a.levels = options.levels;
  a.sizing_probability = options.sizing_probability;
  a.lower_bound.resize(nq);
  a.upper_bound.resize(nq);
  a.lower_bound << p.state_lower, p.input_lower;
  a.upper_bound << p.state_upper, p.input_upper;
  const Eigen::VectorXd tolerance = options.touch_tolerance * (a.upper_bound - a.lower_bound);

  // Φ(s, k): the basis at each germ sample.
  Eigen::MatrixXd phi(samples, basis.size());
  {
    std::mt19937_64 rng = seeded_generator(options.seed, 0x5A5A5A5A5A5A5A5AULL);
    chaos::PolynomialBasis::Workspace workspace = basis.make_workspace();
    Eigen::VectorXd xi(dim), row(basis.size());
    for (Eigen::Index s = 0; s < samples; ++s) {
      for (int d = 0; d < dim; ++d) xi(d) = chaos::germ_from_unit(basis.germs()[d], to_unit_interval(rng()));
      basis.evaluate(xi, row, workspace);
      phi.row(s) = row.transpose();
    }
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  a.quantiles.assign(options.levels.size(), Eigen::MatrixXd::Constant(nq, nt, nan));
  a.p_touch_lower = Eigen::MatrixXd::Constant(nq, nt, nan);
  a.p_touch_upper = Eigen::MatrixXd::Constant(nq, nt, nan);
  Eigen::MatrixXd peak = Eigen::MatrixXd::Zero(samples, nq);
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> touched = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(samples, nq, false);
  // Instants in blocks, so that the surrogate's evaluation is one efficient
  // matrix product per block.
  constexpr int block = 16;
  Eigen::MatrixXd values;
  std::vector<double> column(static_cast<std::size_t>(samples)), q_out;
  int valid_instants = 0;
  for (int first = 0; first < nt; first += block) {
    const int count = std::min(block, nt - first);
    const auto coefficients =
        expansion.coefficients().middleCols(static_cast<Eigen::Index>(first) * nq, static_cast<Eigen::Index>(count) * nq);
    values.noalias() = phi * coefficients;
    for (int k = first; k < first + count; ++k) {
      const Eigen::Index offset = static_cast<Eigen::Index>(k - first) * nq;
      if (!coefficients.middleCols(offset, nq).allFinite()) continue;
      ++valid_instants;
      for (int q = 0; q < nq; ++q) {
        const auto v_col = values.col(offset + q);
        std::int64_t below = 0, above = 0;
        const bool clip = options.clip_inputs && q >= scenario.model->nx();
        for (Eigen::Index s = 0; s < samples; ++s) {
          const double v = clip ? std::clamp(v_col(s), a.lower_bound(q), a.upper_bound(q)) : v_col(s);
          column[static_cast<std::size_t>(s)] = v;
          peak(s, q) = std::max(peak(s, q), std::abs(v));
          const bool low = v <= a.lower_bound(q) + tolerance(q), high = v >= a.upper_bound(q) - tolerance(q);
          below += low;
          above += high;
          touched(s, q) = touched(s, q) || low || high;
        }
        a.p_touch_lower(q, k) = static_cast<double>(below) / static_cast<double>(samples);
        a.p_touch_upper(q, k) = static_cast<double>(above) / static_cast<double>(samples);
        quantiles_of(column, options.levels, q_out);
        for (std::size_t l = 0; l < q_out.size(); ++l) a.quantiles[l](q, k) = q_out[l];
      }
    }
  }
  a.peak_size = Eigen::VectorXd::Constant(nq, nan);
  a.p_touch_any = Eigen::VectorXd::Constant(nq, nan);
  if (valid_instants > 0) {
    for (int q = 0; q < nq; ++q) {
      for (Eigen::Index s = 0; s < samples; ++s) column[static_cast<std::size_t>(s)] = peak(s, q);
      quantiles_of(column, {options.sizing_probability}, q_out);
      a.peak_size(q) = q_out[0];
      a.p_touch_any(q) = static_cast<double>(touched.col(q).count()) / static_cast<double>(samples);
    }
  }
  return a;
}

}  // namespace hps::uq
