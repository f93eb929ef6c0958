#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "hps/chaos/germ.hpp"
#include "hps/mpc/terminal.hpp"
#include "tools/hps/cli_common.hpp"

namespace hps::cli {
namespace {

// The germ by the name a scenario file gives it, with its polynomials.
std::string germ_text(const chaos::Germ& g) {
  switch (g.family) {
    case chaos::GermFamily::Hermite: return "normal (Hermite)";
    case chaos::GermFamily::Legendre: return "uniform (Legendre)";
    case chaos::GermFamily::Laguerre:
      return g.alpha == 0.0 ? "exponential (Laguerre)" : fmt::format("gamma (Laguerre, alpha = {:g})", g.alpha);
    case chaos::GermFamily::Jacobi: return fmt::format("beta (Jacobi, alpha = {:g}, beta = {:g})", g.alpha, g.beta);
  }
  return g.name();
}

int check(const std::string& path, const mpc::ModelRegistry& registry) {
  const uq::Scenario s = load(path, registry);
  const mpc::ModelInfo& info = s.model->info();
  const mpc::MpcProblem& p = s.problem;
  // Everything that can fail before "valid" is printed.
  mpc::TerminalIngredients t;
  try {
    t = mpc::design_terminal(*s.model, s.nominal_theta, p);
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": at the nominal parameters: " + e.what());
  }
  std::printf("%s: valid\n", path.c_str());
  std::printf("  model %s (%s), time unit %s\n", info.name.c_str(), info.description.c_str(), info.time_unit.c_str());
  for (const auto& u : s.uncertain) {
    std::printf("  %-4s ~ %s(", u.name.c_str(), u.distribution.kind_name().c_str());
    bool first = true;
    for (const auto& [name, value] : u.distribution.parameters()) {
      std::printf("%s%s=%g", first ? "" : ", ", name.c_str(), value);
      first = false;
    }
    std::printf("), germ %s: mean %g, std %g\n", germ_text(u.distribution.germ()).c_str(), u.distribution.mean(),
                u.distribution.std());
  }
  std::printf("  MPC: N = %d LGL nodes, Tp = %g, dt = %g, T = %g (%d solves), solver %s\n", p.nodes, p.horizon,
              p.sample_time, p.final_time, p.steps() + 1, mpc::solver_name(s.mpc.solver));
  std::printf("  terminal set at the nominal parameters: a = %g, a_max = %g%s\n", t.level, t.max_level,
              t.level_exceeds_max() ? " (a > a_max: K*Xf leaves the input box)" : "");
  const uq::RunOptions& r = s.study;
  if (r.method == uq::Method::Gpc) {
    std::string why;
    const uq::GpcOptions g = uq::resolve_algorithm(r, s.dimension(), &why).gpc;
    switch (g.algorithm) {
      case uq::GpcAlgorithm::Grid:
        std::printf("  study: gPC, %s grid, order %d, %s basis\n", uq::grid_name(g.grid), g.order,
                    uq::basis_name(g.basis));
        break;
      case uq::GpcAlgorithm::Regression:
        std::printf("  study: gPC by sparse regression on %lld closed loops (%s design), degree <= %d, q = %g\n",
                    static_cast<long long>(g.max_runs), uq::sampling_name(g.design), g.max_degree, g.q);
        break;
      default:
        std::printf("  study: gPC, %s, at most %lld closed loops\n", uq::algorithm_name(g.algorithm),
                    static_cast<long long>(g.max_runs));
    }
    if (!why.empty()) std::printf("    chosen: %s\n", why.c_str());
  } else {
    std::printf("  study: Monte Carlo, %lld samples (%s), seed %llu\n", static_cast<long long>(r.mc.samples),
                uq::sampling_name(r.mc.sampling), static_cast<unsigned long long>(r.mc.seed));
  }
  return kSuccess;
}

}  // namespace

void add_check_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("check", "Validate a scenario file without running it");
  cmd->add_option("scenario", *path, "Scenario file (TOML)")->required();
  cmd->callback([path, &registry, &exit_code] { exit_code = check(*path, registry); });
}

}  // namespace hps::cli
