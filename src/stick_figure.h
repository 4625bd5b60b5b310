// The biped drawn from its joint angles: the link chain recomputed from q
// and the link data of the resolved config (solution.json), because the
// results files hold only the swing ankle's position, not every joint's.
//
//   StickPose pose = PoseFromCoordinates(data.links, q);  // P0..Pn
//   std::string svg = SnapshotFigure(data, "B-snapshots", 9);
//
// Pitfall: a model whose link hangs from its parent's proximal joint (the
// five-link biped's swing thigh) is drawn right only when solution.json
// carries `attach_to_parent_proximal`; TipMismatch() detects the
// difference against the written foot_x/foot_y.
#ifndef WALKOPT_STICK_FIGURE_H_
#define WALKOPT_STICK_FIGURE_H_

#include <string>
#include <vector>

#include "report_data.h"

namespace walkopt {

// Points P0 (the stance ankle) and P(j+1) = the distal end of link j.
struct StickPose {
  std::vector<double> x, y;
};

// k of the point P_k at link i's proximal joint: 0 for a root link, the
// parent's distal end, or the parent's own proximal point.
int ProximalPoint(const std::vector<ReportLink>& links, int i);
// "P_{k}", rich text (svg_plot.h).
std::string PointName(int k);
// q has 3 + links.size() entries: x0, y0, rot0, one relative angle a link.
StickPose PoseFromCoordinates(const std::vector<ReportLink>& links,
                              const std::vector<double>& q);
// The generalized coordinates of row `row` of a trajectory table.
std::vector<double> CoordinatesAt(const CaseReportData& data,
                                  const CsvTable& table, size_t row);
// The largest distance (m) between the recomputed tip and the written
// foot_x/foot_y over the fine trajectory.
double TipMismatch(const CaseReportData& data);

// The step at `num_snapshots` evenly spaced times, overlaid and fading in
// with time, with the swing-foot and centre-of-mass paths (the seed's
// Figure 3, top).
std::string SnapshotFigure(const CaseReportData& data, const std::string& id,
                           int num_snapshots);
// The step as a looping SMIL animation lasting `seconds`, with a time bar.
std::string AnimationFigure(const CaseReportData& data, const std::string& id,
                            double seconds);

}  // namespace walkopt

#endif  // WALKOPT_STICK_FIGURE_H_
