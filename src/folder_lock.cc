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
#include <vector>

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

// Creates `folder` when nothing is in its place; the levels it made,
// deepest first.
std::vector<fs::path> CreateMissing(const std::string& folder) {
  std::error_code code;
  const fs::file_status status = fs::symlink_status(folder, code);
  if (!fs::status_known(status)) {  // a folder on the way cannot be searched
    throw IoError("cannot read '" + folder + "': " + code.message());
  }
  if (fs::exists(status)) return {};
  const std::vector<fs::path> made = MissingLevels(folder);
  fs::create_directories(folder, code);
  if (code) {
    throw IoError("cannot create folder '" + folder + "': " + code.message());
  }
  return made;
}

// A descriptor of the folder, and its identity, whatever path names it.
int OpenFolder(const std::string& folder, std::pair<dev_t, ino_t>* key) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  struct stat info;
  if (fd < 0 || ::fstat(fd, &info) != 0) {
    const int error = errno;
    if (fd >= 0) ::close(fd);
    throw IoError("cannot open folder '" + folder + "': " +
                  std::strerror(error) +
                  " (walkopt reads and writes its results folder)");
  }
  *key = {info.st_dev, info.st_ino};
  return fd;
}

// Takes the process's lock on the folder `fd` opens (and `fd` with it):
// the flock, or one more share of the one this process holds. False on a
// file system without flock.
bool Acquire(int fd, const std::pair<dev_t, ino_t>& key,
             const std::string& folder) {
  std::lock_guard<std::mutex> guard(HeldMutex());
  Held& held = HeldFolders()[key];
  if (held.count > 0) {
    ::close(fd);
    ++held.count;
    return true;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    held = {fd, 1};
    return true;
  }
  const int error = errno;
  ::close(fd);
  HeldFolders().erase(key);
  if (error == EWOULDBLOCK) {
    throw ConfigError({folder, 0, 0}, "", "folder in use",
                      "a lock held by another walkopt process (a run, merge "
                      "or report writing into it)",
                      "a folder no other walkopt process writes (wait for "
                      "that one to finish, or choose another --out)");
  }
  return false;  // ENOLCK, EINVAL, ...: unlocked
}

}  // namespace

FolderLock::FolderLock(const std::string& folder, bool create) {
  if (create) created_ = CreateMissing(folder);
  std::error_code code;
  if (!fs::is_directory(folder, code)) return;
  const int fd = OpenFolder(folder, &key_);
  held_ = Acquire(fd, key_, folder);
}

std::vector<fs::path> MissingLevels(const std::string& folder) {
  std::vector<fs::path> levels;
  std::error_code ignored;
  for (fs::path level(folder);
       !level.empty() && !fs::exists(fs::symlink_status(level, ignored));
       level = level.parent_path()) {
    levels.push_back(level);
    if (level == level.parent_path()) break;
  }
  return levels;
}

void RemoveEmpty(const std::vector<fs::path>& levels) {
  std::error_code ignored;
  for (const fs::path& level : levels) fs::remove(level, ignored);
}

void FolderLock::RemoveCreatedFolders() {
  RemoveEmpty(created_);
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
