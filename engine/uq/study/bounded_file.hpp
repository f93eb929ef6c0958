#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace hps::uq {

// Why a file was not read; the message does not name the file (the caller
// adds it, with the kind of file it expected).
class BoundedFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The whole of a regular file of at most `limit` bytes. Every file hps
// reads is untrusted: a device (/dev/zero, /dev/urandom, or a link to one),
// a pipe or a folder is refused before a byte is read, and so is a file
// larger than `limit`, so that no input makes hps hold more than it asked.
std::string read_bounded_file(const std::string& path, std::uint64_t limit);

// "16 MiB", "1.5 GiB": a size for messages.
std::string byte_size_text(double bytes);

}  // namespace hps::uq
