#include "stick_figure.h"

#include <algorithm>
#include <cmath>

#include "number_format.h"
#include "report_figures.h"
#include "report_style.h"
#include "svg_plot.h"

namespace walkopt {

int ProximalPoint(const std::vector<ReportLink>& links, int i) {
  const ReportLink& link = links[i];
  if (link.parent < 0) return 0;
  if (link.attach_to_parent_proximal) return ProximalPoint(links, link.parent);
  return link.parent + 1;
}

std::string PointName(int k) { return "P_{" + std::to_string(k) + "}"; }

namespace {

// The ground line and the swing-foot and centre-of-mass paths, shared by
// both figures.
void AddPaths(const CaseReportData& data, SvgPlot* plot) {
  const CsvTable& t = data.trajectory;
  const std::vector<double> foot_x = t.Column("foot_x");
  const std::vector<double> foot_y = t.Column("foot_y");
  double lo = 0.0, hi = 0.0;
  for (double x : foot_x) {
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  const double margin = 0.1 * std::max(0.2, hi - lo);
  plot->AddSeries({"", "#777777", {lo - margin, hi + margin}, {0.0, 0.0}, 1.5});
  PlotSeries path{"swing-foot path (" + PointName(data.tip_link + 1) + ")",
                  kLeftColour,
                  foot_x,
                  foot_y,
                  1.5,
                  "5 3"};
  plot->AddSeries(path);
  const std::vector<double> clearance = t.Column("clearance");
  bool any_clearance = false;
  for (double c : clearance) any_clearance = any_clearance || c > 0.0;
  if (any_clearance) {
    // Long dashes: the centre of mass's dots are as thin and as grey.
    plot->AddSeries({"clearance \u03b5(t) under the foot", "#999999", foot_x,
                     clearance, 1.2, "6 3"});
  }
  if (t.Find("com_x") >= 0 && t.Find("com_y") >= 0) {
    plot->AddSeries({"centre of mass", kNeutralColour, t.Column("com_x"),
                     t.Column("com_y"), 1.2, "1 3"});
  }
}

// Each part of the model (LinkGroups) named once in a legend: at its
// first link.
std::vector<std::string> LegendLabels(const CaseReportData& data) {
  std::vector<std::string> labels(data.links.size());
  for (const LinkGroup& g : LinkGroups(data)) labels[g.links[0]] = g.label;
  return labels;
}

}  // namespace

StickPose PoseFromCoordinates(const std::vector<ReportLink>& links,
                              const std::vector<double>& q) {
  StickPose pose;
  const size_t n = links.size();
  if (q.size() < 3 + n) return pose;
  pose.x.assign(n + 1, 0.0);
  pose.y.assign(n + 1, 0.0);
  pose.x[0] = q[0];
  pose.y[0] = q[1];
  std::vector<double> phi(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const ReportLink& link = links[i];
    phi[i] = (link.parent < 0 ? q[2] : phi[link.parent]) + q[3 + i];
    const int start = ProximalPoint(links, static_cast<int>(i));
    pose.x[i + 1] = pose.x[start] + link.length * std::cos(phi[i]);
    pose.y[i + 1] = pose.y[start] + link.length * std::sin(phi[i]);
  }
  return pose;
}

std::vector<double> CoordinatesAt(const CaseReportData& data,
                                  const CsvTable& table, size_t row) {
  std::vector<std::string> names = {"x0", "y0", "rot0"};
  for (const ReportLink& link : data.links) names.push_back(link.name);
  std::vector<double> q;
  for (const std::string& name : names) {
    const int column = table.Find("q_" + name);
    q.push_back(column >= 0 && row < table.rows.size() ? table.rows[row][column]
                                                       : std::nan(""));
  }
  return q;
}

double TipMismatch(const CaseReportData& data) {
  const CsvTable& t = data.trajectory;
  const int fx = t.Find("foot_x"), fy = t.Find("foot_y");
  if (fx < 0 || fy < 0 || data.tip_link < 0) return 0.0;
  double worst = 0.0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const StickPose pose =
        PoseFromCoordinates(data.links, CoordinatesAt(data, t, r));
    if (pose.x.empty()) continue;
    const double d = std::hypot(pose.x[data.tip_link + 1] - t.rows[r][fx],
                                pose.y[data.tip_link + 1] - t.rows[r][fy]);
    if (std::isfinite(d)) worst = std::max(worst, d);
  }
  return worst;
}

std::string SnapshotFigure(const CaseReportData& data, const std::string& id,
                           int num_snapshots) {
  const CsvTable& t = data.trajectory;
  const size_t n = t.rows.size();
  const int count = std::max(2, num_snapshots);
  SvgPlot plot(580, 420);
  plot.set_id(id);
  plot.set_title(FigureTitle(
      data, "Step motion: " + std::to_string(count) + " snapshots, every " +
                FormatPrintf("%.3g", data.period / (count - 1)) +
                " s (light \u2192 dark)"));
  plot.set_equal_aspect(true);
  plot.x_axis().label = "x (m)";
  plot.y_axis().label = "y (m)";
  AddPaths(data, &plot);
  const int tc_column = t.Find("t");
  const std::vector<std::string> legend = LegendLabels(data);
  const std::vector<std::string> sides = LinkSides(data.links);
  for (int k = 0; k < count; ++k) {
    // Evenly spaced in time: the nearest sample of the uniform fine grid.
    const size_t row = static_cast<size_t>(
        std::lround(static_cast<double>(k) * (n - 1) / (count - 1)));
    const StickPose pose =
        PoseFromCoordinates(data.links, CoordinatesAt(data, t, row));
    if (pose.x.empty()) continue;
    const double opacity = 0.25 + 0.75 * k / (count - 1);
    const bool last = k == count - 1;
    for (size_t i = 0; i < data.links.size(); ++i) {
      const int start = ProximalPoint(data.links, static_cast<int>(i));
      // The final, opaque snapshot carries the legend of each part.
      PlotSeries link{last ? legend[i] : "",
                      SideColour(sides[i]),
                      {pose.x[start], pose.x[i + 1]},
                      {pose.y[start], pose.y[i + 1]},
                      3.0};
      link.opacity = opacity;
      link.markers = true;
      plot.AddSeries(link);
    }
  }
  if (std::isfinite(data.tc) && tc_column >= 0) {
    // The swing foot at the predicted contact.
    size_t best = 0;
    for (size_t r = 0; r < n; ++r) {
      if (std::fabs(t.rows[r][tc_column] - data.tc) <
          std::fabs(t.rows[best][tc_column] - data.tc)) {
        best = r;
      }
    }
    PlotSeries touch{"swing foot at t_{c}",
                     kContactColour,
                     {t.rows[best][t.Find("foot_x")]},
                     {t.rows[best][t.Find("foot_y")]},
                     3.5};
    touch.line = false;
    touch.markers = true;
    plot.AddSeries(touch);
  }
  return plot.Render();
}

std::string AnimationFigure(const CaseReportData& data, const std::string& id,
                            double seconds) {
  const CsvTable& t = data.trajectory;
  SvgPlot plot(580, 420);
  plot.set_id(id);
  plot.set_css_class("animation");
  plot.set_title(
      FigureTitle(data, "Animation: one step, looping, " +
                            FormatPrintf("%.3g", seconds / data.period) +
                            "\u00d7 slower than real time"));
  plot.set_equal_aspect(true);
  plot.x_axis().label = "x (m)";
  plot.y_axis().label = "y (m)";
  AddPaths(data, &plot);
  std::vector<PlotAnimation> links(data.links.size());
  const std::vector<std::string> legend = LegendLabels(data);
  const std::vector<std::string> sides = LinkSides(data.links);
  for (size_t i = 0; i < data.links.size(); ++i) {
    links[i].colour = SideColour(sides[i]);
    links[i].seconds = seconds;
    links[i].label = legend[i];
  }
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const StickPose pose =
        PoseFromCoordinates(data.links, CoordinatesAt(data, t, r));
    if (pose.x.empty()) continue;
    for (size_t i = 0; i < data.links.size(); ++i) {
      const int start = ProximalPoint(data.links, static_cast<int>(i));
      links[i].frames_x.push_back({pose.x[start], pose.x[i + 1]});
      links[i].frames_y.push_back({pose.y[start], pose.y[i + 1]});
    }
  }
  for (PlotAnimation& link : links) plot.AddAnimation(std::move(link));
  // A time bar below the ground: 0 to T, its cursor moving with the step.
  const std::vector<double> foot_x = t.Column("foot_x");
  double lo = 0.0, hi = 0.0;
  for (double x : foot_x) {
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  const double bar_y = -0.06;
  plot.AddSeries({"", "#dddddd", {lo, hi}, {bar_y, bar_y}, 6.0});
  PlotAnimation cursor;
  cursor.colour = "#333333";
  cursor.width = 6.0;
  cursor.seconds = seconds;
  const std::vector<double> time = t.Column("t");
  for (double value : time) {
    const double s = std::clamp(value / data.period, 0.0, 1.0);
    cursor.frames_x.push_back({lo, lo + (hi - lo) * s});
    cursor.frames_y.push_back({bar_y, bar_y});
  }
  plot.AddAnimation(cursor);
  // Labels beside the bar's ends, t_c's below it: they never collide.
  const double gap = 0.04 * std::max(0.2, hi - lo);
  plot.AddText({lo - gap, bar_y - 0.01, "t = 0", "end"});
  plot.AddText({hi + gap, bar_y - 0.01,
                "T = " + FormatPrintf("%.3g", data.period) + " s", "start"});
  if (std::isfinite(data.tc)) {
    const double x = lo + (hi - lo) * data.tc / data.period;
    // The tick ends above the label's cap height at the five-link biped's
    // scale (its trunk makes the figure's metres the shortest).
    plot.AddSeries(
        {"", kContactColour, {x, x}, {bar_y - 0.015, bar_y + 0.02}, 2.0});
    plot.AddText({x, bar_y - 0.05, "t_{c}", "middle", kContactColour});
  }
  return plot.Render();
}

}  // namespace walkopt
