// walkopt (internal): an exclusive lock on a results folder, held while a
// run or a merge writes into it.
//
// Two processes writing one folder mix their files: the second's study.json
// beside the first's solutions, summaries of one config over cases of
// another, and the second's clean-up removing the first's temporaries
// mid-write. The lock is an advisory flock(2) on the folder itself (no lock
// file is left behind), released when the lock is destroyed or the process
// dies, so a killed run never leaves a folder locked. On a file system
// without flock the folder is written unlocked, as before.
#ifndef WALKOPT_FOLDER_LOCK_H_
#define WALKOPT_FOLDER_LOCK_H_

#include <string>

namespace walkopt {

class FolderLock {
 public:
  // Creates `folder` when it does not exist and locks it. Throws
  // ConfigError (exit 2) when another process holds the lock, IoError when
  // the folder cannot be created. A path that exists but is no folder is
  // left alone, unlocked: RunFolder::CheckOwner refuses it.
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace walkopt

#endif  // WALKOPT_FOLDER_LOCK_H_
