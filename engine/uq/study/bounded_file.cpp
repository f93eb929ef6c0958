#include "hps/uq/study/bounded_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hps::uq {

std::string byte_size_text(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024.0 && unit < 6) {
    bytes /= 1024.0;
    ++unit;
  }
  char text[48];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, units[unit]);
  return text;
}

std::string read_bounded_file(const std::string& path, std::uint64_t limit) {
  // Non-blocking, so that opening a pipe with no writer does not wait.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw BoundedFileError(std::string("cannot open the file: ") + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw BoundedFileError(S_ISDIR(info.st_mode) ? "is a folder, not a file"
                                                 : "is not a regular file (a device, a pipe or a socket)");
  }
  if (static_cast<std::uint64_t>(info.st_size) > limit) {
    ::close(fd);
    throw BoundedFileError("is " + byte_size_text(static_cast<double>(info.st_size)) + ", more than the " +
                           byte_size_text(static_cast<double>(limit)) + " such a file may be");
  }
  std::string text(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t used = 0;
  for (;;) {
    // A file that grows while it is read is still bounded.
    if (used == text.size()) {
      if (used > limit) break;
      text.resize(std::min<std::uint64_t>(limit + 1, used + 65536));
      if (used == text.size()) break;
    }
    const ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw BoundedFileError(std::string("cannot be read: ") + std::strerror(error));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (used > limit) {
    throw BoundedFileError("grew beyond the " + byte_size_text(static_cast<double>(limit)) +
                           " such a file may be while it was read");
  }
  text.resize(used);
  return text;
}

}  // namespace hps::uq
