#include "folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>

#include "walkopt/config_error.h"
#include "walkopt/results.h"

namespace walkopt {

FolderLock::FolderLock(const std::string& folder) {
  std::error_code code;
  if (!std::filesystem::exists(folder, code)) {
    std::filesystem::create_directories(folder, code);
    if (code) {
      throw IoError("cannot create folder '" + folder + "': " + code.message());
    }
  }
  if (!std::filesystem::is_directory(folder, code)) return;
  fd_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) return;  // unreadable: CheckOwner and the writes say so
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int error = errno;
  ::close(fd_);
  fd_ = -1;
  if (error == EWOULDBLOCK) {
    throw ConfigError({folder, 0, 0}, "", "folder in use",
                      "a lock held by another walkopt process (a run or a "
                      "merge writing into it)",
                      "a folder no other walkopt process writes (wait for "
                      "that one to finish, or choose another --out)");
  }
  // No flock on this file system (ENOLCK, EINVAL, ...): unlocked.
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace walkopt
