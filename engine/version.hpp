#pragma once

#include <string_view>

namespace hps {

// The library's version, as set in the top-level CMakeLists.txt.
constexpr std::string_view version() { return HPS_VERSION; }

}  // namespace hps
