#include "hps/uq/run_options.hpp"

#include <oneapi/tbb/info.h>

namespace hps::uq {

bool runs_on_leja_points(const RunOptions& options) {
  return options.method == Method::Gpc && !options.gpc.kinks &&
         (options.gpc.tolerance > 0.0 || options.gpc.rule == RuleKind::Leja);
}

bool runs_split_at_kinks(const RunOptions& options) { return options.method == Method::Gpc && options.gpc.kinks; }

int thread_count(const RunOptions& options) {
  return options.threads > 0 ? options.threads : tbb::info::default_concurrency();
}

const char* method_name(Method method) { return method == Method::Gpc ? "gpc" : "mc"; }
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
std::optional<Sampling> parse_sampling(std::string_view name) {
  static constexpr Sampling all[] = {Sampling::Random, Sampling::LatinHypercube, Sampling::Sobol};
  return by_name(name, all, sampling_name);
}

}  // namespace hps::uq
