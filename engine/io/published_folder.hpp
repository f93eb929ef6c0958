#pragma once

#include <filesystem>
#include <string>

#include "hps/io/folder_lock.hpp"

namespace hps::io {

// An output folder that is complete or absent, as a database commit is.
// The writers write into a fresh staging folder `<target>.unfinished`
// beside the target (holding the marker file UNFINISHED while they do);
// publish() syncs every file and folder and swaps the staging folder with
// the target in one rename, so a reader sees the previous result or the new
// one, never a mixture, and nothing of the previous run survives. Until
// then the target is not touched: a study's checkpoint kept there survives
// a failed or killed publish. A process killed before publishing leaves the
// staging folder, its name and marker saying what it is; the next study
// into the target removes it.
//
// The folder is locked (FolderLock) from construction to destruction: one
// study per output folder at a time.
class PublishedFolder {
 public:
  // Locks `target` (FolderBusy when another process holds it) and makes the
  // staging folder. Throws std::invalid_argument, before anything is
  // created, when the target is not a folder hps may replace: a file, the
  // current directory or one above it, or a non-empty folder without any of
  // the files an hps command writes (summary.json, simulate.json,
  // compare.json, converge.json, risk.json, checkpoint.hpsstate, shard.hpsstate,
  // risk_shard.hpsstate).
  explicit PublishedFolder(const std::filesystem::path& target);
  // Not published (an error was thrown): removes the staging folder, so a
  // write error leaves nothing half-written, and the target if this object
  // created it and it is empty.
  ~PublishedFolder();
  PublishedFolder(const PublishedFolder&) = delete;
  PublishedFolder& operator=(const PublishedFolder&) = delete;

  // Where the result will be once published (absolute, symbolic links resolved).
  const std::filesystem::path& target() const { return target_; }
  // Where the writers write now.
  const std::filesystem::path& staging() const { return staging_; }
  // A file of the staging folder.
  std::string file(const std::string& name) const { return (staging_ / name).string(); }
  // Creates the target folder if it does not exist, for files that live
  // there while the study runs (its checkpoint).
  void create_target() const;

  // Makes the staging folder the target; throws std::runtime_error naming
  // the file or folder when syncing or renaming fails (the target then is
  // as it was).
  void publish();

 private:
  std::filesystem::path target_, staging_;
  std::filesystem::path first_created_;  // the outermost folder above the target this object made, if any
  bool target_existed_ = false;
  bool published_ = false;
  FolderLock lock_;
};

}  // namespace hps::io
