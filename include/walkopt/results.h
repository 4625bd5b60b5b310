// walkopt: the results folder of a study run (docs/results.md).
//
//   <run>/study.json                 which study and shard produced the run
//   <run>/summary.csv|.md|.json      one row per case, in study order
//   <run>/cases/<id>/config.yaml     the case's resolved config (rerunnable)
//   <run>/cases/<id>/trajectory.csv  the fine uniform grid
//   <run>/cases/<id>/nodes.csv       the optimization nodes
//   <run>/cases/<id>/solver.log      the per-iteration log of every stage
//   <run>/cases/<id>/solution.json   every result figure; written last, so
//                                    its presence marks a finished case
//
// Every file is written atomically (a hidden temporary in the same folder,
// fsync, rename): a run killed at any moment leaves complete files only, plus
// at worst hidden ".<name>.tmp.*" files that the next run removes.
//
//   walkopt::RunFolder folder("results/table1");
//   folder.WriteCase(study, /*case_index=*/0, result, log_text,
//                    /*warm_started_from=*/-1);
//   walkopt::StoredCase stored;
//   std::string error;
//   if (folder.ReadCase("A", &stored, &error)) { ... stored.row.sl ... }
//
// Numbers are written with the fewest digits that read back to the same
// double, so a summary rebuilt from solution.json files (resume, merge) is
// byte-identical to the one written from the results in memory. NaN and Inf
// are "nan"/"inf" in CSV files and null in JSON.
//
// Pitfall: the summaries hold no time stamps or thread counts, only
// solve_seconds varies between identical runs.
#ifndef WALKOPT_RESULTS_H_
#define WALKOPT_RESULTS_H_

#include <stdexcept>
#include <string>
#include <vector>

#include "walkopt/nlp_solver.h"
#include "walkopt/study.h"
#include "walkopt/walking_step.h"

namespace walkopt {

// A file could not be written or read; what() names the path and the
// system's reason. The CLI exits with code 3 on it.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `contents` to `path` through a temporary file and a rename.
// Throws IoError.
void WriteFileAtomically(const std::string& path, const std::string& contents);
// mkdir -p. Throws IoError.
void MakeDirectories(const std::string& path);
// Removes those of the files `names` in `folder` that exist; a folder in a
// file's place fails before any file is gone. Throws IoError.
void RemoveFiles(const std::string& folder,
                 const std::vector<std::string>& names);
// The whole file. Throws IoError.
std::string ReadWholeFile(const std::string& path);

// One row of summary.csv, SI units (docs/results.md).
struct SummaryRow {
  std::string case_id;
  double period = 0.0;      // s
  double sl_guess = 0.0;    // m
  double sl_lower = 0.0;    // m
  double sl = 0.0;          // m
  double speed = 0.0;       // m/s
  double tc = 0.0;          // s (NaN: no contact)
  double tc_percent = 0.0;  // % of T
  double f0 = 0.0;
  double cot = 0.0;
  std::string status;  // TerminationTypeToString
  int iterations = 0;  // over every continuation stage
  double solve_seconds = 0.0;
  double max_violation = 0.0;
  bool success = false;  // IsSuccess(status)
  std::vector<SweptValue> swept;
};

// The exact columns of summary.csv.
const std::vector<std::string>& SummaryColumns();
SummaryRow MakeSummaryRow(const StudyCase& study_case,
                          const WalkingStepResult& result);
std::string SummaryCsv(const std::vector<SummaryRow>& rows);
std::string SummaryMarkdown(const std::string& study_name,
                            const std::vector<SummaryRow>& rows);
std::string SummaryJson(const std::string& study_name,
                        const std::vector<SummaryRow>& rows);

// Column names of trajectory.csv and nodes.csv for a model: t, q_x0, q_y0,
// q_rot0, q_<link>..., qd_*, qdd_*, tau_*, lambda_x, lambda_y, foot_x,
// foot_y, foot_xd, foot_yd, clearance, com_x, com_y, kinetic_energy.
std::vector<std::string> TrajectoryColumns(const PlanarModel& model);
std::string TrajectoryCsv(const PlanarModel& model,
                          const std::vector<TrajectorySample>& samples);

// A fingerprint of everything that determines a case's result: its resolved
// config and the case it is warm-started from. Stored in solution.json;
// --resume reuses a finished case only when it matches.
std::string CaseFingerprint(const Study& study, int case_index);
// Of the whole study (every case's fingerprint), stored in study.json; merge
// only combines runs of the same study.
std::string StudyFingerprint(const Study& study);

// solution.json: every field of WalkingStepResult but the sample arrays
// (those are the CSV files), the summary row, the resolved config, the
// fingerprint and the case whose solution the solve started from
// (`warm_started_from`, an index into study.cases, or -1 for the automatic
// guess). That is the nearest converged case up the warm-start chain, not
// always StudyCase::warm_start_source.
std::string SolutionJson(const Study& study, int case_index,
                         const WalkingStepResult& result,
                         int warm_started_from);

// What a finished case left behind.
struct StoredCase {
  SummaryRow row;
  std::string fingerprint;
  WarmStart warm_start;  // x and multipliers of the final stage
};

class RunFolder {
 public:
  explicit RunFolder(std::string root);

  const std::string& root() const { return root_; }
  std::string CaseDir(const std::string& case_id) const;
  std::string SolutionPath(const std::string& case_id) const;

  // Refuses (ConfigError) to write study `study_name` into a folder that
  // holds something else: files but no study.json (not a results folder:
  // the user's own, or /), or the study.json of another study. A missing
  // or empty folder, or one holding only cases/ (a run stopped before it
  // wrote study.json), is accepted.
  void CheckOwner(const std::string& study_name) const;
  // Creates the folder and removes temporaries a killed run left.
  void Prepare() const;
  // study.json: study name, fingerprint, every case id, this shard's ids.
  void WriteManifest(const Study& study, const Shard& shard,
                     const std::vector<int>& case_indices) const;
  // The case's files, solution.json last (SolutionJson). Throws IoError.
  void WriteCase(const Study& study, int case_index,
                 const WalkingStepResult& result, const std::string& solver_log,
                 int warm_started_from) const;
  // False (with the reason) when the case has no solution.json, lacks one
  // of the other files WriteCase writes, or holds another case's; IoError
  // when solution.json exists but cannot be read.
  bool ReadCase(const std::string& case_id, StoredCase* stored,
                std::string* error) const;
  // The study an earlier run or merge wrote here (study.json), "" when
  // there is none. Throws IoError when study.json cannot be read.
  std::string StoredStudyName() const;
  // Removes the summaries and report.html of an earlier run, so that a run
  // stopped before its end leaves none that look complete. Throws IoError.
  void RemoveSummaries() const;
  // Removes the files a run writes for the case, solution.json first, and
  // its figures; other files stay. Throws IoError.
  void RemoveCase(const std::string& case_id) const;
  // Removes what a run or merge wrote here: the files of every case
  // study.json lists (their folders too, once empty), the summaries,
  // report.html and study.json; files of the user's in cases/ stay. Throws
  // ConfigError, before removing anything, when the folder holds other
  // files beside them, IoError when it cannot be read or changed.
  void RemoveRun() const;
  // summary.csv, summary.md and summary.json.
  void WriteSummaries(const std::string& study_name,
                      const std::vector<SummaryRow>& rows) const;

 private:
  std::string root_;
};

// Merges the run folders of the shards of one study into `output_dir`, as if
// the study had run at once: case folders copied, summaries rebuilt in study
// order. Throws ConfigError (exit 2) when the folders come from different
// studies or some case is in none of them, IoError (exit 3) on a file
// failure. Returns the rows of the merged summary.
std::vector<SummaryRow> MergeRuns(const std::vector<std::string>& inputs,
                                  const std::string& output_dir);

}  // namespace walkopt

#endif  // WALKOPT_RESULTS_H_
