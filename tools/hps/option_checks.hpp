#pragma once

#include <cstdlib>

// Validators for the typed command-line options. CLI11 2.1.2's own report
// the option but not in words what it takes (PositiveNumber says "Value 0 not
// in range 0.000000 to 1797693...", CheckedTransformer lists the enumerators'
// integer codes and also accepts them), so these say "expected ..., got ...";
// CLI11 puts the option's name in front and the program exits with 2.

#include <charconv>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

namespace hps::cli {

namespace detail {
std::string integer_expectation(long long lo, long long hi, bool unbounded);
std::string choice_expectation(const std::vector<std::string>& names);
}  // namespace detail

// An integer of type T in [lo, hi] (for options of type T, std::optional<T>
// or std::vector<T>); the type's own limit when hi is left out.
template <class T>
CLI::Validator integer_in(T lo, T hi = std::numeric_limits<T>::max()) {
  const bool unbounded = hi == std::numeric_limits<T>::max();
  const std::string expected =
      detail::integer_expectation(static_cast<long long>(lo), static_cast<long long>(hi), unbounded);
  return CLI::Validator(
      [lo, hi, expected](std::string& input) -> std::string {
        T value{};
        const char* end = input.data() + input.size();
        const auto [stop, error] = std::from_chars(input.data(), end, value);
        if (error == std::errc() && stop == end && value >= lo && value <= hi) return {};
        return "expected " + expected + ", got '" + input + "'";
      },
      unbounded ? ">= " + std::to_string(lo) : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

// Any integer of type T: what the command line itself requires of an
// integer option whose range the engine's validate() checks (the engine's
// message then names the option, validate_study).
template <class T>
CLI::Validator an_integer() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        T value{};
        const char* end = input.data() + input.size();
        const auto [stop, error] = std::from_chars(input.data(), end, value);
        if (error == std::errc() && stop == end) return {};
        return "expected an integer, got '" + input + "'";
      },
      "integer");
}

// Any number (the engine checks its range).
inline CLI::Validator a_number() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        char* end = nullptr;
        std::strtod(input.c_str(), &end);
        if (!input.empty() && end == input.c_str() + input.size()) return {};
        return "expected a number, got '" + input + "'";
      },
      "number");
}

// One of an enumeration's names: read by the engine's parser (`parse`),
// listed in messages by its printer (`name_of`) for each of `values`, and made
// into the enumerator so that the option can be a std::optional<Enum>.
template <class Enum>
CLI::Validator named(std::optional<Enum> (*parse)(std::string_view), const char* (*name_of)(Enum),
                     std::initializer_list<Enum> values) {
  std::vector<std::string> names;
  for (const Enum v : values) names.emplace_back(name_of(v));
  const std::string expected = detail::choice_expectation(names);
  return CLI::Validator(
      [parse, expected](std::string& input) -> std::string {
        const std::optional<Enum> value = parse(input);
        if (!value) return "expected " + expected + ", got '" + input + "'";
        // CLI11 reads an enumeration from its underlying integer.
        input = std::to_string(static_cast<std::underlying_type_t<Enum>>(*value));
        return {};
      },
      "{" + CLI::detail::join(names, "|") + "}");
}

}  // namespace hps::cli
