#pragma once

#include <filesystem>
#include <stdexcept>

namespace hps::io {

// Thrown when another process holds the lock of an output folder.
class FolderBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One writer per output folder: an advisory lock (flock) on the file
// `.<name>.lock` beside the folder `<name>`. Beside, not inside, because
// publishing replaces the folder itself. The lock is taken at once or
// refused (FolderBusy): a second study waits for nobody. The lock file is
// removed on release; one left by a killed process holds no lock and is
// taken over.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Removes the lock file and releases the lock now (the destructor does
  // nothing more).
  void release();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace hps::io
