#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "hps/invalid_setting.hpp"
#include "hps/uq/reliability/subset_simulation.hpp"

namespace hps::cli {

// Everything `hps risk` takes besides the scenario's path. The Python module
// fills the same struct from keyword arguments (parse_named_risk_arguments),
// so both share the options' names, checks and defaults.
struct RiskArguments {
  std::string scenario;  // the command's positional argument
  std::vector<std::string> events;
  std::string method = "auto";
  std::int64_t max_runs = 10000;
  std::optional<std::int64_t> level_runs;  // none: from the budget (RiskOptions::samples_per_level 0)
  std::string subset_chains = "delayed-acceptance";
  // Hidden, for bench/: delayed acceptance's s against the surrogate's error, and its margin k.
  double screen_spread_scale = 1.0;
  double screen_margin = uq::reliability::SubsetOptions{}.screen_margin;
  double target_cov = 0.1;
  double confidence = 0.95;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::string out;
  bool resume = false;
  std::string shard;  // "i/K", or empty
  double checkpoint_seconds = 5.0;
  // Options with a default, given or not (noticed by notice_given).
  bool checkpoint_seconds_given = false, subset_chains_given = false, target_cov_given = false;
  bool progress = true;  // --no-progress clears it: no report on stderr
  long long kill_after_checkpoint = 0;  // hidden, for tests: SIGKILL itself after this many checkpoints
  long long interrupt_after_checkpoint = 0;  // hidden, for tests: SIGINT itself (Ctrl-C) after as many

  void add_to(CLI::App& command);
  // After `command` (with add_to's options) has parsed: which of the options
  // with a default were given.
  void notice_given(const CLI::App& command);
  // The options given that the method would not use (subset simulation's
  // with --method mc or importance, --target-cov without auto): given and not
  // used would be a silent default. Keyed as throw_risk_problems names them.
  std::vector<SettingProblem> unused() const;
};

// Keyword arguments by name (named_options.hpp), parsed by `hps risk`'s options.
RiskArguments parse_named_risk_arguments(const std::vector<std::pair<std::string, std::string>>& named);

}  // namespace hps::cli
