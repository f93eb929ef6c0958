#pragma once

#include <memory>

#include <spdlog/logger.h>

namespace hps {

// The engine's logger. The library prints nothing by itself: it logs to the
// spdlog logger registered under the name "hps" by the program that embeds
// it (tools/hps registers one on stderr at --log-level), and to a logger
// with no sinks when none is registered. Safe to call from any thread.
std::shared_ptr<spdlog::logger> engine_log();

// The name under which a program registers the engine's logger.
inline constexpr const char* kEngineLoggerName = "hps";

}  // namespace hps
