#pragma once

// Private helpers for argument validation. Every message names the function,
// the parameter and what was expected, so that the io layer only has to add
// the file and the key.

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hps::chaos::detail {

template <class Value>
[[noreturn]] void throw_invalid(std::string_view where, std::string_view parameter,
                                std::string_view expected, const Value& got) {
  std::ostringstream message;
  message.precision(17);
  message << where << ": " << parameter << " must be " << expected << " (got " << got << ")";
  throw std::invalid_argument(message.str());
}

// "a, b" at full precision, for messages about a pair of parameters.
inline std::string format_pair(double a, double b) {
  std::ostringstream text;
  text.precision(17);
  text << a << ", " << b;
  return text.str();
}

template <class Value>
void require(bool condition, std::string_view where, std::string_view parameter,
             std::string_view expected, const Value& got) {
  if (!condition) throw_invalid(where, parameter, expected, got);
}

}  // namespace hps::chaos::detail
