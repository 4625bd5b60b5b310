// Progress of `walkopt run` on stderr: a one-line bar redrawn in place when
// stderr is a terminal, one plain line per finished case otherwise (logs,
// Slurm output files).
#ifndef WALKOPT_SRC_CLI_PROGRESS_H_
#define WALKOPT_SRC_CLI_PROGRESS_H_

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "walkopt/study_runner.h"

namespace walkopt {
namespace cli {

// The bar's line for a terminal `columns` wide: the bar narrowed (down to
// 5 cells, then left out) and the status cut so that the line fits in one
// column less.
std::string ProgressLine(int done, int total, const std::string& status,
                         int columns);

class ProgressDisplay : public RunObserver {
 public:
  // `terminal`: redraw a bar (and tick every second); otherwise plain lines.
  explicit ProgressDisplay(bool terminal);
  ~ProgressDisplay() override;

  void OnStart(int total, int resumed) override;
  void OnCaseStarted(const std::string& case_id) override;
  void OnCaseFinished(const SummaryRow& row, bool resumed) override;
  void OnLog(const std::string& case_id, const std::string& log) override;

  // Ends the bar line; call once the run returns.
  void Finish();

 private:
  std::string StatusText() const;  // "3/12 done, 1 failed, 00:12, ETA 00:30"
  void Redraw();
  void Tick();

  const bool terminal_;
  std::mutex mutex_;
  std::condition_variable stop_;
  std::thread ticker_;
  bool stopping_ = false;
  bool drawn_ = false;
  int total_ = 0, done_ = 0, failed_ = 0, resumed_ = 0, solved_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// "01:05", "1:02:03".
std::string FormatDuration(double seconds);

}  // namespace cli
}  // namespace walkopt

#endif  // WALKOPT_SRC_CLI_PROGRESS_H_
