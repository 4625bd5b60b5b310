// walkopt: runs the cases of a study (or of one shard of it) in parallel and
// writes the results folder (results.h). With WriteStudyReport (report.h)
// after it, which adds report.html and figures/, this is `walkopt run`
// without the command line:
//
//   walkopt::Study study = walkopt::LoadStudy("configs/table1.yaml", {});
//   walkopt::RunOptions options;
//   options.output_dir = study.output_dir;
//   options.threads = 2;
//   walkopt::RunReport report = walkopt::RunStudy(study, options, nullptr);
//   std::string error;
//   if (!walkopt::WriteStudyReport(options.output_dir, &error)) ...
//   return report.num_failed == 0 ? 0 : 1;
//
// One solve per thread; cases are taken in study order. A case that is
// warm-started waits for its source case (study.h), so results never depend
// on the thread count or on the order in which threads finish. With
// `resume`, a case whose solution.json is present and was computed from the
// same config and warm start is read back instead of solved again.
//
// Pitfalls: RunStudy throws std::invalid_argument for options or a study
// that are not valid (RunOptions::IsValid, Study::IsValid: a study built in
// code may not be), before it touches the folder; IoError when a
// file cannot be written (the cases finished so far stay on disk, and
// --resume picks up from there); and ConfigError when `resume` finds
// results of a different config in the folder. Observer callbacks come from
// worker threads, one at a time.
#ifndef WALKOPT_STUDY_RUNNER_H_
#define WALKOPT_STUDY_RUNNER_H_

#include <string>
#include <vector>

#include "walkopt/results.h"
#include "walkopt/study.h"
#include "walkopt/walking_step.h"

namespace walkopt {

struct RunOptions {
  std::string output_dir;  // required
  int threads = 0;         // 0: every core (std::thread::hardware_concurrency)
  Shard shard;             // 1/1: every case
  bool resume = false;
  // Print each case's solver log on stdout: live with one thread, as one
  // block when the case finishes with several (so logs never interleave).
  // A case whose config sets solver.verbose prints its log the same way.
  bool verbose = false;
  // Print no solver log, whatever the configs' solver.verbose says (the
  // logs still go to each case's solver.log).
  bool quiet = false;

  // A folder, threads >= 0 and a valid shard; else false with the reason.
  bool IsValid(std::string* error) const;
};

// Progress of a run; calls are serialized by the runner.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // `total` cases in this shard, `resumed` of them already finished.
  virtual void OnStart(int total, int resumed) {
    (void)total;
    (void)resumed;
  }
  virtual void OnCaseStarted(const std::string& case_id) { (void)case_id; }
  // After a case's files are written (or it was resumed).
  virtual void OnCaseFinished(const SummaryRow& row, bool resumed) {
    (void)row;
    (void)resumed;
  }
  // A finished case's solver log, with `verbose` and several threads.
  virtual void OnLog(const std::string& case_id, const std::string& log) {
    (void)case_id;
    (void)log;
  }
};

struct RunReport {
  std::vector<SummaryRow> rows;  // this shard's cases, in study order
  int num_solved = 0;            // solved in this run
  int num_resumed = 0;           // read back from a previous run
  int num_failed = 0;            // rows that did not converge
};

// The number of threads `threads = 0` means on this machine (>= 1).
int DefaultThreadCount();

RunReport RunStudy(const Study& study, const RunOptions& options,
                   RunObserver* observer);

// Solves one case: the only place where a study calls SolveWalkingStep.
// The per-iteration log goes to `log`, and to stdout exactly when `verbose`
// (the case's own solver.verbose is the caller's to weigh).
// `result->solve_seconds` is the wall time when the solver leaves it 0.
// A null result solves nothing.
void SolveStudyCase(const StudyCase& study_case, const WarmStart* warm_start,
                    bool verbose, std::ostream* log, WalkingStepResult* result);

}  // namespace walkopt

#endif  // WALKOPT_STUDY_RUNNER_H_
