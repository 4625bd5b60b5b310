// walkopt: the HTML report of a results folder (docs/report.md).
//
//   std::string error;
//   if (!walkopt::WriteStudyReport("results/table1", &error)) {
//     std::cerr << "walkopt: error: " << error << "\n";
//   }
//   // -> results/table1/report.html
//   //    results/table1/cases/<id>/figures/{snapshots,animation,grf,
//   //        joint_angles,joint_torques,clearance,convergence}.svg
//
// The report is drawn from the files of the folder only (study.json and each
// case's solution.json, trajectory.csv and nodes.csv), never from solver
// objects, so it can be regenerated at any time (`walkopt report DIR`). It
// is self-contained (inline SVG and CSS, a few lines of inline script for
// play/pause, no network reference) and deterministic: regenerating it from
// the same folder gives byte-identical files.
//
// Pitfalls:
//  - Unfinished or unreadable cases do not fail the report: they are listed
//    with the reason, and counted in ReportOutcome::warnings.
//  - The stick figures are recomputed from q and the link data of the
//    resolved config; when they disagree with the written swing-foot
//    position by more than 1 mm the report says so (a warning).
#ifndef WALKOPT_REPORT_H_
#define WALKOPT_REPORT_H_

#include <string>
#include <vector>

namespace walkopt {

struct ReportOptions {
  // Stick-figure snapshots per case, evenly spaced over [0, T] (both ends
  // included). The seed's Figure 3 shows about ten.
  int num_snapshots = 9;
  // Duration of one loop of the animation, s (the step itself lasts
  // 0.4-0.6 s, too fast to follow).
  double animation_seconds = 3.0;
  // Also write every figure as cases/<id>/figures/<name>.svg.
  bool write_figure_files = true;
  // Cases drawn inside report.html, in study order; the others get a row
  // in the summary and their figure files only. A case's figures take
  // 50-300 kB of the page, and a browser struggles with a page of a large
  // sweep drawn in full.
  int max_inline_cases = 24;

  bool IsValid(std::string* error) const;
};

struct ReportOutcome {
  std::string report_path;                // <run>/report.html
  int num_cases = 0;                      // listed in study.json
  int num_cases_drawn = 0;                // with figures (files, or inline)
  int num_cases_inline = 0;               // drawn inside report.html
  int num_figures = 0;                    // figures inside report.html
  std::vector<std::string> figure_files;  // written SVG files
  std::vector<std::string> warnings;      // one line each
};

// Writes <run_dir>/report.html (and the figure files). False, with a
// message naming the file, when run_dir is not a results folder or a file
// cannot be written; `outcome` may be null.
bool WriteStudyReport(const std::string& run_dir, const ReportOptions& options,
                      ReportOutcome* outcome, std::string* error);
bool WriteStudyReport(const std::string& run_dir, std::string* error);

}  // namespace walkopt

#endif  // WALKOPT_REPORT_H_
