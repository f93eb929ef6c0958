#include "hps/uq/surrogate_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "hps/chaos/basis_samples.hpp"
#include "hps/chaos/germ.hpp"
#include "hps/uq/order_statistics.hpp"
#include "hps/uq/sample_plan.hpp"

namespace hps::uq {
namespace {

// Instants per task: one product of Φ with 8 · quantities coefficient
// columns. Each task rebuilds Φ from the univariate tables (dim multiplies
// per entry of Φ against 8 · quantities in the product), so fewer instants
// per task cost more; more would leave a core idle at the end.
constexpr int kInstantsPerTask = 8;
// Samples per task while the basis is tabulated.
constexpr Eigen::Index kSamplesPerTask = 4096;

// One thread's scratch and its share of the reductions over instants: the
// per-sample peak |q| and "touched a bound" are merged by max and or, which
// give the same result in any order.
struct Worker {
  Eigen::MatrixXd values;  // samples × (instants of a task · quantities)
  Eigen::MatrixXd peak;    // samples × quantities
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> touched;
  chaos::BasisSamples::Workspace product;
  OrderStatisticsWorkspace order;
  std::vector<double> q_out;
  int valid_instants = 0;
};

}  // namespace

SurrogateAnalysis analyze_surrogate(const Scenario& scenario, const Result& result, const SurrogateOptions& options) {
  if (!result.expansion) throw std::invalid_argument("analyze_surrogate: needs a gPC result");
  if (options.samples < 2) throw std::invalid_argument("analyze_surrogate: needs at least 2 samples");
  if (options.threads < 0) throw std::invalid_argument("analyze_surrogate: threads must be 0 (all cores) or more");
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
  const double nan = std::numeric_limits<double>::quiet_NaN();
  a.quantiles.assign(options.levels.size(), Eigen::MatrixXd::Constant(nq, nt, nan));
  a.p_touch_lower = Eigen::MatrixXd::Constant(nq, nt, nan);
  a.p_touch_upper = Eigen::MatrixXd::Constant(nq, nt, nan);
  a.peak_size = Eigen::VectorXd::Constant(nq, nan);
  a.p_touch_any = Eigen::VectorXd::Constant(nq, nan);

  // The germ samples come from one generator in sample order, so the sample
  // set is the same whatever the thread count.
  Eigen::MatrixXd xi(dim, samples);
  {
    std::mt19937_64 rng = seeded_generator(options.seed, 0x5A5A5A5A5A5A5A5AULL);
    for (Eigen::Index s = 0; s < samples; ++s) {
      for (int d = 0; d < dim; ++d) xi(d, s) = chaos::germ_from_unit(basis.germs()[d], to_unit_interval(rng()));
    }
  }

  chaos::BasisSamples table(basis, samples);
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::info::default_concurrency());
  tbb::enumerable_thread_specific<Worker> workers([&] {
    Worker w;
    w.values.resize(samples, static_cast<Eigen::Index>(kInstantsPerTask) * nq);
    w.peak = Eigen::MatrixXd::Zero(samples, nq);
    w.touched.setConstant(samples, nq, false);
    return w;
  });
  arena.execute([&] {
    // The basis at each germ sample, in factored form (every sample is
    // tabulated alone, so the split does not matter).
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, samples, kSamplesPerTask),
                      [&](const tbb::blocked_range<Eigen::Index>& range) {
                        table.set_samples(range.begin(), xi.middleCols(range.begin(), range.size()));
                      });

    const int tasks = (nt + kInstantsPerTask - 1) / kInstantsPerTask;
    tbb::parallel_for(0, tasks, [&](int task) {
      Worker& w = workers.local();
      const int first = task * kInstantsPerTask, count = std::min(kInstantsPerTask, nt - first);
      const auto coefficients =
          expansion.coefficients().middleCols(static_cast<Eigen::Index>(first) * nq, static_cast<Eigen::Index>(count) * nq);
      auto values = w.values.leftCols(coefficients.cols());
      table.evaluate(coefficients, values, w.product);
      for (int k = first; k < first + count; ++k) {
        const Eigen::Index offset = static_cast<Eigen::Index>(k - first) * nq;
        if (!coefficients.middleCols(offset, nq).allFinite()) continue;
        ++w.valid_instants;
        for (int q = 0; q < nq; ++q) {
          auto v = values.col(offset + q);
          if (options.clip_inputs && q >= scenario.model->nx()) v = v.cwiseMax(a.lower_bound(q)).cwiseMin(a.upper_bound(q));
          const double low = a.lower_bound(q) + tolerance(q), high = a.upper_bound(q) - tolerance(q);
          std::int64_t below = 0, above = 0;
          for (Eigen::Index s = 0; s < samples; ++s) {
            const double x = v(s);
            w.peak(s, q) = std::max(w.peak(s, q), std::abs(x));
            const bool is_low = x <= low, is_high = x >= high;
            below += is_low;
            above += is_high;
            w.touched(s, q) = w.touched(s, q) || is_low || is_high;
          }
          a.p_touch_lower(q, k) = static_cast<double>(below) / static_cast<double>(samples);
          a.p_touch_upper(q, k) = static_cast<double>(above) / static_cast<double>(samples);
          // The column's order is not needed any more: the selection may reorder it.
          w.q_out.resize(options.levels.size());
          type7_quantiles(std::span<double>(v.data(), static_cast<std::size_t>(samples)), options.levels, w.q_out, w.order);
          for (std::size_t l = 0; l < w.q_out.size(); ++l) a.quantiles[l](q, k) = w.q_out[l];
        }
      }
    });
  });

  int valid_instants = 0;
  Eigen::MatrixXd peak = Eigen::MatrixXd::Zero(samples, nq);
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> touched =
      Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(samples, nq, false);
  for (const Worker& w : workers) {
    valid_instants += w.valid_instants;
    peak = peak.cwiseMax(w.peak);
    touched = touched || w.touched;
  }
  if (valid_instants > 0) {
    OrderStatisticsWorkspace order;
    const std::vector<double> level{options.sizing_probability};
    std::vector<double> q_out(1);
    for (int q = 0; q < nq; ++q) {
      type7_quantiles(std::span<double>(peak.col(q).data(), static_cast<std::size_t>(samples)), level, q_out, order);
      a.peak_size(q) = q_out[0];
      a.p_touch_any(q) = static_cast<double>(touched.col(q).count()) / static_cast<double>(samples);
    }
  }
  return a;
}

}  // namespace hps::uq
