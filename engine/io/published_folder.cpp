#include "hps/io/published_folder.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "hps/io/fault_point.hpp"
#include "hps/io/text_file.hpp"

namespace hps::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMarker = "UNFINISHED";

// The files that say "an hps command wrote this folder": only such a folder
// (or an empty one) is replaced as a whole.
bool written_by_hps(const fs::path& folder) {
  for (const char* name : {"summary.json", "simulate.json", "compare.json", "converge.json", "risk.json",
                           "checkpoint.hpsstate", "shard.hpsstate", "risk_shard.hpsstate"}) {
    if (fs::exists(folder / name)) return true;
  }
  return false;
}

fs::path resolved(const fs::path& requested) {
  fs::path path = fs::absolute(requested).lexically_normal();
  if (!path.has_filename()) path = path.parent_path();  // "out/" names "out"
  path = fs::weakly_canonical(path);                    // a link to a folder: the folder it names
  if (path == path.root_path() || !path.has_filename()) {
    throw std::invalid_argument(requested.string() + ": not a folder hps can write its results to");
  }
  return path;
}

// A folder's target must not be where the process or its user stands:
// publishing moves the folder away.
bool holds_current_directory(const fs::path& folder) {
  std::error_code ignored;
  const fs::path here = fs::weakly_canonical(fs::current_path(), ignored);
  for (fs::path p = here; !p.empty(); p = p.parent_path()) {
    if (p == folder) return true;
    if (p == p.parent_path()) break;
  }
  return false;
}

fs::path checked_target(const fs::path& requested) {
  const fs::path target = resolved(requested);
  if (fs::exists(target)) {
    if (!fs::is_directory(target)) {
      throw std::invalid_argument(requested.string() + " exists and is not a folder: choose another output folder");
    }
    if (holds_current_directory(target)) {
      throw std::invalid_argument(requested.string() + " is the current directory or holds it: hps replaces its "
                                  "output folder as a whole; choose a folder below");
    }
    if (!fs::is_empty(target) && !written_by_hps(target)) {
      throw std::invalid_argument(requested.string() + " holds files hps did not write (no summary.json, "
                                  "checkpoint.hpsstate or another hps result): hps replaces its output folder as "
                                  "a whole; choose a new or empty folder");
    }
  }
  return target;
}

// The outermost folder of `folder`'s path that does not exist yet (empty if
// it exists): what a refused or failed command removes again.
fs::path first_missing_folder(const fs::path& folder) {
  fs::path missing;
  for (fs::path p = folder; !p.empty() && !fs::exists(p); p = p.parent_path()) {
    missing = p;
    if (p == p.parent_path()) break;
  }
  return missing;
}

void sync_path(const fs::path& path, bool folder) {
  const int fd = ::open(path.c_str(), (folder ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("writing " + path.string() + " failed: fsync: " + std::strerror(error));
  }
  ::close(fd);
}

}  // namespace

PublishedFolder::PublishedFolder(const fs::path& target)
    : target_(checked_target(target)),
      staging_(target_.parent_path() / (target_.filename().string() + ".unfinished")),
      first_created_(first_missing_folder(target_.parent_path())),
      target_existed_(fs::exists(target_)),
      lock_((fs::create_directories(target_.parent_path()), target_)) {
  // Under the lock, a staging folder left by a killed study is nobody's.
  fs::remove_all(staging_);
  fs::create_directory(staging_);
  try {
    write_text_file(file(kMarker),
                    "hps is writing a result here, or was and did not finish (killed, or the machine stopped).\n"
                    "The finished result appears as " + target_.filename().string() +
                    "; this folder can be removed.\n");
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
    throw;
  }
}

PublishedFolder::~PublishedFolder() {
  if (published_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
  if (!target_existed_ && fs::is_directory(target_, ignored) && fs::is_empty(target_, ignored)) {
    fs::remove(target_, ignored);
  }
  lock_.release();  // its file is in the folder above
  if (!first_created_.empty()) {
    for (fs::path p = target_.parent_path(); fs::is_directory(p, ignored) && fs::is_empty(p, ignored); p = p.parent_path()) {
      fs::remove(p, ignored);
      if (p == first_created_) break;
    }
  }
}

void PublishedFolder::create_target() const { fs::create_directories(target_); }

void PublishedFolder::publish() {
  fs::remove(staging_ / kMarker);
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(staging_)) {
    if (entry.is_regular_file() || entry.is_directory()) sync_path(entry.path(), entry.is_directory());
  }
  sync_path(staging_, true);
  fault_point("before-publish");
  const auto fail = [&](const char* what) {
    throw std::runtime_error(std::string("publishing ") + staging_.string() + " as " + target_.string() + " failed: " +
                             what + ": " + std::strerror(errno));
  };
  bool swapped = false;
  if (fs::exists(target_)) {
    // One step: the target holds the old files or the new ones.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
      swapped = true;
    } else if (errno == EINVAL || errno == ENOSYS) {
      // A file system without the exchange: the target is briefly absent,
      // never a mixture.
      const fs::path previous = target_.parent_path() / (target_.filename().string() + ".previous");
      std::error_code ignored;
      fs::remove_all(previous, ignored);
      if (::rename(target_.c_str(), previous.c_str()) != 0) fail("rename");
      if (::rename(staging_.c_str(), target_.c_str()) != 0) {
        const int error = errno;
        ::rename(previous.c_str(), target_.c_str());  // the previous result back in place
        errno = error;
        fail("rename");
      }
      fs::remove_all(previous, ignored);
    } else {
      fail("rename");
    }
  } else if (::rename(staging_.c_str(), target_.c_str()) != 0) {
    fail("rename");
  }
  published_ = true;
  sync_path(target_.parent_path(), true);
  fault_point("published");
  if (swapped) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);  // now the previous result
  }
}

}  // namespace hps::io
