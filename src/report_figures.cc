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
// plot, so the eye finds the contact at once. A phase of no length (contact
// at T) is neither shaded nor in the legend.
void AddSupportPhases(const CaseReportData& data, SvgPlot* plot) {
  const double T = data.period;
  plot->x_axis().min = 0.0;
  plot->x_axis().max = T;
  if (std::isfinite(data.tc) && data.tc >= 0.0 && data.tc <= T) {
    plot->AddInterval({0.0, data.tc, kSingleSupportColour, "single support"});
    plot->AddInterval({data.tc, T, kDoubleSupportColour, "double support"});
    plot->AddMarker({data.tc,
                     "t_{c} = " + FormatPrintf("%.3f", data.tc) + " s (" +
                         FormatPrintf("%.1f", data.tc_percent) + " % T)",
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

// The rank of link i among the links of its side (or the others: a trunk
// and an arm get different dashes).
int SideRank(const std::vector<std::string>& sides, size_t i) {
  return static_cast<int>(
      std::count(sides.begin(), sides.begin() + i, sides[i]));
}

// Whether link `a` is on the path from P0 to link `b`.
bool IsAncestor(const std::vector<ReportLink>& links, int a, int b) {
  for (int k = links[b].parent; k >= 0; k = links[k].parent) {
    if (k == a) return true;
  }
  return false;
}

// "right_shank (P_{0})": the column's link and the point its joint sits at.
std::string JointLabel(const std::vector<ReportLink>& links, size_t i) {
  return links[i].name + " (" +
         PointName(ProximalPoint(links, static_cast<int>(i))) + ")";
}

const LinkGroup* GroupWithRole(const std::vector<LinkGroup>& groups,
                               const std::string& role) {
  for (const LinkGroup& g : groups) {
    if (g.role == role) return &g;
  }
  return nullptr;
}

// "right" for the stance foot of the seed biped; the role itself for a
// model whose links name no side.
std::string FootSide(const CaseReportData& data, const std::string& role) {
  const std::vector<LinkGroup> groups = LinkGroups(data);
  const LinkGroup* g = GroupWithRole(groups, role);
  return g != nullptr && !g->side.empty() ? g->side : role;
}

// "stance (right)", or "stance" when the side is not known.
std::string FootWithSide(const CaseReportData& data, const std::string& role) {
  const std::string side = FootSide(data, role);
  return side == role ? role : role + " (" + side + ")";
}

// The label of each solve's vertical line: its stage, what makes it
// differ from the solve before (grid, penalty, restart), and a stage's
// (a, b) at its first solve.
std::string SolveLabel(const std::vector<ReportStage>& stages,
                       const std::vector<SolveRole>& roles, size_t i,
                       bool several_grids) {
  const ReportStage& stage = stages[i];
  std::string label = "stage " + std::to_string(roles[i].stage);
  if (several_grids) label += ", N = " + std::to_string(stage.num_nodes);
  if (roles[i].raised_penalty) {
    label +=
        ", \u03c0 = " + FormatPrintf("%.3g", stage.complementarity_penalty);
  }
  if (stage.restart > 0) label += ", restart " + std::to_string(stage.restart);
  if (roles[i].first_of_stage) {
    label += ": a = " + FormatPrintf("%.3g", stage.contact_sharpness) +
             ", b = " + FormatPrintf("%.3g", stage.sliding_sharpness);
  }
  return label;
}

void AddJointSeries(const CaseReportData& data, const std::string& prefix,
                    double factor, SvgPlot* plot) {
  const std::vector<double> t = data.trajectory.Column("t");
  const std::vector<std::string> sides = LinkSides(data.links);
  for (size_t i = 0; i < data.links.size(); ++i) {
    const std::string& name = data.links[i].name;
    PlotSeries s{JointLabel(data.links, i),
                 SideColour(sides[i]),
                 t,
                 Scaled(data.trajectory.Column(prefix + name), factor),
                 2.0,
                 SideDash(SideRank(sides, i))};
    plot->AddSeries(s);
  }
}

}  // namespace

std::vector<std::string> LinkSides(const std::vector<ReportLink>& links) {
  std::vector<std::string> sides(links.size());
  for (size_t i = 0; i < links.size(); ++i) {
    const std::string& name = links[i].name;
    const int mirror = links[i].mirror;
    if (name.rfind("right", 0) == 0) {
      sides[i] = "right";
    } else if (name.rfind("left", 0) == 0) {
      sides[i] = "left";
    } else if (mirror >= 0 && IsAncestor(links, static_cast<int>(i), mirror)) {
      sides[i] = "stance";
    } else if (mirror >= 0 && IsAncestor(links, mirror, static_cast<int>(i))) {
      sides[i] = "swing";
    }
  }
  return sides;
}

std::vector<LinkGroup> LinkGroups(const CaseReportData& data) {
  std::vector<LinkGroup> groups;
  const std::vector<std::string> sides = LinkSides(data.links);
  for (size_t i = 0; i < data.links.size(); ++i) {
    const std::string& side = sides[i];
    auto group =
        std::find_if(groups.begin(), groups.end(),
                     [&](const LinkGroup& g) { return g.side == side; });
    if (group == groups.end()) {
      groups.push_back({side, "", "", SideColour(side), {}});
      group = groups.end() - 1;
    }
    group->links.push_back(static_cast<int>(i));
  }
  for (LinkGroup& g : groups) {
    const bool root = data.links[g.links[0]].parent < 0;
    const bool tip = std::find(g.links.begin(), g.links.end(), data.tip_link) !=
                     g.links.end();
    if (root != tip) g.role = root ? "stance" : "swing";
    if (!g.side.empty()) {
      const bool named = !g.role.empty() && g.role != g.side;
      g.label = g.side + " leg" + (named ? " (" + g.role + ")" : "");
      continue;
    }
    for (int i : g.links) {
      g.label += (g.label.empty() ? "" : ", ") + data.links[i].name;
    }
  }
  return groups;
}

std::vector<SolveRole> SolveRoles(const std::vector<ReportStage>& stages) {
  std::vector<std::pair<double, double>> seen;  // (a, b) of each stage
  std::vector<SolveRole> roles;
  for (const ReportStage& stage : stages) {
    const std::pair<double, double> ab{stage.contact_sharpness,
                                       stage.sliding_sharpness};
    SolveRole role;
    auto it = std::find(seen.begin(), seen.end(), ab);
    role.first_of_stage = it == seen.end();
    if (role.first_of_stage) it = seen.insert(seen.end(), ab);
    role.stage = static_cast<int>(it - seen.begin()) + 1;
    role.raised_penalty =
        stage.complementarity_penalty > stages.front().complementarity_penalty;
    roles.push_back(role);
  }
  return roles;
}

std::string FigureTitle(const CaseReportData& data, const std::string& title) {
  return data.converged ? title : title + " (not converged)";
}

// A plot over the step's time with its support phases shaded.
SvgPlot TimePlot(const CaseReportData& data, const std::string& id,
                 const std::string& title, const std::string& y_label,
                 int height = kHeight) {
  SvgPlot plot(kWidth, height);
  plot.set_id(id);
  plot.set_title(FigureTitle(data, title));
  plot.x_axis().label = "t (s)";
  plot.y_axis().label = y_label;
  AddSupportPhases(data, &plot);
  return plot;
}

// Dots at the nodes, without a line.
PlotSeries NodeDots(std::string label, std::string colour,
                    std::vector<double> t, std::vector<double> y) {
  PlotSeries dots{std::move(label), std::move(colour), std::move(t),
                  std::move(y), 1.5};
  dots.line = false;
  dots.markers = true;
  return dots;
}

std::string GroundReactionFigure(const CaseReportData& data,
                                 const std::string& id) {
  SvgPlot plot =
      TimePlot(data, id, "Ground reaction forces", "force (N)", kHeight + 20);
  const CsvTable& f = data.trajectory;
  const std::vector<double> t = f.Column("t");
  const std::string stance = FootSide(data, "stance");
  const std::string swing = FootSide(data, "swing");
  plot.AddSeries({stance + " normal \u03c4_{2F}", kRightColour, t,
                  f.Column("tau_y0"), 2.2});
  plot.AddSeries({stance + " tangential \u03c4_{1F}", kRightColour, t,
                  f.Column("tau_x0"), 2.0, "7 4"});
  plot.AddSeries({swing + " normal \u03bb_{y}", kLeftColour, t,
                  f.Column("lambda_y"), 2.2});
  plot.AddSeries({swing + " tangential \u03bb_{x}", kLeftColour, t,
                  f.Column("lambda_x"), 2.0, "7 4"});
  // lambda is a decision variable at nodes 1 .. N-1 (lambda(0) = 0 is
  // fixed): show where it is defined.
  auto but_node_zero = [](std::vector<double> v) {
    if (!v.empty()) v.erase(v.begin());
    return v;
  };
  const std::vector<double> tn = but_node_zero(data.nodes.Column("t"));
  for (const char* column : {"lambda_y", "lambda_x"}) {
    const bool first = std::string(column) == "lambda_y";
    plot.AddSeries(NodeDots(first ? "\u03bb at the nodes" : "", kLeftColour, tn,
                            but_node_zero(data.nodes.Column(column))));
  }
  plot.AddSeries({"", "#888888", {0.0, data.period}, {0.0, 0.0}, 1.0});
  return plot.Render();
}

std::string JointAngleFigure(const CaseReportData& data,
                             const std::string& id) {
  SvgPlot plot = TimePlot(
      data, id, "Joint angles (relative, at the joint P_{k})", "angle (deg)");
  AddJointSeries(data, "q_", 180.0 / kPi, &plot);
  return plot.Render();
}

std::string JointTorqueFigure(const CaseReportData& data,
                              const std::string& id) {
  SvgPlot plot =
      TimePlot(data, id, "Joint torques (inverse dynamics)", "torque (N m)");
  AddJointSeries(data, "tau_", 1.0, &plot);
  plot.AddSeries({"", "#888888", {0.0, data.period}, {0.0, 0.0}, 1.0});
  return plot.Render();
}

std::string ClearanceFigure(const CaseReportData& data, const std::string& id) {
  SvgPlot plot = TimePlot(data, id, "Swing-foot height and ground clearance",
                          "height (mm)");
  const std::vector<double> t = data.trajectory.Column("t");
  plot.AddSeries({"swing foot y_{" + std::to_string(data.tip_link + 1) + "}(t)",
                  kLeftColour, t, Scaled(data.trajectory.Column("foot_y"), 1e3),
                  2.2});
  plot.AddSeries({"clearance \u03b5(t) (lower bound)", "#444444", t,
                  Scaled(data.trajectory.Column("clearance"), 1e3), 1.8,
                  "6 3"});
  plot.AddSeries(NodeDots("at the nodes", kLeftColour, data.nodes.Column("t"),
                          Scaled(data.nodes.Column("foot_y"), 1e3)));
  return plot.Render();
}

std::string EnergyFigure(const CaseReportData& data, const std::string& id) {
  SvgPlot plot = TimePlot(data, id, "Kinetic energy", "energy (J)");
  const std::vector<double> t = data.trajectory.Column("t");
  const std::vector<double> energy = data.trajectory.Column("kinetic_energy");
  plot.AddSeries({"kinetic energy", "#222222", t, energy, 2.2});
  plot.AddSeries(NodeDots("at the nodes", "#222222", data.nodes.Column("t"),
                          data.nodes.Column("kinetic_energy")));
  // The next step starts from the mirrored state, whose energy is this
  // step's at 0: the gap at T is what the landing jump adds or takes.
  plot.AddSeries({"at 0, where the next step starts",
                  "#888888",
                  {0.0, data.period},
                  {energy.front(), energy.front()},
                  1.5,
                  "6 3"});
  return plot.Render();
}

namespace {

// A solve's iterations as the summary counts them (its logged rows, the
// start among them, may be fewer or one more).
int IterationsOf(const ReportStage& stage) {
  return std::max(stage.num_iterations,
                  static_cast<int>(stage.iterations.size()) - 1);
}

}  // namespace

std::string ConvergenceFigure(const CaseReportData& data,
                              const std::string& id) {
  SvgPlot plot(2 * kWidth + 20, kHeight);
  plot.set_id(id);
  plot.set_title(FigureTitle(data, "Convergence over the continuation stages"));
  plot.x_axis().label = "iteration (all stages)";
  plot.y_axis().label = "value (log scale)";
  plot.y_axis().log = true;
  std::vector<double> k, objective, primal, dual;
  bool negative_objective = false;
  // Grid sequencing solves on several grids: then each marker names its own.
  const bool several_grids = std::any_of(
      data.stages.begin(), data.stages.end(), [&](const ReportStage& stage) {
        return stage.num_nodes != data.stages[0].num_nodes;
      });
  const std::vector<SolveRole> roles = SolveRoles(data.stages);
  // A solve starts from where the one before ended: its iteration 0 is
  // the previous solve's last, so x counts iterations as the summary does.
  int total = 0;
  for (const ReportStage& stage : data.stages) total += IterationsOf(stage);
  if (total == 0 && !data.stages.empty()) {
    // Every solve ended at its start (a time limit, say): one marker, not
    // a stack of labels over one point.
    plot.set_title(FigureTitle(
        data, "Convergence over the continuation stages: no iterations"));
  }
  int offset = 0;
  for (size_t s = 0; s < data.stages.size(); ++s) {
    const ReportStage& stage = data.stages[s];
    if (total > 0 || s == 0) {
      plot.AddMarker({static_cast<double>(offset),
                      SolveLabel(data.stages, roles, s, several_grids),
                      "#666666"});
    }
    for (size_t i = 0; i < stage.iterations.size(); ++i) {
      const ReportIteration& it = stage.iterations[i];
      k.push_back(static_cast<double>(offset + i));
      negative_objective = negative_objective || it.objective < 0.0;
      objective.push_back(std::fabs(it.objective));
      primal.push_back(it.primal_infeasibility);
      dual.push_back(it.dual_infeasibility);
    }
    offset += IterationsOf(stage);
  }
  // Without iterations the start's dots would sit on the frame.
  plot.x_axis().min = total == 0 ? -0.5 : 0.0;
  // At least 10: ticks on whole iterations, also for a solve of a few.
  plot.x_axis().max = std::max(10, offset);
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

namespace {

// The figures drawn from trajectory.csv and nodes.csv.
void AddMotionFigures(const CaseReportData& data, int num_snapshots,
                      double animation_seconds,
                      std::vector<ReportFigure>* out) {
  const std::string p = data.id + "-";
  std::vector<ReportFigure>& figures = *out;
  figures.push_back({"snapshots",
                     "The step at evenly spaced times with the swing-foot path "
                     "(Figure 3, top, of the seed).",
                     SnapshotFigure(data, p + "snapshots", num_snapshots)});
  figures.push_back(
      {"animation", "The step, looping.",
       AnimationFigure(data, p + "animation", animation_seconds)});
  figures.push_back(
      {"grf",
       "Ground reaction forces of the " + FootWithSide(data, "stance") +
           " foot, from inverse dynamics, and of the " +
           FootWithSide(data, "swing") +
           " foot, a decision variable at each node (Figure 3, bottom, of "
           "the seed).",
       GroundReactionFigure(data, p + "grf")});
  const std::string tip = data.links[data.tip_link].name;
  figures.push_back(
      {"joint_angles",
       "Relative joint angles q_{i}, each at its link's proximal joint "
       "P_{k}: P_{0} is the stance ankle, " +
           PointName(data.tip_link + 1) + " the swing foot (the end of " + tip +
           ").",
       JointAngleFigure(data, p + "joint_angles")});
  figures.push_back({"joint_torques",
                     "Joint torques \u03c4_{i} (the stance ankle's equals the "
                     "ground reaction torque \u03c4_{3F}).",
                     JointTorqueFigure(data, p + "joint_torques")});
  figures.push_back({"clearance",
                     "Swing-foot height against the clearance profile it "
                     "must stay above.",
                     ClearanceFigure(data, p + "clearance")});
  // Results written before the column existed have no energy to draw.
  if (data.trajectory.Find("kinetic_energy") >= 0 &&
      data.nodes.Find("kinetic_energy") >= 0) {
    figures.push_back(
        {"energy",
         "Kinetic energy over the step. The next step starts from the "
         "mirrored state, with the energy at t = 0 (dashed): at T the gap is "
         "what the jump into it adds or takes away, which no impact map "
         "charges; none when the swing foot lands at rest "
         "(task.soft_landing).",
         EnergyFigure(data, p + "energy")});
  }
}

}  // namespace

std::vector<ReportFigure> CaseFigures(const CaseReportData& data,
                                      int num_snapshots,
                                      double animation_seconds) {
  const std::string p = data.id + "-";
  std::vector<ReportFigure> figures;
  if (data.drawable) {
    AddMotionFigures(data, num_snapshots, animation_seconds, &figures);
  }
  figures.push_back({"convergence",
                     "Solver history; each vertical line starts a solve: a "
                     "continuation stage with sharper contact (a) and "
                     "friction (b) terms, a restart of one, a solve at a "
                     "raised complementarity penalty \u03c0, or one on a "
                     "finer grid of N nodes.",
                     ConvergenceFigure(data, p + "convergence")});
  return figures;
}

}  // namespace walkopt
