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

}  // namespace

void StudyArguments::add_to(CLI::App& command, bool with_method_options) {
  command.add_option("--order", order, "gPC expansion order (default: the scenario's)");
  command.add_option("--grid", grid, "gPC grid: tensor or smolyak");
  command.add_option("--points", points, "gPC tensor grid points per parameter (one value, or one per parameter)");
  command.add_option("--level", level, "gPC Smolyak level");
  if (with_method_options) {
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
  if (!grid.empty()) {
    if (grid == "tensor") {
      o.gpc.grid = uq::GridKind::Tensor;
    } else if (grid == "smolyak") {
      o.gpc.grid = uq::GridKind::Smolyak;
    } else {
      throw std::invalid_argument("--grid " + grid + ": expected tensor or smolyak");
    }
  }
  if (!points.empty()) o.gpc.points = points;
  if (!level.empty()) o.gpc.level = static_cast<int>(parse_integer("--level", level));
  if (!samples.empty()) o.mc.samples = parse_integer("--samples", samples);
  if (!seed.empty()) {
    const long long s = parse_integer("--seed", seed);
    if (s < 0) throw std::invalid_argument("--seed: expected a non-negative integer");
    o.mc.seed = static_cast<std::uint64_t>(s);
  }
  if (!sampling.empty()) {
    if (sampling == "random") {
      o.mc.sampling = uq::Sampling::Random;
    } else if (sampling == "lhs") {
      o.mc.sampling = uq::Sampling::LatinHypercube;
    } else if (sampling == "sobol") {
      o.mc.sampling = uq::Sampling::Sobol;
    } else {
      throw std::invalid_argument("--sampling " + sampling + ": expected random, lhs or sobol");
    }
  }
  if (!threads.empty()) o.threads = static_cast<int>(parse_integer("--threads", threads));
  o.progress = progress;
  return o;
}

}  // namespace hps::cli
