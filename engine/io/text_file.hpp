#pragma once

#include <string>

namespace hps::io {

// Writes `text` to a new file at `path`; throws std::runtime_error naming
// the file and the system's reason when any write fails (a full disk, a
// file size limit). Then passes the fault point `written:<file name>`.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace hps::io
