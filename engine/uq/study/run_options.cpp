#include "hps/uq/study/run_options.hpp"

#include <string>

#include <oneapi/tbb/info.h>

namespace hps::uq {

bool runs_in_blocks(const RunOptions& options) {
  return (options.method == Method::MonteCarlo && !options.mc.sobol) ||
         (options.gpc.algorithm == GpcAlgorithm::Grid && options.gpc.rule == RuleKind::Gauss);
}

std::string one_process_study(const RunOptions& options) {
  if (options.method == Method::MonteCarlo) {
    return options.mc.sobol ? "Monte Carlo Sobol indices (--sobol)" : "Monte Carlo with a control variate (--control-variate)";
  }
  switch (options.gpc.algorithm) {
    case GpcAlgorithm::KinkSplit: return "gPC split at kinks (--kinks)";
    case GpcAlgorithm::Regression: return "gPC by sparse regression (--regression)";
    case GpcAlgorithm::Automatic: return "gPC chosen by the budget (--max-runs)";
    default: return "gPC on Leja points (--tolerance or rule = \"leja\")";
  }
}

RunOptions resolve_algorithm(const RunOptions& options, int dimension, std::string* why) {
  if (options.method != Method::Gpc || options.gpc.algorithm != GpcAlgorithm::Automatic) return options;
  RunOptions resolved = options;
  GpcOptions& g = resolved.gpc;
  // A tensor grid while it affords the paper's 6 Gauss points per parameter
  // (it is exact and needs no fit); beyond, the split at kinks, which asks
  // an axial pilot whether an input bound switches at a θ-dependent step and
  // cuts there, and otherwise spends the budget on the sparse regression:
  // both cost what the budget says, whatever the dimension.
  std::int64_t points = 1;
  while (points < 12) {
    std::int64_t size = 1;
    for (int d = 0; d < dimension && size <= g.max_runs; ++d) size *= points + 1;
    if (size > g.max_runs) break;
    ++points;
  }
  if (dimension >= 1 && points >= 6) {
    g.algorithm = GpcAlgorithm::Grid;
    g.grid = GridKind::Tensor;
    g.rule = RuleKind::Gauss;
    g.points = {static_cast<int>(points)};
    g.order = static_cast<int>(points) - 1;
    g.basis = BasisKind::TotalDegree;
    if (why) {
      *why = std::to_string(dimension) + " parameter(s): a tensor Gauss grid of " + std::to_string(points) +
             " points each fits in " + std::to_string(options.gpc.max_runs) + " closed loops";
    }
  } else if (dimension >= kKinkRegressionDimension && g.max_runs >= 2 * dimension + 1 + kMinimumSlabRuns) {
    g.algorithm = GpcAlgorithm::KinkSplit;
    if (why) {
      *why = std::to_string(dimension) + " parameters: a tensor grid of 6 points each would need more than " +
             std::to_string(options.gpc.max_runs) + " closed loops; an axial pilot of " +
             std::to_string(2 * dimension + 1) + " runs, then sparse regressions split at the switch it finds (one "
             "regression where it finds none)";
    }
  } else {
    g.algorithm = GpcAlgorithm::Regression;
    if (why) {
      *why = std::to_string(dimension) + " parameters: a tensor grid of 6 points each would need more than " +
             std::to_string(options.gpc.max_runs) + " closed loops; sparse regression on " +
             std::to_string(options.gpc.max_runs) + " runs instead";
    }
  }
  return resolved;
}

int thread_count(const RunOptions& options) {
  return options.threads > 0 ? options.threads : tbb::info::default_concurrency();
}

const char* method_name(Method method) { return method == Method::Gpc ? "gpc" : "mc"; }
const char* algorithm_name(GpcAlgorithm algorithm) {
  switch (algorithm) {
    case GpcAlgorithm::Adaptive: return "adaptive";
    case GpcAlgorithm::KinkSplit: return "kinks";
    case GpcAlgorithm::Regression: return "regression";
    case GpcAlgorithm::Automatic: return "auto";
    default: return "grid";
  }
}
const char* grid_name(GridKind grid) { return grid == GridKind::Tensor ? "tensor" : "smolyak"; }
const char* basis_name(BasisKind basis) {
  switch (basis) {
    case BasisKind::Tensor: return "tensor";
    case BasisKind::Hyperbolic: return "hyperbolic";
    default: return "total";
  }
}
const char* rule_name(RuleKind rule) { return rule == RuleKind::Leja ? "leja" : "gauss"; }
const char* pilot_name(PilotKind pilot) { return pilot == PilotKind::Gauss ? "gauss" : "corners"; }
const char* sampling_name(Sampling sampling) {
  switch (sampling) {
    case Sampling::LatinHypercube: return "lhs";
    case Sampling::Sobol: return "sobol";
    default: return "random";
  }
}

namespace {

// The enumerator whose name is `name`, trying each of `values`.
template <class Enum, std::size_t n>
std::optional<Enum> by_name(std::string_view name, const Enum (&values)[n], const char* (*name_of)(Enum)) {
  for (const Enum v : values) {
    if (name == name_of(v)) return v;
  }
  return std::nullopt;
}

}  // namespace

std::optional<Method> parse_method(std::string_view name) {
  static constexpr Method all[] = {Method::Gpc, Method::MonteCarlo};
  return by_name(name, all, method_name);
}
std::optional<GridKind> parse_grid(std::string_view name) {
  static constexpr GridKind all[] = {GridKind::Tensor, GridKind::Smolyak};
  return by_name(name, all, grid_name);
}
std::optional<BasisKind> parse_basis(std::string_view name) {
  static constexpr BasisKind all[] = {BasisKind::TotalDegree, BasisKind::Tensor, BasisKind::Hyperbolic};
  return by_name(name, all, basis_name);
}
std::optional<RuleKind> parse_rule(std::string_view name) {
  static constexpr RuleKind all[] = {RuleKind::Gauss, RuleKind::Leja};
  return by_name(name, all, rule_name);
}
std::optional<PilotKind> parse_pilot(std::string_view name) {
  static constexpr PilotKind all[] = {PilotKind::Corners, PilotKind::Gauss};
  return by_name(name, all, pilot_name);
}
std::optional<GpcAlgorithm> parse_algorithm(std::string_view name) {
  static constexpr GpcAlgorithm all[] = {GpcAlgorithm::Grid, GpcAlgorithm::Adaptive, GpcAlgorithm::KinkSplit,
                                         GpcAlgorithm::Regression, GpcAlgorithm::Automatic};
  return by_name(name, all, algorithm_name);
}
std::optional<Sampling> parse_sampling(std::string_view name) {
  static constexpr Sampling all[] = {Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol};
  return by_name(name, all, sampling_name);
}

}  // namespace hps::uq
