// The output folder of a command that writes into it only at its end
// (`walkopt bench`). It is made at the start, so that a folder that cannot
// be made fails before minutes of solving; should the command then fail or
// be interrupted before it writes there, the folders it made are removed
// again while still empty. A folder that existed is never removed.
//
//   CreatedFolder folder(path);  // mkdir -p; throws IoError
//   ... solve, then write into path ...
//   folder.Keep();
//
// Pitfalls: only folders still empty are removed (rmdir), so one the
// command or anybody else has written into stays. The signal handler
// cleans up after the most recent CreatedFolder of the process.
#ifndef WALKOPT_SRC_CLI_CREATED_FOLDER_H_
#define WALKOPT_SRC_CLI_CREATED_FOLDER_H_

#include <string>

namespace walkopt {
namespace cli {

struct CreatedFolders;

class CreatedFolder {
 public:
  // Makes `path` and its missing parents. Throws IoError (having removed
  // what it made).
  explicit CreatedFolder(const std::string& path);
  // Removes the folders it made that are still empty, unless kept.
  ~CreatedFolder();
  CreatedFolder(const CreatedFolder&) = delete;
  CreatedFolder& operator=(const CreatedFolder&) = delete;

  // The command has written its results: the folders stay.
  void Keep();

 private:
  CreatedFolders* folders_;  // owned by a list that outlives every handler
};

// For the SIGINT and SIGTERM handler: removes the folders that the live
// CreatedFolder made and that are still empty. Async-signal-safe: an
// atomic load and rmdir(2).
void RemoveCreatedFoldersOnSignal();

}  // namespace cli
}  // namespace walkopt

#endif  // WALKOPT_SRC_CLI_CREATED_FOLDER_H_
