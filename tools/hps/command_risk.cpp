#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "tools/hps/cli_common.hpp"
#include "tools/hps/event_risks.hpp"

namespace hps::cli {
namespace {

namespace rel = uq::reliability;

void print_event(const EventRisk& r) {
  const uq::Event& event = *r.event;
  const rel::RiskEstimate& e = r.estimate;
  std::printf("%s (%s %s %g", event.name.c_str(), event.quantity.c_str(), hps::uq::direction_name(event.direction),
              event.level);
  if (std::isfinite(event.window_start)) std::printf(", t in [%g, %g]", event.window_start, event.window_end);
  std::printf("): P = %.4g, %g %% interval [%.4g, %.4g] (%s), CoV %.3g, %lld closed loops (%lld hit", e.probability,
              100.0 * e.confidence, e.lower, e.upper, e.interval_kind.c_str(), e.cov, static_cast<long long>(e.runs),
              static_cast<long long>(e.hits));
  if (e.failed_runs > 0) std::printf(", %lld failed", static_cast<long long>(e.failed_runs));
  std::printf("), %s\n", rel::risk_method_name(e.method));
  if (!e.choice.empty()) std::printf("  auto chose %s\n", e.choice.c_str());
  if (e.surrogate_probability >= 0.0) {
    std::printf("  surrogate: P ~ %.4g from its %lld closed loops\n", e.surrogate_probability,
                static_cast<long long>(e.surrogate_runs));
  }
  if (e.zero_failure) std::printf("  no loop hit: P <= %.4g with %g %% confidence\n", e.upper, 100.0 * e.confidence);
  if (!e.complete) std::printf("  incomplete: the run budget ended before a level hit the event\n");
  std::fflush(stdout);
}

int risk(const RiskArguments& args, const mpc::ModelRegistry& registry) {
  const uq::Scenario scenario = load(args.scenario, registry);
  const rel::RiskOptions options = risk_options(args, scenario);
  const std::size_t events = chosen_events(args, scenario).size();
  const std::string folder = output_folder(args.out, args.scenario, "risk");
  std::printf("hps risk: %s, %zu event(s), method %s, confidence %g, seed %llu\n", scenario.source.c_str(), events,
              args.method.c_str(), options.confidence, static_cast<unsigned long long>(options.seed));
  std::fflush(stdout);
  run_risk_study(args, scenario, folder, print_event);
  std::printf("wrote %s/risk.json\n", folder.c_str());
  return kSuccess;
}

}  // namespace

void add_risk_command(CLI::App& app, const mpc::ModelRegistry& registry, int& exit_code) {
  auto args = std::make_shared<RiskArguments>();
  CLI::App* cmd = app.add_subcommand("risk", "Probabilities of the scenario's [[events]] with confidence intervals");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML) with [[events]]")->required();
  args->add_to(*cmd);
  cmd->callback([args, &registry, &exit_code] { exit_code = risk(*args, registry); });
}

}  // namespace hps::cli
