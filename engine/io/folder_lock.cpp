#include "hps/io/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace hps::io {

FolderLock::FolderLock(const std::filesystem::path& folder)
    : path_(folder.parent_path() / ("." + folder.filename().string() + ".lock")) {
  // The file may be removed by the holder between our open and our flock:
  // then we hold a lock on a name nobody else sees, and must try again.
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw std::runtime_error("cannot create the lock file " + path_.string() + ": " + std::strerror(errno));
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK) {
        throw FolderBusy(folder.string() + " is in use by another hps study (it holds " + path_.string() +
                         "); wait for it to end, or choose another --out");
      }
      throw std::runtime_error("cannot lock " + path_.string() + ": " + std::strerror(error));
    }
    struct stat held {}, named {};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino) {
      return;
    }
    ::close(fd_);
    fd_ = -1;
  }
}

FolderLock::~FolderLock() { release(); }

void FolderLock::release() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
  fd_ = -1;
}

}  // namespace hps::io
