#include "hps/log.hpp"

#include <spdlog/spdlog.h>

namespace hps {

std::shared_ptr<spdlog::logger> engine_log() {
  // A logger with no sinks is spdlog's own way of discarding messages; its
  // level is "off" so that callers' should_log() checks skip formatting too.
  static const std::shared_ptr<spdlog::logger> silent = [] {
    auto logger = std::make_shared<spdlog::logger>("hps-silent");
    logger->set_level(spdlog::level::off);
    return logger;
  }();
  if (auto registered = spdlog::get(kEngineLoggerName)) return registered;
  return silent;
}

}  // namespace hps
