#include "report_figures.h"

#include <algorithm>
#include <cmath>

#include "number_format.h"
#include "report_style.h"
#include "stick_figure.h"
#include "svg_plot.h"

namespace walkopt {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kWidth = 580;
constexpr int kHeight = 360;

// Shading of the support phases and the t_c marker: the same in every time
// plot, so the eye finds the contact at once.
void AddSupportPhases(const CaseReportData& data, SvgPlot* plot) {
  const double T = data.period;
  plot->x_axis().min = 0.0;
  plot->x_axis().max = T;
  if (std::isfinite(data.tc) && data.tc >= 0.0 && data.tc <= T) {
    plot->AddInterval({0.0, data.tc, kSingleSupportColour, "single support"});
    plot->AddInterval({data.tc, T, kDoubleSupportColour, "double support"});
    plot->AddMarker({data.tc,
                     "t_c = " + FormatPrintf("%.3g", data.tc) + " s (" +
                         FormatPrintf("%.3g", data.tc_percent) + " % T)",
                     kContactColour});
  } else {
    plot->AddInterval({0.0, T, kSingleSupportColour,
                       "single support (no contact predicted)"});
  }
}

std::vector<double> Scaled(std::vector<double> values, double factor) {
  for (double& v : values) v *= factor;
  return values;
}

// Dash patterns telling apart the links of one side: solid, dashed, dotted.
const char* SideDash(int rank) {
  static const char* const kDashes[] = {"", "7 4", "2 3", "10 3 2 3"};
  return kDashes[rank % 4];
}

// The rank of link i among the links of its side (by name prefix).
int SideRank(const std::vector<ReportLink>& links, size_t i) {
  const std::string side = links[i].name.substr(0, links[i].name.find('_'));
  int rank = 0;
  for (size_t j = 0; j < i; ++j) {
    if (links[j].name.substr(0, links[j].name.find('_')) == side) ++rank;
  }
  return rank;
}

// "right_shank (P0)": the column's link and the point its joint sits at.
std::string JointLabel(const std::vector<ReportLink>& links, size_t i) {
  int point = 0;
  for (int k = static_cast<int>(i); k >= 0;) {
    const ReportLink& link = links[k];
    if (link.parent < 0) {
      point = 0;
      break;
    }
    if (!link.attach_to_parent_proximal) {
      point = link.parent + 1;
      break;
    }
    k = link.parent;
  }
  return links[i].name + " (P" + std::to_string(point) + ")";
}

void AddJointSeries(const CaseReportData& data, const std::string& prefix,
                    double factor, SvgPlot* plot) {
  const std::vector<double> t = data.trajectory.Column("t");
  for (size_t i = 0; i < data.links.size(); ++i) {
    const std::string& name = data.links[i].name;
    PlotSeries s{JointLabel(data.links, i),
                 LinkColour(name),
                 t,
                 Scaled(data.trajectory.Column(prefix + name), factor),
                 2.0,
                 SideDash(SideRank(data.links, i))};
    plot->AddSeries(s);
  }
}

}  // namespace

std::string GroundReactionFigure(const CaseReportData& data,
                                 const std::string& id) {
  SvgPlot plot(kWidth, kHeight + 20);
  plot.set_id(id);
  plot.set_title("Ground reaction forces");
  plot.x_axis().label = "t (s)";
  plot.y_axis().label = "force (N)";
  AddSupportPhases(data, &plot);
  const CsvTable& f = data.trajectory;
  const std::vector<double> t = f.Column("t");
  plot.AddSeries(
      {"right normal \u03c4\u2082F", kRightColour, t, f.Column("tau_y0"), 2.2});
  plot.AddSeries({"right tangential \u03c4\u2081F", kRightColour, t,
                  f.Column("tau_x0"), 2.0, "7 4"});
  plot.AddSeries(
      {"left normal \u03bb_y", kLeftColour, t, f.Column("lambda_y"), 2.2});
  plot.AddSeries({"left tangential \u03bb_x", kLeftColour, t,
                  f.Column("lambda_x"), 2.0, "7 4"});
  // lambda is a decision variable at the nodes: show where it is defined.
  const std::vector<double> tn = data.nodes.Column("t");
  for (const char* column : {"lambda_y", "lambda_x"}) {
    PlotSeries nodes{"", kLeftColour, tn, data.nodes.Column(column), 1.5};
    nodes.line = false;
    nodes.markers = true;
    plot.AddSeries(nodes);
  }
  PlotSeries legend{"\u03bb at the nodes", kLeftColour, {}, {}, 1.5};
  legend.line = false;
  legend.markers = true;
  plot.AddSeries(legend);
  plot.AddSeries({"", "#888888", {0.0, data.period}, {0.0, 0.0}, 1.0});
  return plot.Render();
}

std::string JointAngleFigure(const CaseReportData& data,
                             const std::string& id) {
  SvgPlot plot(kWidth, kHeight);
  plot.set_id(id);
  plot.set_title("Joint angles (relative, at the joint P_k)");
  plot.x_axis().label = "t (s)";
  plot.y_axis().label = "angle (deg)";
  AddSupportPhases(data, &plot);
  AddJointSeries(data, "q_", 180.0 / kPi, &plot);
  return plot.Render();
}

std::string JointTorqueFigure(const CaseReportData& data,
                              const std::string& id) {
  SvgPlot plot(kWidth, kHeight);
  plot.set_id(id);
  plot.set_title("Joint torques (inverse dynamics)");
  plot.x_axis().label = "t (s)";
  plot.y_axis().label = "torque (N m)";
  AddSupportPhases(data, &plot);
  AddJointSeries(data, "tau_", 1.0, &plot);
  plot.AddSeries({"", "#888888", {0.0, data.period}, {0.0, 0.0}, 1.0});
  return plot.Render();
}

std::string ClearanceFigure(const CaseReportData& data, const std::string& id) {
  SvgPlot plot(kWidth, kHeight);
  plot.set_id(id);
  plot.set_title("Swing-foot height and ground clearance");
  plot.x_axis().label = "t (s)";
  plot.y_axis().label = "height (mm)";
  AddSupportPhases(data, &plot);
  const std::vector<double> t = data.trajectory.Column("t");
  plot.AddSeries({"swing foot y\u2084(t)", kLeftColour, t,
                  Scaled(data.trajectory.Column("foot_y"), 1e3), 2.2});
  plot.AddSeries({"clearance \u03b5(t) (lower bound)", "#444444", t,
                  Scaled(data.trajectory.Column("clearance"), 1e3), 1.8,
                  "6 3"});
  PlotSeries nodes{"at the nodes", kLeftColour, data.nodes.Column("t"),
                   Scaled(data.nodes.Column("foot_y"), 1e3), 1.5};
  nodes.line = false;
  nodes.markers = true;
  plot.AddSeries(nodes);
  return plot.Render();
}

std::string ConvergenceFigure(const CaseReportData& data,
                              const std::string& id) {
  SvgPlot plot(2 * kWidth + 20, kHeight);
  plot.set_id(id);
  plot.set_title("Convergence over the continuation stages");
  plot.x_axis().label = "iteration (all stages)";
  plot.y_axis().label = "value (log scale)";
  plot.y_axis().log = true;
  std::vector<double> k, objective, primal, dual;
  bool negative_objective = false;
  int index = 0;
  // Grid sequencing solves on several grids: then each marker names its own.
  const bool several_grids = std::any_of(
      data.stages.begin(), data.stages.end(), [&](const ReportStage& stage) {
        return stage.num_nodes != data.stages[0].num_nodes;
      });
  for (size_t s = 0; s < data.stages.size(); ++s) {
    const ReportStage& stage = data.stages[s];
    plot.AddMarker(
        {static_cast<double>(index),
         "stage " + std::to_string(s + 1) +
             ": a = " + FormatPrintf("%.3g", stage.contact_sharpness) +
             ", b = " + FormatPrintf("%.3g", stage.sliding_sharpness) +
             (several_grids ? ", N = " + std::to_string(stage.num_nodes) : ""),
         "#666666"});
    for (const ReportIteration& it : stage.iterations) {
      k.push_back(index++);
      negative_objective = negative_objective || it.objective < 0.0;
      objective.push_back(std::fabs(it.objective));
      primal.push_back(it.primal_infeasibility);
      dual.push_back(it.dual_infeasibility);
    }
    if (stage.iterations.empty()) index += stage.num_iterations;
  }
  plot.x_axis().min = 0.0;
  plot.x_axis().max = std::max(1, index - 1);
  auto add = [&](const std::string& label, const char* colour,
                 const std::vector<double>& y, const char* dash) {
    PlotSeries s{label, colour, k, y, 2.0, dash};
    s.markers = k.size() <= 150;  // dots would hide a long history
    plot.AddSeries(s);
  };
  add(negative_objective ? "|objective|" : "objective", "#222222", objective,
      "");
  add("primal infeasibility", "#2a9d8f", primal, "7 4");
  add("dual infeasibility", "#9b5de5", dual, "2 3");
  if (k.empty()) {
    plot.AddText({0.5, 3.0, "no iteration history in solution.json", "middle"});
  }
  return plot.Render();
}

std::vector<ReportFigure> CaseFigures(const CaseReportData& data,
                                      int num_snapshots,
                                      double animation_seconds) {
  const std::string p = data.id + "-";
  std::vector<ReportFigure> figures;
  figures.push_back({"snapshots",
                     "The step at evenly spaced times with the swing-foot path "
                     "(Figure 3, top, of the seed).",
                     SnapshotFigure(data, p + "snapshots", num_snapshots)});
  figures.push_back(
      {"animation", "The step, looping.",
       AnimationFigure(data, p + "animation", animation_seconds)});
  figures.push_back(
      {"grf",
       "Ground reaction forces of the stance (right) foot, from inverse "
       "dynamics, and of the swing (left) foot, a decision variable at each "
       "node (Figure 3, bottom, of the seed).",
       GroundReactionFigure(data, p + "grf")});
  figures.push_back({"joint_angles",
                     "Relative joint angles q_i; P0 ankle, P1 knee, P2 hip, "
                     "P3 knee for the seed's biped.",
                     JointAngleFigure(data, p + "joint_angles")});
  figures.push_back({"joint_torques",
                     "Joint torques tau_i (the stance ankle's equals the "
                     "ground reaction torque tau_3F).",
                     JointTorqueFigure(data, p + "joint_torques")});
  figures.push_back({"clearance",
                     "Swing-foot height against the clearance profile it "
                     "must stay above.",
                     ClearanceFigure(data, p + "clearance")});
  figures.push_back({"convergence",
                     "Solver history; each vertical line starts a "
                     "continuation stage with sharper contact (a) and "
                     "friction (b) terms.",
                     ConvergenceFigure(data, p + "convergence")});
  return figures;
}

}  // namespace walkopt
