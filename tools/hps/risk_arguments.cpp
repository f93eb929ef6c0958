#include "tools/hps/risk_arguments.hpp"

#include "tools/hps/named_options.hpp"

namespace hps::cli {

void RiskArguments::add_to(CLI::App& cmd) {
  cmd.add_option("--event", events, "Only this event (repeatable); default: all");
  cmd.add_option("--method", method, "mc, subset, importance or auto")
      ->check(CLI::IsMember({"mc", "subset", "importance", "auto"}))
      ->capture_default_str();
  cmd.add_option("--max-runs", max_runs, "Closed loops at most per event")
      ->capture_default_str();
  cmd.add_option("--level-runs", level_runs,
                 "Subset simulation: closed loops per level (a multiple of 10; default: sized from --max-runs and the "
                 "surrogate's P, docs/risk.md)");
  cmd.add_option("--subset-chains", subset_chains,
                 "Subset simulation: plain (a closed loop per candidate) or delayed-acceptance (candidates screened "
                 "on the gPC surrogate first)")
      ->check(CLI::IsMember({"plain", "delayed-acceptance"}))
      ->capture_default_str();
  cmd.add_option("--screen-spread-scale", screen_spread_scale)->group("");  // bench/ only
  cmd.add_option("--screen-margin", screen_margin)->group("");               // bench/ only
  cmd.add_option("--target-cov", target_cov, "auto: the CoV the chosen method is sized for")
      ->capture_default_str();
  cmd.add_option("--confidence", confidence, "Confidence of the intervals")
      ->capture_default_str();
  cmd.add_option("--seed", seed, "Random seed (default: the scenario's study.mc.seed)");
  cmd.add_option("--threads", threads, "Worker threads (default: all cores); the result does not depend on it");
  cmd.add_option("--out", out, "Output folder (default out/<scenario>/risk)");
  cmd.add_option("--shard", shard,
                 "Run share i of K of a Monte Carlo or importance-sampling estimate's closed loops (0 <= i < K) and "
                 "write risk_shard.hpsstate for `hps merge`");
  cmd.add_flag("--resume", resume, "Continue the estimates from the checkpoint in the output folder");
  cmd.add_option("--checkpoint-seconds", checkpoint_seconds,
                 "Write the closed loops run so far to the output folder at most this often (0: after every batch)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_flag("!--no-progress", progress, "No progress reports on stderr");
  cmd.add_option("--kill-after-checkpoint", kill_after_checkpoint)->group("");  // tests only
  cmd.add_option("--interrupt-after-checkpoint", interrupt_after_checkpoint)->group("");  // tests only
}

void RiskArguments::notice_given(const CLI::App& command) {
  checkpoint_seconds_given = command.count("--checkpoint-seconds") > 0;
  subset_chains_given = command.count("--subset-chains") > 0;
  target_cov_given = command.count("--target-cov") > 0;
}

std::vector<SettingProblem> RiskArguments::unused() const {
  std::vector<SettingProblem> unused;
  if (method == "mc" || method == "importance") {
    const std::string subset = "used only by subset simulation (--method subset, or auto when it chooses it)";
    if (level_runs) unused.push_back({"risk.samples_per_level", subset});
    if (subset_chains_given) unused.push_back({"risk.subset_chains", subset});
  }
  if (target_cov_given && method != "auto") {
    unused.push_back({"risk.target_cov", "used only by --method auto (it sizes the method it chooses)"});
  }
  return unused;
}

RiskArguments parse_named_risk_arguments(const std::vector<std::pair<std::string, std::string>>& named) {
  RiskArguments args;
  CLI::App app("hps risk's options by name");
  args.add_to(app);
  parse_named_options(app, named);
  args.notice_given(app);
  return args;
}

}  // namespace hps::cli
