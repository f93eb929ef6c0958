#include "tools/hps/run_arguments.hpp"

#include <stdexcept>

namespace hps::cli {
namespace {

long long parse_integer(const std::string& option, const std::string& text) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(option + " " + text + ": expected an integer");
}

// The enumerator named on the command line, or a clear error.
template <class Enum>
Enum parse_choice(const std::string& option, const std::string& text, std::optional<Enum> (*parse)(std::string_view),
                  const char* expected) {
  if (const auto value = parse(text)) return *value;
  throw std::invalid_argument(option + " " + text + ": expected " + expected);
}

}  // namespace

void StudyArguments::add_to(CLI::App& command, bool with_method_options) {
  command.add_option("--order", order, "gPC expansion order (default: the scenario's)");
  command.add_option("--grid", grid, "gPC grid: tensor or smolyak");
  command.add_option("--points", points, "gPC tensor grid points per parameter (one value, or one per parameter)");
  command.add_option("--level", level, "gPC Smolyak level");
  if (with_method_options) {
    command.add_option("--method", method, "gpc or mc (default: the scenario's)");
    command.add_option("--samples", samples, "Monte Carlo samples");
  }
  command.add_option("--seed", seed, "Monte Carlo seed");
  command.add_option("--sampling", sampling, "Monte Carlo sampling: random, lhs or sobol");
  command.add_option("--threads", threads, "Worker threads (default: all cores)");
  command.add_option("--solver", solver, "MPC solver: slsqp or sqp (default: the scenario's)");
  command.add_flag("!--no-progress", progress, "No progress reports on stderr");
}

uq::RunOptions StudyArguments::apply(const uq::Scenario& scenario) const {
  uq::RunOptions o = scenario.study;
  if (!order.empty()) o.gpc.order = static_cast<int>(parse_integer("--order", order));
  if (!grid.empty()) o.gpc.grid = parse_choice("--grid", grid, uq::parse_grid, "tensor or smolyak");
  if (!points.empty()) o.gpc.points = points;
  if (!level.empty()) o.gpc.level = static_cast<int>(parse_integer("--level", level));
  if (!samples.empty()) o.mc.samples = parse_integer("--samples", samples);
  if (!seed.empty()) {
    const long long s = parse_integer("--seed", seed);
    if (s < 0) throw std::invalid_argument("--seed: expected a non-negative integer");
    o.mc.seed = static_cast<std::uint64_t>(s);
  }
  if (!sampling.empty()) o.mc.sampling = parse_choice("--sampling", sampling, uq::parse_sampling, "random, lhs or sobol");
  if (!threads.empty()) o.threads = static_cast<int>(parse_integer("--threads", threads));
  if (!method.empty()) o.method = parse_choice("--method", method, uq::parse_method, "gpc or mc");
  o.progress = progress;
  return o;
}

}  // namespace hps::cli
