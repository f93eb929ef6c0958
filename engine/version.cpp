#include "hps/version.hpp"

namespace hps {
// Anchors the version in the library so every binary reports the same one.
[[maybe_unused]] static constexpr std::string_view library_version = version();
}  // namespace hps
