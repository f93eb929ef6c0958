#pragma once

#include <string>

namespace hps {

// printf's formatting into a string as long as the text needs: the summaries'
// reports, with no fixed buffer to size (or to cut a long report short).
[[gnu::format(printf, 1, 2)]] std::string formatted(const char* pattern, ...);

}  // namespace hps
