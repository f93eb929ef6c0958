#include "hps/uq/methods/control_variate_mc.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "hps/log.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/methods/sparse_fit.hpp"

namespace hps::uq {

double median_variance_reduction(std::vector<double> ratios) {
  if (ratios.empty()) return 0.0;
  const auto middle = ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2);
  std::nth_element(ratios.begin(), middle, ratios.end());
  return *middle;
}

RunOptions control_variate_plain_study(const RunOptions& options) {
  if (options.method != Method::MonteCarlo || !options.mc.control_variate) {
    throw InvalidSetting("study.mc.control_variate", "expected Monte Carlo with a control variate");
  }
  RunOptions plain = options;
  plain.mc.control_variate = false;
  plain.keep_samples = true;
  plain.identity.push_back({"study.mc.control_variate", "true"});
  return plain;
}

Result apply_control_variate(const Scenario& scenario, const RunOptions& options, Result plain, RunSummary& s) {
  Result result = std::move(plain);

  const int quantities = result.quantity_count(), instants = result.instant_count(), dim = scenario.dimension();
  std::vector<const SampleRecord*> good;
  for (const SampleRecord& r : result.samples) {
    if (!r.failed && r.values.allFinite()) good.push_back(&r);
  }
  const auto n = static_cast<Eigen::Index>(good.size());
  Eigen::MatrixXd xi(dim, n), values(static_cast<Eigen::Index>(quantities) * instants, n);
  const std::vector<chaos::Germ> germs = scenario.germs();
  for (Eigen::Index j = 0; j < n; ++j) {
    const SampleRecord& r = *good[static_cast<std::size_t>(j)];
    for (int i = 0; i < dim; ++i) xi(i, j) = chaos::germ_from_unit(germs[static_cast<std::size_t>(i)], r.xi(i));
    values.col(j) = Eigen::Map<const Eigen::VectorXd>(r.values.data(), r.values.size());
  }
  if (n >= 20) {
    const SparseStudyFit fit =
        fit_closed_loops(germs, xi, values, quantities, options.gpc, parallel_for_on_threads(thread_count(options)));
    const chaos::ControlVariateEstimate& cv = fit.moments;
    const auto reshape = [&](const Eigen::VectorXd& v) {
      return Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(v.data(), quantities, instants));
    };
    result.mean = reshape(cv.mean);
    result.variance = reshape(cv.variance.cwiseMax(0.0));
    result.mean_standard_error = reshape(cv.mean_standard_error);
    result.variance_standard_error = reshape(cv.variance_standard_error);
    // Where the quantity varies above the closed loops' resolution.
    std::vector<double> mean_ratio, variance_ratio;
    for (Eigen::Index o = 0; o < values.rows(); ++o) {
      const int q = static_cast<int>(o % quantities);
      const double floor = result.resolution.size() == quantities ? result.resolution(q) : 0.0;
      if (!(std::sqrt(cv.plain_variance(o)) > floor) || !(cv.mean_standard_error(o) > 0.0) ||
          !(cv.variance_standard_error(o) > 0.0)) {
        continue;
      }
      mean_ratio.push_back(std::pow(cv.plain_mean_standard_error(o) / cv.mean_standard_error(o), 2));
      variance_ratio.push_back(std::pow(cv.plain_variance_standard_error(o) / cv.variance_standard_error(o), 2));
    }
    s.mean_variance_reduction = median_variance_reduction(mean_ratio);
    s.variance_variance_reduction = median_variance_reduction(variance_ratio);
    s.sparse_fits = sparse_fit_report(fit.fit, result.quantities);
  } else {
    engine_log()->warn("control variate: only {} samples succeeded (at least 20 needed); plain Monte Carlo reported",
                       n);
  }
  if (!options.keep_samples) result.samples.clear();
  return result;
}

}  // namespace hps::uq
