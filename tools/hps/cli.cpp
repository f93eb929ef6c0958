// The hps program. A thin layer over the library: every command is a few
// calls a C++ user could make themselves.

#include "hps/cli.hpp"

#include <cstdio>
#include <exception>
#include <memory>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "hps/io/scenario_error.hpp"
#include "hps/log.hpp"
#include "hps/mpc/invalid_setting.hpp"
#include "hps/uq/binary_codec.hpp"
#include "hps/version.hpp"
#include "tools/hps/cli_common.hpp"

namespace hps::cli {

int main(int argc, char** argv, const mpc::ModelRegistry& registry) {
  CLI::App app{"hps: how parametric uncertainty propagates through a nonlinear MPC (hybrid pseudo-spectral method)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(hps::version()));
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  int exit_code = kSuccess;
  add_simulate_command(app, registry, exit_code);
  add_check_command(app, registry, exit_code);
  add_models_command(app, registry, exit_code);
  add_run_command(app, registry, exit_code);
  add_compare_command(app, registry, exit_code);
  add_converge_command(app, registry, exit_code);
  add_merge_command(app, registry, exit_code);
  app.parse_complete_callback([&] {
    // The engine logs to the logger registered under its name (engine/log.hpp);
    // the program shows it on stderr, beside its own messages.
    std::shared_ptr<spdlog::logger> logger = spdlog::get(kEngineLoggerName);
    if (!logger) {
      logger = spdlog::stderr_color_mt(kEngineLoggerName);
      logger->set_pattern("%H:%M:%S.%e hps %l: %v");
    }
    logger->set_level(spdlog::level::from_str(log_level));
    spdlog::set_level(spdlog::level::from_str(log_level));
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kSuccess : kBadInput;
  } catch (const io::ScenarioError& e) {
    std::fprintf(stderr, "hps: %s\n", e.what());
    return kBadInput;
  } catch (const mpc::InvalidSetting& e) {
    std::fprintf(stderr, "hps: %s\n", e.what());
    return kBadInput;
  } catch (const uq::StateFileError& e) {  // a checkpoint or shard file that cannot be used
    std::fprintf(stderr, "hps: %s\n", e.what());
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hps: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hps: error: %s\n", e.what());
    return kInternalError;
  }
  return exit_code;
}

}  // namespace hps::cli
