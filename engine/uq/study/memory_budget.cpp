#include "hps/uq/study/memory_budget.hpp"

#include <string>

#include "hps/invalid_setting.hpp"
#include "hps/uq/study/bounded_file.hpp"

namespace hps::uq {
namespace {

void require_memory(const char* key, double bytes, const std::string& what, const std::string& instead) {
  if (bytes <= kMemoryBudgetBytes) return;
  throw InvalidSetting(key, what + " needs " + byte_size_text(bytes) + " of memory, more than the " +
                                     byte_size_text(kMemoryBudgetBytes) + " a study may use; " + instead);
}

}  // namespace

void check_study_memory(const Scenario& scenario, const RunOptions& options) {
  const double dimension = scenario.dimension();
  const double quantities = static_cast<double>(scenario.quantity_names().size());
  const double instants = scenario.problem.steps() + 1.0;
  const double trajectory = quantities * instants * sizeof(double);
  const double mc_samples = static_cast<double>(options.mc.samples);
  if (options.mc.sampling == Sampling::LatinHypercube) {
    require_memory("study.mc.samples", mc_samples * dimension * sizeof(std::int64_t),
            "a Latin hypercube design of " + std::to_string(options.mc.samples) + " samples",
            "choose fewer samples or sampling \"random\" or \"sobol\", which need no design");
  }
  if (options.method == Method::MonteCarlo && (options.keep_samples || options.mc.control_variate)) {
    // A control variate holds the trajectories twice while it fits them.
    require_memory(options.keep_samples ? "keep_samples" : "study.mc.control_variate",
                   (options.mc.control_variate ? 2.0 : 1.0) * mc_samples * trajectory,
                   "keeping every trajectory of " + std::to_string(options.mc.samples) + " samples",
                   "keep fewer samples (a smaller --samples)");
  }
  if (options.method == Method::MonteCarlo && options.mc.sobol) {
    require_memory("study.mc.samples", (dimension + 2.0) * mc_samples * trajectory,
                   "the trajectories of " + std::to_string(options.mc.samples) + " rows of the pick-freeze design",
                   "choose fewer samples (--samples)");
  }
  const GpcOptions g = resolve_algorithm(options, scenario.dimension()).gpc;
  if (options.method == Method::Gpc && (g.algorithm == GpcAlgorithm::Regression ||
                                        (g.algorithm == GpcAlgorithm::KinkSplit && dimension >= kKinkRegressionDimension))) {
    require_memory("study.gpc.max_runs", 3.0 * static_cast<double>(g.max_runs) * trajectory,
                   "a sparse regression on " + std::to_string(g.max_runs) + " closed loops",
                   "choose fewer runs (--max-runs)");
  }
  if (options.method == Method::Gpc && g.algorithm == GpcAlgorithm::Grid && g.grid == GridKind::Tensor &&
      scenario.dimension() > 0) {
    // The root of the reduction holds every node's trajectory, and the
    // checkpoint encodes a copy of it.
    double nodes = 1;
    for (int d = 0; d < scenario.dimension(); ++d) {
      nodes *= g.points.size() == 1 ? g.points[0] : g.points[static_cast<std::size_t>(d)];
    }
    const double kept = options.keep_samples ? 1.0 : 0.0;
    require_memory("study.gpc.points", nodes * (2.0 + kept) * (trajectory + (2.0 * dimension + 8.0) * sizeof(double)),
            "a tensor grid of " + std::to_string(static_cast<long long>(nodes)) + " nodes",
            "choose fewer points per parameter, or a Smolyak grid");
  }
}

double surrogate_memory_bytes(int dimension, int basis_rows, int quantities, std::int64_t samples) {
  // The values of a block of 8 instants, and each sample's lowest and
  // highest value of each quantity so far.
  const double per_sample = dimension + basis_rows + 10.0 * quantities;
  return static_cast<double>(samples) * per_sample * sizeof(double);
}

void check_surrogate_memory(const char* key, int dimension, int basis_rows, int quantities, std::int64_t samples) {
  require_memory(key, surrogate_memory_bytes(dimension, basis_rows, quantities, samples),
          "sampling the surrogate " + std::to_string(samples) + " times", "choose fewer surrogate samples");
}

}  // namespace hps::uq
