#include "tools/hps/option_checks.hpp"

namespace hps::cli::detail {

std::string integer_expectation(long long lo, long long hi, bool unbounded) {
  if (unbounded) return lo == 0 ? "a non-negative integer" : lo == 1 ? "a positive integer" : "an integer >= " + std::to_string(lo);
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

std::string choice_expectation(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
    text += names[i];
  }
  return text;
}

}  // namespace hps::cli::detail
