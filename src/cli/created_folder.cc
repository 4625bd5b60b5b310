#include "cli/created_folder.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "walkopt/results.h"

namespace walkopt {
namespace cli {

// The folders one CreatedFolder made, outermost first. `count` is
// published after each mkdir, and `paths` has its capacity reserved up
// front, so that the strings a signal handler reads never move.
struct CreatedFolders {
  std::vector<std::string> paths;
  std::atomic<size_t> count{0};
};

namespace {

namespace fs = std::filesystem;

// What the signal handler cleans up: the most recent CreatedFolder's.
std::atomic<CreatedFolders*> g_live{nullptr};
static_assert(std::atomic<CreatedFolders*>::is_always_lock_free);
static_assert(std::atomic<size_t>::is_always_lock_free);

// Never freed: a handler running on another thread may still be reading
// the folders of a CreatedFolder that has just gone.
CreatedFolders* NewCreatedFolders() {
  static std::mutex mutex;
  static auto* all = new std::vector<std::unique_ptr<CreatedFolders>>;
  std::lock_guard<std::mutex> lock(mutex);
  all->push_back(std::make_unique<CreatedFolders>());
  return all->back().get();
}

// Deepest first: a parent can only go once its child has.
void RemoveIfEmpty(const CreatedFolders& folders) {
  for (size_t i = folders.count.load(std::memory_order_acquire); i-- > 0;) {
    ::rmdir(folders.paths[i].c_str());  // refused, harmlessly, unless empty
  }
}

void Unpublish(CreatedFolders* folders) {
  g_live.compare_exchange_strong(folders, nullptr);
}

// `path` and those of its parents that do not exist, deepest first.
std::vector<std::string> MissingLevels(const std::string& path) {
  std::vector<std::string> levels;
  std::error_code ignored;
  for (fs::path level(path);
       !level.empty() && !fs::exists(fs::symlink_status(level, ignored));
       level = level.parent_path()) {
    levels.push_back(level.string());
    if (level == level.parent_path()) break;
  }
  return levels;
}

[[noreturn]] void Fail(CreatedFolders* folders, const std::string& path,
                       const std::string& reason) {
  Unpublish(folders);
  RemoveIfEmpty(*folders);
  throw IoError("cannot create folder '" + path + "': " + reason);
}

}  // namespace

CreatedFolder::CreatedFolder(const std::string& path)
    : folders_(NewCreatedFolders()) {
  const std::vector<std::string> levels = MissingLevels(path);
  folders_->paths.reserve(levels.size());
  g_live.store(folders_, std::memory_order_release);
  for (auto level = levels.rbegin(); level != levels.rend(); ++level) {
    if (::mkdir(level->c_str(), 0777) == 0) {
      folders_->paths.push_back(*level);
      folders_->count.store(folders_->paths.size(), std::memory_order_release);
    } else if (errno != EEXIST) {  // EEXIST: made meanwhile, not by us
      Fail(folders_, path, std::strerror(errno));
    }
  }
  std::error_code ignored;
  if (!fs::is_directory(path, ignored)) {
    Fail(folders_, path, "a file of that name exists");
  }
}

CreatedFolder::~CreatedFolder() {
  if (folders_ == nullptr) return;  // kept
  Unpublish(folders_);
  RemoveIfEmpty(*folders_);
}

void CreatedFolder::Keep() {
  if (folders_ != nullptr) Unpublish(folders_);
  folders_ = nullptr;
}

void RemoveCreatedFoldersOnSignal() {
  const CreatedFolders* folders = g_live.load(std::memory_order_acquire);
  if (folders != nullptr) RemoveIfEmpty(*folders);
}

}  // namespace cli
}  // namespace walkopt
