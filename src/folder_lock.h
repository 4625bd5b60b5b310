// walkopt (internal): an exclusive lock on a results folder, held while a
// run, a merge or a report writes into it.
//
// Two processes writing one folder mix their files: the second's study.json
// beside the first's solutions, summaries of one config over cases of
// another, and the second's clean-up removing the first's temporaries
// mid-write. The lock is an advisory flock(2) on the folder itself (no lock
// file is left behind), released when the last lock of the process on it
// is destroyed or the process dies, so a killed run never leaves a folder
// locked. Within one process the lock nests: the command line holds it
// over a run and its report, and RunStudy, which takes it for library
// callers, holds it again. On a file system without flock the folder is
// written unlocked.
#ifndef WALKOPT_FOLDER_LOCK_H_
#define WALKOPT_FOLDER_LOCK_H_

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace walkopt {

// The levels of `folder` that do not exist yet, deepest first: what making
// it creates.
std::vector<std::filesystem::path> MissingLevels(const std::string& folder);
// Removes those of `levels` that are still empty, deepest first.
void RemoveEmpty(const std::vector<std::filesystem::path>& levels);

class FolderLock {
 public:
  // Locks `folder`, first creating it when it does not exist and `create`
  // is set. Throws ConfigError (exit 2) when another process holds the
  // lock, IoError when the folder cannot be created or opened. A path that
  // is no folder (a file, a link to nothing; or a missing folder without
  // `create`) is left alone, unlocked: the caller's checks say what is
  // there.
  explicit FolderLock(const std::string& folder, bool create = true);
  ~FolderLock();
  // Removes again the folders the constructor created, those still empty:
  // for a command refused after the lock, which is to leave nothing behind.
  void RemoveCreatedFolders();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::vector<std::filesystem::path> created_;  // deepest first
  bool held_ = false;
  std::pair<dev_t, ino_t> key_{};  // the folder's identity, whatever its path
};

}  // namespace walkopt

#endif  // WALKOPT_FOLDER_LOCK_H_
