#include "hps/io/fault_point.hpp"

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace hps::io {

void fault_point(std::string_view point) {
  const char* setting = std::getenv("HPS_FAULT_POINT");
  if (setting == nullptr) return;
  const std::string_view text(setting);
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || text.substr(colon + 1) != point) return;
  const std::string_view action = text.substr(0, colon);
  if (action == "kill") std::raise(SIGKILL);
  if (action == "stop") std::raise(SIGSTOP);  // until SIGCONT: a study caught mid-way, holding its folder
  if (action == "fail") throw std::runtime_error("injected write failure at " + std::string(point) + " (HPS_FAULT_POINT)");
}

}  // namespace hps::io
