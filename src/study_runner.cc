#include "walkopt/study_runner.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "folder_lock.h"

namespace walkopt {

bool RunOptions::IsValid(std::string* error) const {
  std::string problem;
  if (output_dir.empty()) {
    problem = "no output folder given";
  } else if (threads < 0) {
    problem = "threads = " + std::to_string(threads) +
              ": need 0 (every core) or more";
  } else {
    shard.IsValid(&problem);
  }
  if (problem.empty()) return true;
  if (error != nullptr) *error = "RunOptions: " + problem;
  return false;
}

int DefaultThreadCount() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(cores);
}

void SolveStudyCase(const StudyCase& study_case, const WarmStart* warm_start,
                    bool verbose, std::ostream* log,
                    WalkingStepResult* result) {
  if (result == nullptr) return;
  WalkingStepOptions options = study_case.options;
  options.solver.log = log;
  options.solver.verbose = verbose;
  const auto start = std::chrono::steady_clock::now();
  SolveWalkingStep(options, warm_start, result);
  const std::chrono::duration<double> elapsed =
      std::chrono::steady_clock::now() - start;
  if (result->solve_seconds <= 0.0) result->solve_seconds = elapsed.count();
  if (result->total_mass <= 0.0) {
    result->total_mass = options.model.total_mass();
  }
}

namespace {

// One case of the shard and what is known about it.
struct Slot {
  int case_index = -1;
  int source_slot = -1;  // the warm-start source, when it is in the shard
  bool done = false;
  bool running = false;
  bool resumed = false;
  SummaryRow row;
  WarmStart warm_start;  // of this case's own solution, when it converged
};

class Runner {
 public:
  Runner(const Study& study, const RunOptions& options, RunObserver* observer)
      : study_(study),
        options_(options),
        observer_(observer),
        folder_(options.output_dir) {}

  RunReport Run() {
    std::string error;
    if (!options_.IsValid(&error) || !study_.IsValid(&error)) {
      throw std::invalid_argument(error);
    }
    const FolderLock lock(options_.output_dir);
    folder_.CheckOwner(study_.name);
    folder_.Prepare();
    const std::vector<int> indices = ShardCaseIndices(study_, options_.shard);
    MakeSlots(indices);
    int resumed = 0;
    if (options_.resume) resumed = Resume();
    // Only once resume accepted the folder: a refused run changes nothing.
    // The summaries go first: their removal refuses a folder in a file's
    // place before anything is changed.
    folder_.RemoveSummaries();
    if (!options_.resume) RemoveEarlierSolutions();
    folder_.WriteManifest(study_, options_.shard, indices);
    if (observer_ != nullptr) {
      observer_->OnStart(static_cast<int>(slots_.size()), resumed);
      for (const Slot& slot : slots_) {
        if (slot.resumed) observer_->OnCaseFinished(slot.row, true);
      }
    }
    RunWorkers();
    if (error_) std::rethrow_exception(error_);
    RunReport report;
    for (const Slot& slot : slots_) {
      report.rows.push_back(slot.row);
      report.num_failed += !slot.row.success;
      (slot.resumed ? report.num_resumed : report.num_solved) += 1;
    }
    folder_.WriteSummaries(study_.name, report.rows);
    return report;
  }

 private:
  void MakeSlots(const std::vector<int>& indices) {
    std::map<int, int> slot_of_case;
    for (int index : indices) {
      Slot slot;
      slot.case_index = index;
      const int source = study_.cases[index].warm_start_source;
      const auto it = slot_of_case.find(source);
      slot.source_slot = it == slot_of_case.end() ? -1 : it->second;
      slot_of_case[index] = static_cast<int>(slots_.size());
      slots_.push_back(slot);
    }
  }

  // A run that solves every case afresh first removes what an earlier run
  // of the folder wrote for them, solution.json (which marks a case done)
  // first: stopped part way, it leaves no case, config or figure of
  // another config that --resume or the report would take for this run's.
  void RemoveEarlierSolutions() const {
    for (const Slot& slot : slots_) {
      folder_.RemoveCase(study_.cases[slot.case_index].id);
    }
  }

  int Resume() {
    int resumed = 0;
    for (Slot& slot : slots_) {
      const StudyCase& c = study_.cases[slot.case_index];
      StoredCase stored;
      if (!folder_.ReadCase(c.id, &stored, nullptr)) continue;
      if (stored.fingerprint != CaseFingerprint(study_, slot.case_index)) {
        throw ConfigError(
            {folder_.SolutionPath(c.id), 0, 0}, "", "results of another config",
            "case '" + c.id + "' solved from a different config or warm start",
            "results of this study's config; run without --resume to redo "
            "every case, or choose another --out");
      }
      slot.row = stored.row;
      // The study's own: a folder of an earlier version may lack some.
      slot.row.swept = c.swept;
      slot.warm_start = std::move(stored.warm_start);
      slot.done = slot.resumed = true;
      ++resumed;
    }
    return resumed;
  }

  // The warm start a case gets is that of the nearest converged case up its
  // chain; it is determined once every case up to that one is done.
  bool Determined(int slot) const {
    while (slot >= 0) {
      if (!slots_[slot].done) return false;
      if (slots_[slot].row.success) return true;
      slot = slots_[slot].source_slot;
    }
    return true;
  }

  // The slot whose solution starts this one, or -1 for the automatic guess.
  int WarmStartSlot(int slot) const {
    for (int s = slots_[slot].source_slot; s >= 0; s = slots_[s].source_slot) {
      if (slots_[s].row.success) {
        return slots_[s].warm_start.x.empty() ? -1 : s;
      }
    }
    return -1;
  }

  // The next case to solve, or -1 when none is ready; *finished when there
  // is nothing left at all.
  int NextReady(bool* finished) const {
    *finished = true;
    for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
      if (slots_[i].done) continue;
      *finished = false;
      if (!slots_[i].running && Determined(slots_[i].source_slot)) return i;
    }
    return -1;
  }

  void Work() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      bool finished = false;
      int slot = -1;
      while (!error_ && (slot = NextReady(&finished)) < 0 && !finished) {
        ready_.wait(lock);
      }
      if (error_ || finished) return;
      slots_[slot].running = true;
      const int source = WarmStartSlot(slot);
      const WarmStart warm_start =
          source >= 0 ? slots_[source].warm_start : WarmStart();
      const int source_case = source >= 0 ? slots_[source].case_index : -1;
      const StudyCase& c = study_.cases[slots_[slot].case_index];
      if (observer_ != nullptr) observer_->OnCaseStarted(c.id);
      lock.unlock();
      try {
        Solve(slot, source >= 0 ? &warm_start : nullptr, source_case);
      } catch (...) {
        lock.lock();
        if (!error_) error_ = std::current_exception();
        ready_.notify_all();
        return;
      }
      lock.lock();
      ready_.notify_all();
    }
  }

  // Runs without the lock but for the bookkeeping at the end.
  // `source_case`: the case whose solution `warm_start` is, or -1.
  void Solve(int slot, const WarmStart* warm_start, int source_case) {
    const int index = slots_[slot].case_index;
    const StudyCase& c = study_.cases[index];
    std::ostringstream log;
    WalkingStepResult result;
    const bool print =
        !options_.quiet && (options_.verbose || c.options.solver.verbose);
    const bool live = print && threads_ == 1;
    SolveStudyCase(c, warm_start, live, &log, &result);
    folder_.WriteCase(study_, index, result, log.str(),
                      result.warm_started ? source_case : -1);
    SummaryRow row = MakeSummaryRow(c, result);
    WarmStart own;
    own.x = result.x;
    if (!result.stages.empty()) {
      own.constraint_multipliers =
          result.stages.back().summary.constraint_multipliers;
      own.bound_multipliers = result.stages.back().summary.bound_multipliers;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    slots_[slot].row = row;
    slots_[slot].warm_start = std::move(own);
    slots_[slot].done = true;
    slots_[slot].running = false;
    if (observer_ != nullptr) {
      if (print && !live) observer_->OnLog(c.id, log.str());
      observer_->OnCaseFinished(row, false);
    }
  }

  void RunWorkers() {
    int pending = 0;
    for (const Slot& slot : slots_) pending += !slot.done;
    if (pending == 0) return;
    threads_ = options_.threads > 0 ? options_.threads : DefaultThreadCount();
    threads_ = std::max(1, std::min(threads_, pending));
    if (threads_ == 1) {
      Work();
      return;
    }
    std::vector<std::thread> workers;
    for (int i = 0; i < threads_; ++i) workers.emplace_back([this] { Work(); });
    for (std::thread& worker : workers) worker.join();
  }

  const Study& study_;
  const RunOptions& options_;
  RunObserver* observer_;
  RunFolder folder_;
  std::vector<Slot> slots_;
  int threads_ = 1;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::exception_ptr error_;
};

}  // namespace

RunReport RunStudy(const Study& study, const RunOptions& options,
                   RunObserver* observer) {
  return Runner(study, options, observer).Run();
}

}  // namespace walkopt
