#include "cli/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "number_format.h"

namespace walkopt {
namespace cli {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long total = std::lround(seconds);
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof(buffer), "%ld:%02ld:%02ld", total / 3600,
                  (total / 60) % 60, total % 60);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%02ld:%02ld", total / 60,
                  total % 60);
  }
  return buffer;
}

ProgressDisplay::ProgressDisplay(bool terminal) : terminal_(terminal) {
  start_ = std::chrono::steady_clock::now();
}

ProgressDisplay::~ProgressDisplay() { Finish(); }

void ProgressDisplay::OnStart(int total, int resumed) {
  std::lock_guard<std::mutex> lock(mutex_);
  total_ = total;
  resumed_ = resumed;
  start_ = std::chrono::steady_clock::now();
  if (!terminal_) {
    std::cerr << "walkopt: " << Counted(total - resumed, "case") << " to run";
    if (resumed > 0) {
      std::cerr << " (" << resumed << " of " << total << " already done)";
    }
    std::cerr << "\n";
  } else {
    Redraw();
    ticker_ = std::thread([this] { Tick(); });
  }
}

void ProgressDisplay::OnCaseStarted(const std::string& case_id) {
  (void)case_id;
}

void ProgressDisplay::OnCaseFinished(const SummaryRow& row, bool resumed) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  failed_ += !row.success;
  solved_ += !resumed;
  if (terminal_) {
    if (!row.success) {
      std::cerr << "\r\033[K"
                << "walkopt: case " << row.case_id << ": " << row.status
                << "\n";
    }
    Redraw();
    return;
  }
  if (resumed) return;  // announced in OnStart
  char line[256];
  std::snprintf(line, sizeof(line),
                "walkopt: [%d/%d] %s %s, sl = %.4g m, %d iterations, %.3g s",
                done_, total_, row.case_id.c_str(), row.status.c_str(), row.sl,
                row.iterations, row.solve_seconds);
  std::cerr << line << " (" << StatusText() << ")\n";
}

void ProgressDisplay::OnLog(const std::string& case_id,
                            const std::string& log) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (terminal_ && drawn_) std::cerr << "\r\033[K";
  std::cout << "==== case " << case_id << " ====\n" << log << std::flush;
  if (terminal_) Redraw();
}

std::string ProgressDisplay::StatusText() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
          .count();
  const int remaining = total_ - done_;
  const double eta = solved_ > 0 ? elapsed / solved_ * remaining : std::nan("");
  std::string text = std::to_string(done_) + "/" + std::to_string(total_) +
                     " done, " + std::to_string(failed_) + " failed, " +
                     FormatDuration(elapsed) + " elapsed";
  if (remaining > 0) text += ", ETA " + FormatDuration(eta);
  return text;
}

std::string ProgressLine(int done, int total, const std::string& status,
                         int columns) {
  constexpr int kBarWidth = 30, kMinBarWidth = 5;
  // A line that fills the last column wraps on some terminals, and a
  // wrapped line is no longer redrawn in place.
  const size_t room = static_cast<size_t>(std::max(columns - 1, 1));
  const int width = std::min(
      kBarWidth, static_cast<int>(room) - static_cast<int>(status.size()) - 3);
  std::string line = status;
  if (width >= kMinBarWidth) {
    const int filled = total > 0 ? width * done / total : width;
    line = "[" + std::string(filled, '#') + std::string(width - filled, '.') +
           "] " + status;
  }
  if (line.size() > room) line.resize(room);
  return line;
}

namespace {

// stderr's width in columns; 80 where it cannot be read.
int TerminalColumns() {
  winsize size{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) {
    return size.ws_col;
  }
  return 80;
}

}  // namespace

// Measured at every redraw: the window may be resized during a run.
void ProgressDisplay::Redraw() {
  std::cerr << "\r\033[K"
            << ProgressLine(done_, total_, StatusText(), TerminalColumns())
            << std::flush;
  drawn_ = true;
}

void ProgressDisplay::Tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    stop_.wait_for(lock, std::chrono::seconds(1));
    if (!stopping_) Redraw();
  }
}

void ProgressDisplay::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  stop_.notify_all();
  if (ticker_.joinable()) ticker_.join();
  if (terminal_ && drawn_) std::cerr << "\n";
}

}  // namespace cli
}  // namespace walkopt
