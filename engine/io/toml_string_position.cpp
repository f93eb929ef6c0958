#include "hps/io/toml_string_position.hpp"

namespace hps::io {
namespace {

bool is_continuation(unsigned char c) { return (c & 0xC0U) == 0x80U; }

// The byte index of a (line, column) point, or npos.
std::size_t byte_index(std::string_view document, SourcePoint p) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < document.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(document[i]);
    if (is_continuation(c)) continue;
    if (line == p.line && column == p.column) return i;
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::string_view::npos;
}

// How many bytes the escape sequence at document[i] (a backslash) decodes to,
// and how many raw bytes it spans.
void escape_size(std::string_view document, std::size_t i, std::size_t& raw, std::size_t& decoded) {
  const char kind = i + 1 < document.size() ? document[i + 1] : '\0';
  if (kind == 'u' || kind == 'U') {
    const std::size_t digits = kind == 'u' ? 4 : 8;
    raw = 2 + digits;
    unsigned long code = 0;
    for (std::size_t k = 0; k < digits && i + 2 + k < document.size(); ++k) {
      const char h = document[i + 2 + k];
      code = code * 16 + static_cast<unsigned long>(h <= '9' ? h - '0' : (h | 0x20) - 'a' + 10);
    }
    decoded = code < 0x80 ? 1 : code < 0x800 ? 2 : code < 0x10000 ? 3 : 4;
    return;
  }
  raw = 2;
  decoded = 1;
}

}  // namespace

SourcePoint string_character_position(std::string_view document, SourcePoint value_begin, std::size_t offset) {
  const SourcePoint fallback{value_begin.line, value_begin.column + 1 + static_cast<int>(offset)};
  std::size_t i = byte_index(document, value_begin);
  if (i == std::string_view::npos || (document[i] != '"' && document[i] != '\'')) return fallback;
  const char quote = document[i];
  const bool basic = quote == '"';
  const bool multi_line = document.substr(i, 3) == std::string_view(basic ? "\"\"\"" : "'''");
  SourcePoint at = value_begin;
  const auto advance = [&](std::size_t bytes) {
    for (std::size_t k = 0; k < bytes && i < document.size(); ++k, ++i) {
      const unsigned char c = static_cast<unsigned char>(document[i]);
      if (c == '\n') {
        ++at.line;
        at.column = 1;
      } else if (!is_continuation(c)) {
        ++at.column;
      }
    }
  };
  advance(multi_line ? 3 : 1);
  // A multi-line string drops a line break right after its opening quotes.
  if (multi_line && i < document.size() && document[i] == '\n') advance(1);
  else if (multi_line && document.substr(i, 2) == "\r\n") advance(2);
  std::size_t decoded = 0;
  while (i < document.size()) {
    const char c = document[i];
    if (c == quote && (!multi_line || document.substr(i, 3) == std::string_view(basic ? "\"\"\"" : "'''"))) break;
    if (!multi_line && c == '\n') break;
    std::size_t raw = 1, produced = 1;
    if (basic && c == '\\') {
      // A backslash ending a line of a multi-line basic string swallows the
      // line break and the white space after it.
      std::size_t j = i + 1;
      while (j < document.size() && (document[j] == ' ' || document[j] == '\t')) ++j;
      if (multi_line && j < document.size() && (document[j] == '\n' || document[j] == '\r')) {
        while (j < document.size() && (document[j] == ' ' || document[j] == '\t' || document[j] == '\n' ||
                                       document[j] == '\r')) {
          ++j;
        }
        advance(j - i);
        continue;
      }
      escape_size(document, i, raw, produced);
    } else if (multi_line && document.substr(i, 2) == "\r\n") {
      raw = 2;  // TOML normalizes a CRLF line break to one '\n'
    } else {
      // A character of several UTF-8 bytes decodes to as many.
      while (i + raw < document.size() && is_continuation(static_cast<unsigned char>(document[i + raw]))) ++raw;
      produced = raw;
    }
    if (decoded + produced > offset) return at;
    decoded += produced;
    advance(raw);
  }
  return offset <= decoded ? at : fallback;
}

}  // namespace hps::io
