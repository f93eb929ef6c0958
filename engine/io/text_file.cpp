#include "hps/io/text_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "hps/io/fault_point.hpp"

namespace hps::io {

void write_text_file(const std::string& path, const std::string& text) {
  const auto fail = [&](const char* what) {
    throw std::runtime_error("writing " + path + " failed: " + what + ": " + std::strerror(errno));
  };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("open");
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      const int error = errno;
      ::close(fd);
      errno = error;
      fail("write");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail("close");
  fault_point("written:" + std::filesystem::path(path).filename().string());
}

}  // namespace hps::io
