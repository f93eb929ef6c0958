#include "hps/uq/study/run_options.hpp"

#include <string>

#include <oneapi/tbb/info.h>

namespace hps::uq {

bool runs_in_blocks(const RunOptions& options) {
  if (options.method == Method::MonteCarlo) return !options.mc.sobol && !options.mc.stratified;
  return options.gpc.algorithm == GpcAlgorithm::Grid && options.gpc.rule == RuleKind::Gauss;
}

bool spreads_over_processes(const RunOptions& options) {
  return runs_in_blocks(options) && !(options.method == Method::MonteCarlo && options.mc.control_variate);
}

std::string one_process_study(const RunOptions& options) {
  if (options.method == Method::MonteCarlo) {
    if (options.mc.sobol) return "Monte Carlo Sobol indices (--sobol)";
    return options.mc.stratified ? "Monte Carlo with a control variate stratified at a switch (--control-variate, 3 "
                                   "or more parameters)"
                                 : "Monte Carlo with a control variate (--control-variate)";
  }
  switch (options.gpc.algorithm) {
    case GpcAlgorithm::KinkSplit: return "gPC split at kinks (--kinks)";
    case GpcAlgorithm::Regression: return "gPC by sparse regression (--regression)";
    case GpcAlgorithm::Automatic: return "gPC chosen by the budget (--max-runs)";
    default: return "gPC on Leja points (--tolerance or rule = \"leja\")";
  }
}

RunOptions resolve_algorithm(const RunOptions& options, int dimension, std::string* why) {
  if (options.method == Method::MonteCarlo && options.mc.control_variate && !options.mc.sobol &&
      dimension >= kKinkRegressionDimension && options.mc.samples >= minimum_slab_split_runs(dimension)) {
    RunOptions resolved = options;
    resolved.mc.stratified = true;
    if (why) {
      *why = std::to_string(dimension) + " parameters: an axial pilot of " + std::to_string(2 * dimension + 1) +
             " runs, then the samples stratified at the input bound's switch it finds (one stratum where it finds "
             "none), a control variate in each";
    }
    return resolved;
  }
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
  } else if (dimension >= kKinkRegressionDimension && g.max_runs >= minimum_slab_split_runs(dimension)) {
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

namespace {

// Each enumeration's names, in one table read both ways: the name of a
// value (the first entry's for a value not listed) and the value of a name.
template <class Enum>
struct Named {
  Enum value;
  const char* name;
};

constexpr Named<Method> kMethods[] = {{Method::Gpc, "gpc"}, {Method::MonteCarlo, "mc"}};
constexpr Named<GpcAlgorithm> kAlgorithms[] = {{GpcAlgorithm::Grid, "grid"},
                                               {GpcAlgorithm::Adaptive, "adaptive"},
                                               {GpcAlgorithm::KinkSplit, "kinks"},
                                               {GpcAlgorithm::Regression, "regression"},
                                               {GpcAlgorithm::Automatic, "auto"}};
constexpr Named<GridKind> kGrids[] = {{GridKind::Tensor, "tensor"}, {GridKind::Smolyak, "smolyak"}};
constexpr Named<BasisKind> kBases[] = {
    {BasisKind::TotalDegree, "total"}, {BasisKind::Tensor, "tensor"}, {BasisKind::Hyperbolic, "hyperbolic"}};
constexpr Named<RuleKind> kRules[] = {{RuleKind::Gauss, "gauss"}, {RuleKind::Leja, "leja"}};
constexpr Named<PilotKind> kPilots[] = {{PilotKind::Corners, "corners"}, {PilotKind::Gauss, "gauss"}};
constexpr Named<Sampling> kSamplings[] = {
    {Sampling::Random, "random"}, {Sampling::LatinHypercube, "lhs"}, {Sampling::Sobol, "sobol"}};

template <class Enum, std::size_t n>
const char* name_in(const Named<Enum> (&table)[n], Enum value) {
  for (const Named<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return table[0].name;
}

template <class Enum, std::size_t n>
std::optional<Enum> value_in(const Named<Enum> (&table)[n], std::string_view name) {
  for (const Named<Enum>& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

}  // namespace

const char* method_name(Method method) { return name_in(kMethods, method); }
const char* algorithm_name(GpcAlgorithm algorithm) { return name_in(kAlgorithms, algorithm); }
const char* grid_name(GridKind grid) { return name_in(kGrids, grid); }
const char* basis_name(BasisKind basis) { return name_in(kBases, basis); }
const char* rule_name(RuleKind rule) { return name_in(kRules, rule); }
const char* pilot_name(PilotKind pilot) { return name_in(kPilots, pilot); }
const char* sampling_name(Sampling sampling) { return name_in(kSamplings, sampling); }

std::optional<Method> parse_method(std::string_view name) { return value_in(kMethods, name); }
std::optional<GpcAlgorithm> parse_algorithm(std::string_view name) { return value_in(kAlgorithms, name); }
std::optional<GridKind> parse_grid(std::string_view name) { return value_in(kGrids, name); }
std::optional<BasisKind> parse_basis(std::string_view name) { return value_in(kBases, name); }
std::optional<RuleKind> parse_rule(std::string_view name) { return value_in(kRules, name); }
std::optional<PilotKind> parse_pilot(std::string_view name) { return value_in(kPilots, name); }
std::optional<Sampling> parse_sampling(std::string_view name) { return value_in(kSamplings, name); }

}  // namespace hps::uq
