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
  std::string caption;  // one sentence for the report, rich text (svg_plot.h)
  std::string svg;
};

// The side of each link: "right" and "left" from the presets' names
// ("right_*", "left_*"); else, for a link with a mirror, "stance" for the
// one of the pair nearer P0 (an ancestor of its mirror) and "swing" for the
// other; "" for the rest (a trunk).
std::vector<std::string> LinkSides(const std::vector<ReportLink>& links);

// A part of the model as every figure colours and names it: the links of
// one side (LinkSides), or the other links (a trunk). The side holding the
// root link is the stance leg, the side holding the tip link the swing leg.
struct LinkGroup {
  // "right", "left", "stance", "swing" (LinkSides), or "" for the others
  std::string side;
  std::string role;   // "stance", "swing" or ""
  std::string label;  // "right leg (stance)", "left leg (swing)", "trunk"
  const char* colour = nullptr;
  std::vector<int> links;  // indices, in model order
};
std::vector<LinkGroup> LinkGroups(const CaseReportData& data);

// How the solves of solution.json's `stages` relate: the continuation
// stage each belongs to (1-based, in order of first appearance of its
// (a, b); a restart, a solve at a raised complementarity penalty and one on
// a finer grid repeat a stage).
struct SolveRole {
  int stage = 1;
  bool first_of_stage = true;
  bool raised_penalty = false;  // pi above the first solve's
};
std::vector<SolveRole> SolveRoles(const std::vector<ReportStage>& stages);

// A figure's title, marked " (not converged)" for a case that failed, so
// that no figure of it, in the page or in its file, passes for a result.
std::string FigureTitle(const CaseReportData& data, const std::string& title);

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
// Kinetic energy, with the level the next step starts from.
std::string EnergyFigure(const CaseReportData& data, const std::string& id);
// Objective, primal and dual infeasibility per iteration across the
// solves, log scale; a solve's iteration 0 sits at the last iteration of
// the solve before, so the x axis ends at the case's iteration count.
std::string ConvergenceFigure(const CaseReportData& data,
                              const std::string& id);

// Every figure of a case, in report order: snapshots, animation, forces,
// angles, torques, clearance, energy (when the CSVs have the column),
// convergence; only the convergence, from solution.json, when the CSVs
// could not be read (!data.drawable). Ids are "<case>-<name>".
std::vector<ReportFigure> CaseFigures(const CaseReportData& data,
                                      int num_snapshots,
                                      double animation_seconds);

}  // namespace walkopt

#endif  // WALKOPT_REPORT_FIGURES_H_
