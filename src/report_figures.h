// The time plots of one case, each a complete SVG element, drawn from a
// case's written files (report_data.h) only.
//
//   std::vector<ReportFigure> figures = CaseFigures(data, options);
//   for (const ReportFigure& f : figures) write f.svg to figures/<f.name>.svg
//
// Single support (before the predicted contact time t_c) and double support
// (after it) are shaded in every time plot; t_c is marked. A case without
// predicted contact (t_c NaN) is all single support.
#ifndef WALKOPT_REPORT_FIGURES_H_
#define WALKOPT_REPORT_FIGURES_H_

#include <string>
#include <vector>

#include "report_data.h"

namespace walkopt {

struct ReportFigure {
  std::string name;     // file stem: figures/<name>.svg
  std::string caption;  // one sentence for the report
  std::string svg;
};

// Ground reaction forces of both feet (the seed's Figure 3, bottom).
std::string GroundReactionFigure(const CaseReportData& data,
                                 const std::string& id);
// Relative joint angles of the links, degrees.
std::string JointAngleFigure(const CaseReportData& data, const std::string& id);
// Joint torques from inverse dynamics, N m.
std::string JointTorqueFigure(const CaseReportData& data,
                              const std::string& id);
// Swing-foot height against the clearance profile eps(t).
std::string ClearanceFigure(const CaseReportData& data, const std::string& id);
// Objective, primal and dual infeasibility per iteration across the
// continuation stages, log scale.
std::string ConvergenceFigure(const CaseReportData& data,
                              const std::string& id);

// Every figure of a case, in report order: snapshots, animation, forces,
// angles, torques, clearance, convergence. Ids are "<case>-<name>".
std::vector<ReportFigure> CaseFigures(const CaseReportData& data,
                                      int num_snapshots,
                                      double animation_seconds);

}  // namespace walkopt

#endif  // WALKOPT_REPORT_FIGURES_H_
