#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "hps/uq/reliability/pareto_tail.hpp"
#include "tools/hps/cli_common.hpp"
#include "tools/hps/event_risks.hpp"
#include "tools/hps/interrupt_stop.hpp"
#include "tools/hps/progress_bar.hpp"

namespace hps::cli {
namespace {

namespace rel = uq::reliability;

}  // namespace

void print_event_risk(const EventRisk& r) {
  const uq::Event& event = *r.event;
  const rel::RiskEstimate& e = r.estimate;
  std::printf("%s (%s %s %g", event.name.c_str(), event.quantity.c_str(), hps::uq::direction_name(event.direction),
              event.level);
  if (std::isfinite(event.window_start)) std::printf(", t in [%g, %g]", event.window_start, event.window_end);
  if (event.check != hps::uq::EventCheck::Instants) std::printf(", on the integration grid");
  std::printf("): P = %.4g, %g %% interval [%.4g, %.4g] (%s), CoV %.3g, %lld closed loops (%lld hit", e.probability,
              100.0 * e.confidence, e.lower, e.upper, e.interval_kind.c_str(), e.cov, static_cast<long long>(e.runs),
              static_cast<long long>(e.hits));
  if (e.failed_runs > 0) std::printf(", %lld failed", static_cast<long long>(e.failed_runs));
  std::printf("), %s\n", rel::risk_method_name(e.method));
  if (!e.choice.empty()) std::printf("  auto chose %s\n", e.choice.c_str());
  if (e.level_runs > 0) {
    std::printf("  %lld closed loops per level (no --level-runs given): %s\n", static_cast<long long>(e.level_runs),
                e.level_runs_choice.c_str());
  }
  if (e.surrogate_probability >= 0.0) {
    std::printf("  surrogate: P ~ %.4g from its %lld closed loops\n", e.surrogate_probability,
                static_cast<long long>(e.surrogate_runs));
  }
  if (e.surrogate_probability < 0.0 && e.surrogate_runs > 0) {
    std::printf("  chains screened on the surrogate of %lld closed loops (delayed acceptance)\n",
                static_cast<long long>(e.surrogate_runs));
  }
  if (e.pareto_k >= rel::kUnreliableParetoShape) {
    std::printf("  warning: the importance weights are heavy-tailed (Pareto k = %.2f >= %.1f): the CoV and the interval "
                "understate the error; use --method subset\n",
                e.pareto_k, rel::kUnreliableParetoShape);
  }
  if (e.zero_failure) std::printf("  no loop hit: P <= %.4g with %g %% confidence\n", e.upper, 100.0 * e.confidence);
  if (!e.complete) std::printf("  incomplete: the run budget ended before a level hit the event\n");
  std::fflush(stdout);
}

namespace {

int risk(const RiskArguments& args, const mpc::ModelRegistry& registry, Distribution* distribution) {
  const bool ranked = distribution && distribution->ranks() > 1;
  const bool writer = !ranked || distribution->rank() == 0;
  uq::Scenario scenario;
  rel::RiskOptions options;
  std::size_t events = 0;
  std::string folder;
  // Everything that reads input and checks it, before any rank starts: with
  // several ranks they agree first that every one of them can.
  std::exception_ptr error;
  try {
    scenario = load(args.scenario, registry);
    options = risk_options(args, scenario);
    throw_risk_problems(args.unused());
    for (const uq::Event* e : chosen_events(args, scenario)) throw_risk_problems(rel::validate(scenario, *e, options));
    events = chosen_events(args, scenario).size();
    if (ranked && (args.resume || args.checkpoint_seconds_given)) {
      throw std::invalid_argument(std::string(args.resume ? "--resume" : "--checkpoint-seconds") +
                                  ": not with mpirun (ranks write no checkpoints; resume without mpirun)");
    }
    folder = output_folder(args.out, args.scenario, "risk");
  } catch (...) {
    if (!ranked) throw;
    error = std::current_exception();
  }
  std::unique_ptr<rel::BatchSpread> spread;
  if (ranked) {
    const Distribution::Agreement agreed = distribution->agree(!error);
    if (error && distribution->rank() > 0 && !agreed.rank0_ok) throw QuietExit{kBadInput};  // rank 0 says why
    if (error) std::rethrow_exception(error);
    if (!agreed.all_ok) {
      if (distribution->rank() > 0) throw QuietExit{kBadInput};
      throw std::invalid_argument("another MPI rank cannot run the estimates (its message above says why)");
    }
    spread = distribution->batch_spread();
    if (!spread) throw std::invalid_argument("hps risk: this program shares no closed loops among its ranks");
  }
  if (writer) {
    std::printf("hps risk: %s, %zu event(s), method %s, confidence %g, seed %llu\n", scenario.source.c_str(), events,
                args.method.c_str(), options.confidence, static_cast<unsigned long long>(options.seed));
    std::fflush(stdout);
  }
  // Only the writer reports, as `hps run`'s rank 0 does: the closed loops it
  // counts are every rank's.
  ProgressBar bar;
  bar.set_unit("closed loops");
  uq::RunObserver* progress = args.progress && writer ? &bar : nullptr;
  // Ctrl-C stops the estimates after the closed loops under way, their
  // checkpoint written; ranks, which wait for each other's share, end at once.
  std::optional<InterruptStop> interrupt;
  if (!ranked) progress = &interrupt.emplace(progress);
  run_risk_study(args, scenario, writer ? folder : std::string(), writer ? print_event_risk : nullptr, spread.get(),
                 nullptr, progress);
  interrupt.reset();
  if (writer) {
    if (ranked) std::printf("hps: %d MPI ranks\n", distribution->ranks());
    std::printf("wrote %s/%s\n", folder.c_str(), args.shard.empty() ? "risk.json" : kRiskShardFile);
  }
  return kSuccess;
}

}  // namespace

void add_risk_command(CLI::App& app, const mpc::ModelRegistry& registry, Distribution* distribution, int& exit_code) {
  auto args = std::make_shared<RiskArguments>();
  CLI::App* cmd = app.add_subcommand("risk", "Probabilities of the scenario's [[events]] with confidence intervals");
  cmd->add_option("scenario", args->scenario, "Scenario file (TOML) with [[events]]")->required();
  args->add_to(*cmd);
  cmd->callback([args, cmd, &registry, distribution, &exit_code] {
    args->notice_given(*cmd);
    exit_code = risk(*args, registry, distribution);
  });
}

}  // namespace hps::cli
