// The hps program. A thin layer over the library: every command is a few
// calls a C++ user could make themselves.

#include "hps/cli.hpp"

#include <malloc.h>

#include <cstdio>
#include <exception>
#include <memory>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "hps/io/folder_lock.hpp"
#include "hps/io/scenario_error.hpp"
#include "hps/log.hpp"
#include "hps/invalid_setting.hpp"
#include "hps/uq/distribution/binary_codec.hpp"
#include "hps/uq/study/run_observer.hpp"
#include "hps/version.hpp"
#include "tools/hps/cli_common.hpp"

namespace hps::cli {

int main(int argc, char** argv, const mpc::ModelRegistry& registry) { return main(argc, argv, registry, nullptr); }

namespace {

// An error's message (with its rank's number on the other ranks than 0),
// then, with several ranks, ends the others if they may wait for this one.
int report(Distribution* distribution, int code, const char* prefix, const char* what) {
  if (distribution && distribution->rank() > 0) {
    std::fprintf(stderr, "hps (rank %d): %s%s\n", distribution->rank(), prefix, what);
  } else {
    std::fprintf(stderr, "hps: %s%s\n", prefix, what);
  }
  if (distribution) distribution->failed(code);
  return code;
}

// Keeps freed memory in the process instead of returning it to the system:
// glibc maps every block above 128 KiB (a gPC study's node values, basis
// matrices, surrogate tiles) afresh and unmaps it when freed, and touching a
// fresh page costs ~10 µs on a virtual machine — 2.5 ms per MiB, several per
// cent of a short gPC study, paid again on each allocation. With these
// limits, blocks up to 32 MiB come from the heap and the heap is not trimmed.
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace

int main(int argc, char** argv, const mpc::ModelRegistry& registry, Distribution* distribution) {
  keep_freed_memory();
  CLI::App app{"hps: how parametric uncertainty propagates through a nonlinear MPC (hybrid pseudo-spectral method)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(hps::version()));
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  // The program's own options (--log-level) are accepted after the
  // subcommand too (`hps run FILE --log-level info`): the subcommands,
  // created below, inherit this.
  app.fallthrough();
  int exit_code = kSuccess;
  add_simulate_command(app, registry, exit_code);
  add_check_command(app, registry, exit_code);
  add_models_command(app, registry, exit_code);
  add_run_command(app, registry, distribution, exit_code);
  add_compare_command(app, registry, exit_code);
  add_converge_command(app, registry, exit_code);
  add_merge_command(app, registry, exit_code);
  add_risk_command(app, registry, distribution, exit_code);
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
    if (distribution && distribution->ranks() > 1 && !app.got_subcommand("run") && !app.got_subcommand("risk")) {
      if (distribution->rank() > 0) throw QuietExit{kBadInput};  // rank 0 says why
      throw std::invalid_argument("only `hps run` and `hps risk` spread over MPI ranks; run other commands without "
                                  "mpirun");
    }
  });
  try {
    app.parse(argc, argv);
  } catch (const QuietExit& e) {
    return e.code;
  } catch (const CLI::ParseError& e) {
    if (distribution && distribution->rank() > 0) return e.get_exit_code() == 0 ? kSuccess : kBadInput;  // rank 0 prints
    return app.exit(e) == 0 ? kSuccess : kBadInput;
  } catch (const io::ScenarioError& e) {
    return report(distribution, kBadInput, "", e.what());
  } catch (const InvalidSetting& e) {
    return report(distribution, kBadInput, "", e.what());
  } catch (const uq::StateFileError& e) {  // a checkpoint or shard file that cannot be used
    return report(distribution, kBadInput, "", e.what());
  } catch (const std::invalid_argument& e) {
    return report(distribution, kBadInput, "", e.what());
  } catch (const io::FolderBusy& e) {  // another study writes the same output folder
    return report(distribution, kBadInput, "", e.what());
  } catch (const uq::StudyStopped& e) {  // Ctrl-C (InterruptStop)
    return report(distribution, kInterrupted, "interrupted: ", e.what());
  } catch (const std::exception& e) {
    return report(distribution, kInternalError, "error: ", e.what());
  }
  return exit_code;
}

}  // namespace hps::cli
