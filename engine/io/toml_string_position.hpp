#pragma once

#include <cstddef>
#include <string_view>

namespace hps::io {

struct SourcePoint {
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based, in characters (UTF-8 code points), as toml++ counts
};

// Where the character at `offset` of a TOML string value's decoded text lies
// in the document: toml++ gives the value's start (its opening quote), and
// this walks the raw text from there through the quotes, escapes and line
// breaks of the four TOML string kinds. Falls back to the start plus the
// offset when the document does not match (e.g. it was not kept).
SourcePoint string_character_position(std::string_view document, SourcePoint value_begin, std::size_t offset);

}  // namespace hps::io
