#include "folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "walkopt/config_error.h"
#include "walkopt/results.h"

namespace walkopt {
namespace {

namespace fs = std::filesystem;

// The folders this process has locked: the descriptor that holds each
// flock, and how many FolderLocks share it.
struct Held {
  int fd = -1;
  int count = 0;
};
std::mutex& HeldMutex() {
  static std::mutex mutex;
  return mutex;
}
std::map<std::pair<dev_t, ino_t>, Held>& HeldFolders() {
  static std::map<std::pair<dev_t, ino_t>, Held> held;
  return held;
}

}  // namespace

FolderLock::FolderLock(const std::string& folder, bool create) {
  std::error_code code;
  const fs::file_status status = fs::symlink_status(folder, code);
  if (!fs::status_known(status)) {  // a folder on the way cannot be searched
    throw IoError("cannot read '" + folder + "': " + code.message());
  }
  if (create && !fs::exists(status)) {
    for (fs::path level(folder);
         !level.empty() && !fs::exists(fs::symlink_status(level, code));
         level = level.parent_path()) {
      created_.push_back(level);
      if (level == level.parent_path()) break;
    }
    fs::create_directories(folder, code);
    if (code) {
      throw IoError("cannot create folder '" + folder + "': " + code.message());
    }
  }
  if (!fs::is_directory(folder, code)) return;
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  struct stat info;
  if (fd < 0 || ::fstat(fd, &info) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    throw IoError("cannot open folder '" + folder + "': " +
                  std::strerror(error) +
                  " (walkopt reads and writes its results folder)");
  }
  key_ = {info.st_dev, info.st_ino};
  std::lock_guard<std::mutex> guard(HeldMutex());
  Held& held = HeldFolders()[key_];
  if (held.count > 0) {  // this process holds it already
    ::close(fd);
    ++held.count;
    held_ = true;
    return;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    held = {fd, 1};
    held_ = true;
    return;
  }
  const int error = errno;
  ::close(fd);
  HeldFolders().erase(key_);
  if (error == EWOULDBLOCK) {
    throw ConfigError({folder, 0, 0}, "", "folder in use",
                      "a lock held by another walkopt process (a run, merge "
                      "or report writing into it)",
                      "a folder no other walkopt process writes (wait for "
                      "that one to finish, or choose another --out)");
  }
  // No flock on this file system (ENOLCK, EINVAL, ...): unlocked.
}

void FolderLock::RemoveCreatedFolders() {
  std::error_code ignored;
  for (const fs::path& level : created_) fs::remove(level, ignored);
  created_.clear();
}

FolderLock::~FolderLock() {
  if (!held_) return;
  std::lock_guard<std::mutex> guard(HeldMutex());
  auto it = HeldFolders().find(key_);
  if (it == HeldFolders().end() || --it->second.count > 0) return;
  ::close(it->second.fd);  // releases the lock
  HeldFolders().erase(it);
}

}  // namespace walkopt
