// The report: the SVG plot writer, reading a results folder, the stick
// figure's kinematics, report.html on the fixture folder
// (tests/data/report_fixture, written by tests/data/make_report_fixture.py),
// and the page in headless Chromium.
#include "walkopt/report.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "png_reader.h"
#include "report_data.h"
#include "report_figures.h"
#include "stick_figure.h"
#include "svg_plot.h"

namespace walkopt {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos;
       at = text.find(what, at + what.size())) {
    ++n;
  }
  return n;
}

std::string FixtureDir() {
  const char* root = std::getenv("WALKOPT_SOURCE_DIR");
  return std::string(root != nullptr ? root : "..") +
         "/tests/data/report_fixture";
}

// A fresh copy of the fixture folder: tests never write into the sources.
std::string FixtureCopy(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/report_test_" + name;
  fs::remove_all(dir);
  fs::copy(FixtureDir(), dir, fs::copy_options::recursive);
  return dir;
}

void ReplaceInFile(const std::string& path, const std::string& from,
                   const std::string& to) {
  std::string text = ReadText(path);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  text.replace(at, from.size(), to);
  WriteText(path, text);
}

// The value of attribute `name` in the first occurrence after `from`; ""
// when absent.
std::string Attribute(const std::string& text, const std::string& name,
                      size_t from = 0) {
  const std::string key = " " + name + "=\"";
  const size_t at = text.find(key, from);
  if (at == std::string::npos) return "";
  const size_t start = at + key.size();
  return text.substr(start, text.find('"', start) - start);
}

// The plot box of a rendered plot, from its clip path.
std::vector<double> ClipBox(const std::string& svg) {
  const size_t clip = svg.find("<clipPath");
  if (clip == std::string::npos) return {};
  const size_t rect = svg.find("<rect", clip);
  std::vector<double> box;
  for (const char* name : {"x", "y", "width", "height"}) {
    box.push_back(std::stod(Attribute(svg, name, rect)));
  }
  return box;
}

// ---------------------------------------------------------------------------
// SvgPlot.

TEST(SvgPlotTest, LinearTicksAreRoundAndCoverTheRange) {
  const std::vector<double> ticks = LinearTicks(0.03, 0.97, 5);
  ASSERT_GE(ticks.size(), 3u);
  EXPECT_LE(ticks.front(), 0.03);
  EXPECT_GE(ticks.back(), 0.97);
  const double step = ticks[1] - ticks[0];
  EXPECT_NEAR(step, 0.2, 1e-12);
  for (double t : ticks) {
    EXPECT_NEAR(t / step, std::round(t / step), 1e-9) << t;
  }
  const std::vector<double> negative = LinearTicks(-317.0, 48.0, 6);
  EXPECT_LE(negative.front(), -317.0);
  EXPECT_GE(negative.back(), 48.0);
  EXPECT_NE(std::find(negative.begin(), negative.end(), 0.0), negative.end());
}

TEST(SvgPlotTest, TickLabelsAreShortAndExact) {
  EXPECT_EQ(TickLabel(0.1 + 0.2, 0.1), "0.3");
  EXPECT_EQ(TickLabel(-1e-17, 0.1), "0");
  EXPECT_EQ(TickLabel(250.0, 50.0), "250");
  EXPECT_EQ(TickLabel(0.05, 0.05), "0.05");
  EXPECT_EQ(TickLabel(-0.4, 0.2), "-0.4");
  EXPECT_EQ(SvgNumber(-0.001), "0.00");
}

TEST(SvgPlotTest, AxisRangesFollowDataAndFixedLimits) {
  SvgPlot plot(500, 300);
  plot.AddSeries({"a", "#000", {0.0, 0.5, 1.0}, {-3.2, 7.9, 1.0}});
  AxisLayout y = plot.LayoutY();
  EXPECT_LE(y.min, -3.2);
  EXPECT_GE(y.max, 7.9);
  EXPECT_GT(y.min, -10.0);
  EXPECT_LT(y.max, 20.0);
  EXPECT_EQ(y.min, y.ticks.front());
  EXPECT_EQ(y.max, y.ticks.back());
  plot.x_axis().min = 0.0;
  plot.x_axis().max = 0.4;
  const AxisLayout x = plot.LayoutX();
  EXPECT_EQ(x.min, 0.0);
  EXPECT_EQ(x.max, 0.4);
  for (double t : x.ticks) {
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 0.4 + 1e-12);
  }
}

TEST(SvgPlotTest, EmptyAndConstantDataGiveAValidAxis) {
  SvgPlot empty(300, 200);
  const AxisLayout x = empty.LayoutX();
  EXPECT_LT(x.min, x.max);
  SvgPlot constant(300, 200);
  constant.AddSeries({"c", "#000", {1.0, 2.0}, {5.0, 5.0}});
  const AxisLayout y = constant.LayoutY();
  EXPECT_LT(y.min, 5.0);
  EXPECT_GT(y.max, 5.0);
  EXPECT_NE(constant.Render().find("<polyline"), std::string::npos);
}

TEST(SvgPlotTest, LogScaleUsesDecadesAndSkipsNonPositiveValues) {
  SvgPlot plot(500, 300);
  plot.y_axis().log = true;
  plot.AddSeries(
      {"r", "#000", {0, 1, 2, 3, 4, 5}, {2.0, 0.3, 0.0, 4e-4, -1.0, 3e-7}});
  const AxisLayout y = plot.LayoutY();
  EXPECT_DOUBLE_EQ(y.min, 1e-7);
  EXPECT_DOUBLE_EQ(y.max, 10.0);
  for (double t : y.ticks) {
    EXPECT_NEAR(std::log10(t), std::round(std::log10(t)), 1e-12) << t;
  }
  const std::string svg = plot.Render();
  // 2, 0.3 | 0 | 4e-4 | -1 | 3e-7: one line of two points; lone points
  // are not drawn as lines.
  EXPECT_EQ(Count(svg, "<polyline"), 1);
  EXPECT_NE(svg.find("10<tspan dy=\"-5\" font-size=\"9\">-7</tspan>"),
            std::string::npos);
}

TEST(SvgPlotTest, NonFiniteValuesBreakLines) {
  SvgPlot plot(500, 300);
  PlotSeries s{
      "s", "#000", {0, 1, 2, 3, 4}, {1.0, 2.0, std::nan(""), 3.0, 4.0}};
  s.markers = true;
  plot.AddSeries(s);
  const std::string svg = plot.Render();
  EXPECT_EQ(Count(svg, "<polyline"), 2);
  EXPECT_EQ(Count(svg, "<circle"), 4);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
}

TEST(SvgPlotTest, TextIsEscaped) {
  SvgPlot plot(500, 300);
  plot.set_id("x\"><script>");
  plot.set_title("a < b & \"c\"");
  plot.x_axis().label = "t's <i>";
  plot.AddSeries({"</svg><script>alert(1)</script>", "red\"", {0, 1}, {0, 1}});
  plot.AddMarker({0.5, "<m>"});
  const std::string svg = plot.Render();
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_EQ(svg.find("<i>"), std::string::npos);
  EXPECT_EQ(svg.find("<m>"), std::string::npos);
  EXPECT_NE(svg.find("a &lt; b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_NE(svg.find("t&#39;s &lt;i&gt;"), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"red&quot;\""), std::string::npos);
  EXPECT_EQ(Count(svg, "<svg"), 1);
  EXPECT_EQ(Count(svg, "</svg>"), 1);
}

TEST(SvgPlotTest, EqualAspectGivesEqualScales) {
  SvgPlot plot(580, 420);
  plot.set_equal_aspect(true);
  plot.x_axis().label = "x (m)";
  plot.y_axis().label = "y (m)";
  plot.AddSeries({"leg", "#000", {-0.3, 0.0, 0.3}, {0.0, 0.72, 0.0}});
  const std::string svg = plot.Render();
  const std::vector<double> box = ClipBox(svg);
  ASSERT_EQ(box.size(), 4u);
  const AxisLayout x = plot.LayoutX(), y = plot.LayoutY();
  EXPECT_NEAR((x.max - x.min) / box[2], (y.max - y.min) / box[3],
              1e-3 / box[3]);
  EXPECT_LE(x.min, -0.3);
  EXPECT_GE(x.max, 0.3);
  EXPECT_LE(y.min, 0.0);
  EXPECT_GE(y.max, 0.72);
}

TEST(SvgPlotTest, IntervalsMarkersLegendAndAnimationAreDrawn) {
  SvgPlot plot(580, 360);
  plot.set_id("p");
  plot.x_axis().min = 0.0;
  plot.x_axis().max = 0.5;
  plot.AddInterval({0.0, 0.36, "#eee", "single support"});
  plot.AddInterval({0.36, 0.5, "#fed", "double support"});
  plot.AddMarker({0.36, "t_c"});
  plot.AddSeries({"normal", "#00f", {0.0, 0.5}, {200.0, 0.0}});
  PlotAnimation a;
  a.frames_x = {{0.0, 0.1}, {0.1, 0.2}, {0.2, 0.3}};
  a.frames_y = {{0.0, 1.0}, {0.0, 1.0}, {0.0, 1.0}};
  a.colour = "#000";
  a.seconds = 2.5;
  plot.AddAnimation(a);
  const std::string svg = plot.Render();
  EXPECT_NE(svg.find(">single support</text>"), std::string::npos);
  EXPECT_NE(svg.find(">double support</text>"), std::string::npos);
  EXPECT_NE(svg.find(">normal</text>"), std::string::npos);
  EXPECT_NE(svg.find(">t_c</text>"), std::string::npos);
  EXPECT_NE(svg.find("<animate attributeName=\"points\" dur=\"2.5s\" "
                     "repeatCount=\"indefinite\""),
            std::string::npos);
  EXPECT_EQ(Count(svg.substr(svg.find("values=\"")), ";"), 2);
  // Shaded bands span the plot box, split at t_c.
  const std::vector<double> box = ClipBox(svg);
  ASSERT_EQ(box.size(), 4u);
  const size_t band = svg.rfind("<rect", svg.find("fill=\"#eee\""));
  ASSERT_NE(band, std::string::npos);
  EXPECT_NEAR(std::stod(Attribute(svg, "x", band)), box[0], 0.01);
  EXPECT_NEAR(std::stod(Attribute(svg, "width", band)), box[2] * 0.36 / 0.5,
              0.02);
  EXPECT_EQ(svg, plot.Render());  // deterministic
}

// ---------------------------------------------------------------------------
// Reading a results folder.

TEST(ReportDataTest, CsvParsesNumbersAndNonFinite) {
  CsvTable table;
  std::string error;
  ASSERT_TRUE(
      ParseCsv("t,a,b\n0,1.5,nan\n0.1,-2e-3,inf\n", "x.csv", &table, &error))
      << error;
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.Find("b"), 2);
  EXPECT_EQ(table.Find("c"), -1);
  EXPECT_EQ(table.Column("a"), (std::vector<double>{1.5, -2e-3}));
  EXPECT_TRUE(std::isnan(table.rows[0][2]));
  EXPECT_TRUE(std::isinf(table.rows[1][2]));
  EXPECT_TRUE(table.Column("c").empty());
}

TEST(ReportDataTest, BadCsvNamesFileAndLine) {
  CsvTable table;
  std::string error;
  EXPECT_FALSE(ParseCsv("t,a\n0,1\n1\n", "traj.csv", &table, &error));
  EXPECT_EQ(error, "traj.csv:3: 1 fields, the header has 2");
  EXPECT_FALSE(ParseCsv("t,a\n0,x1\n", "traj.csv", &table, &error));
  EXPECT_EQ(error, "traj.csv:2: column 'a': not a number: 'x1'");
  EXPECT_FALSE(ParseCsv("t,t\n", "n.csv", &table, &error));
  EXPECT_EQ(error, "n.csv:1: duplicate column 't'");
  EXPECT_FALSE(ParseCsv("", "e.csv", &table, &error));
  EXPECT_EQ(error, "e.csv: no header line");
}

TEST(ReportDataTest, ReadsTheFixtureFolder) {
  StudyReportData study;
  std::string error;
  ASSERT_TRUE(ReadStudyReportData(FixtureDir(), &study, &error)) << error;
  EXPECT_EQ(study.name, "table1");
  ASSERT_EQ(study.cases.size(), 2u);
  const CaseReportData& a = study.cases[0];
  ASSERT_TRUE(a.available) << a.problem;
  EXPECT_EQ(a.id, "A");
  EXPECT_DOUBLE_EQ(a.period, 0.4);
  EXPECT_EQ(a.status, "converged");
  ASSERT_EQ(a.links.size(), 4u);
  EXPECT_EQ(a.links[1].parent, 0);
  EXPECT_EQ(a.links[0].parent, -1);
  EXPECT_EQ(a.tip_link, 3);
  EXPECT_DOUBLE_EQ(a.links[2].length, 0.4);
  ASSERT_EQ(a.stages.size(), 3u);
  EXPECT_EQ(a.stages[0].iterations.size(), 9u);
  EXPECT_DOUBLE_EQ(a.stages[2].contact_sharpness, 1e5);
  EXPECT_EQ(a.nodes.rows.size(), 19u);
  EXPECT_EQ(a.trajectory.rows.size(), 41u);
  EXPECT_EQ(study.cases[1].status, "acceptable");
}

TEST(ReportDataTest, NotAResultsFolder) {
  StudyReportData study;
  std::string error;
  EXPECT_FALSE(ReadStudyReportData("/nonexistent/folder", &study, &error));
  EXPECT_NE(error.find("is not a folder"), std::string::npos) << error;
  const std::string empty = ::testing::TempDir() + "/report_test_empty";
  fs::remove_all(empty);
  fs::create_directories(empty);
  EXPECT_FALSE(ReadStudyReportData(empty, &study, &error));
  EXPECT_NE(error.find("cannot read study.json"), std::string::npos) << error;
  WriteText(empty + "/study.json", "{\"study\": \"s\", \"cases\": [\"../x\"]}");
  EXPECT_FALSE(ReadStudyReportData(empty, &study, &error));
  EXPECT_NE(error.find("bad or duplicate case id '../x'"), std::string::npos)
      << error;
}

// ---------------------------------------------------------------------------
// Stick figure.

TEST(StickFigureTest, StandingStraightAndBentKnee) {
  std::vector<ReportLink> links(4);
  for (int i = 0; i < 4; ++i) {
    links[i].length = i == 0 || i == 3 ? 0.4 : 0.5;
    links[i].parent = i - 1;
  }
  // Legs straight: up the right leg, down the left.
  StickPose pose =
      PoseFromCoordinates(links, {0.2, 0.0, 0.0, kPi / 2, 0.0, -kPi, 0.0});
  ASSERT_EQ(pose.x.size(), 5u);
  EXPECT_NEAR(pose.x[2], 0.2, 1e-12);
  EXPECT_NEAR(pose.y[2], 0.9, 1e-12);
  EXPECT_NEAR(pose.x[4], 0.2, 1e-12);
  EXPECT_NEAR(pose.y[4], 0.0, 1e-12);
  // The right knee bent by 90 degrees: the thigh points along -x.
  pose =
      PoseFromCoordinates(links, {0.0, 0.0, 0.0, kPi / 2, kPi / 2, 0.0, 0.0});
  EXPECT_NEAR(pose.x[2], -0.5, 1e-12);
  EXPECT_NEAR(pose.y[2], 0.4, 1e-12);
  // A link hanging from its parent's proximal joint starts there.
  links[2].attach_to_parent_proximal = true;
  pose = PoseFromCoordinates(links, {0.0, 0.0, 0.0, kPi / 2, 0.0, kPi, 0.0});
  EXPECT_NEAR(pose.x[3], 0.0, 1e-12);
  EXPECT_NEAR(pose.y[3], 0.4 - 0.5, 1e-12);
  EXPECT_TRUE(PoseFromCoordinates(links, {0.0, 0.0}).x.empty());
}

TEST(StickFigureTest, RecomputedTipMatchesTheWrittenFootPosition) {
  // The fixture's foot_x/foot_y come from an independent implementation of
  // the kinematics (tests/data/make_report_fixture.py), written to 6 digits.
  StudyReportData study;
  std::string error;
  ASSERT_TRUE(ReadStudyReportData(FixtureDir(), &study, &error)) << error;
  for (const CaseReportData& c : study.cases) {
    ASSERT_TRUE(c.available) << c.problem;
    EXPECT_LT(TipMismatch(c), 2e-5) << c.id;
    CaseReportData wrong = c;
    wrong.links[1].length = 0.45;
    EXPECT_GT(TipMismatch(wrong), 0.04) << c.id;
  }
}

// ---------------------------------------------------------------------------
// report.html.

std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      names.push_back(fs::relative(entry.path(), dir).string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::map<std::string, std::string> Contents(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& name : Listing(dir)) {
    files[name] = ReadText(dir + "/" + name);
  }
  return files;
}

const char* const kFigureNames[] = {
    "snapshots",     "animation", "grf",        "joint_angles",
    "joint_torques", "clearance", "convergence"};

TEST(ReportTest, WritesReportAndEveryFigureFile) {
  const std::string dir = FixtureCopy("write");
  ReportOutcome outcome;
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  EXPECT_EQ(outcome.report_path, dir + "/report.html");
  EXPECT_EQ(outcome.num_cases, 2);
  EXPECT_EQ(outcome.num_cases_drawn, 2);
  EXPECT_EQ(outcome.num_cases_inline, 2);
  EXPECT_EQ(outcome.num_figures, 14);
  EXPECT_TRUE(outcome.warnings.empty());
  ASSERT_EQ(outcome.figure_files.size(), 14u);
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_EQ(Count(html, "<svg xmlns"), 14);
  EXPECT_EQ(
      Count(html, "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"figure"),
      14);
  for (const char* id : {"A", "B"}) {
    for (const char* name : kFigureNames) {
      const std::string path =
          dir + "/cases/" + id + "/figures/" + name + ".svg";
      const std::string svg = ReadText(path);
      ASSERT_FALSE(svg.empty()) << path;
      EXPECT_EQ(
          svg.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg ", 0), 0u)
          << path;
      EXPECT_NE(svg.find("<polyline"), std::string::npos) << path;
      // The same figure is inline in the page.
      EXPECT_NE(html.find(svg.substr(svg.find("<svg "))), std::string::npos)
          << path;
      EXPECT_NE(html.find("id=\"" + std::string(id) + "-" + name + "\""),
                std::string::npos);
    }
  }
  // The seed's published Table 1 beside ours (cases A and B here).
  for (const char* seed : {"0.304", "0.355", "77.8", "72.2", "0.145", "0.0899",
                           "0.338", "0.246", "0.76", "0.71"}) {
    EXPECT_NE(html.find(">" + std::string(seed) + "</td>"), std::string::npos)
        << seed;
  }
  EXPECT_EQ(html.find(">0.336</td>"), std::string::npos);  // no case C
  // Labelled axes with units and the support phases.
  for (const char* text :
       {"t (s)", "force (N)", "angle (deg)", "torque (N m)", "height (mm)",
        "x (m)", "y (m)", "value (log scale)", "single support",
        "double support", "swing-foot path (P4)", "right leg (stance)",
        "left leg (swing)", "primal infeasibility", "dual infeasibility"}) {
    EXPECT_NE(html.find(">" + std::string(text) + "</text>"), std::string::npos)
        << text;
  }
  EXPECT_NE(html.find("t_c = 0.356 s (88.9 % T)"), std::string::npos);
  // Self-contained: no network reference, nothing loaded from elsewhere.
  std::string stripped = html;
  const std::string ns = "xmlns=\"http://www.w3.org/2000/svg\"";
  for (size_t at; (at = stripped.find(ns)) != std::string::npos;) {
    stripped.erase(at, ns.size());
  }
  for (const char* banned : {"http:", "https:", "//cdn", " src=", "@import",
                             "<link", "<img", "<iframe"}) {
    EXPECT_EQ(stripped.find(banned), std::string::npos) << banned;
  }
}

TEST(ReportTest, RegeneratingGivesIdenticalFiles) {
  const std::string dir = FixtureCopy("identical");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const auto first = Contents(dir);
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  EXPECT_EQ(Contents(dir), first);
  // From scratch, in another folder with the same files.
  const std::string other = FixtureCopy("identical_other");
  ASSERT_TRUE(WriteStudyReport(other, &error)) << error;
  const auto second = Contents(other);
  EXPECT_EQ(second, first);
}

TEST(ReportTest, MissingAndBrokenCasesAreListedNotFatal) {
  const std::string dir = FixtureCopy("broken");
  fs::remove(dir + "/cases/B/solution.json");
  ReportOutcome outcome;
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  EXPECT_EQ(outcome.num_cases, 2);
  EXPECT_EQ(outcome.num_cases_drawn, 1);
  EXPECT_EQ(outcome.num_figures, 7);
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0], "case B: not finished (no solution.json)");
  std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("not finished (no solution.json)"), std::string::npos);

  fs::copy(FixtureDir() + "/cases/B/solution.json", dir + "/cases/B/");
  std::string csv = ReadText(dir + "/cases/B/trajectory.csv");
  csv.insert(csv.find('\n', csv.find('\n') + 1) + 1, "0.1,oops\n");
  WriteText(dir + "/cases/B/trajectory.csv", csv);
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0],
            "case B: trajectory.csv:3: 2 fields, the header has 38");
}

TEST(ReportTest, CaseWithoutContactAndWrongLinksIsDrawnWithNotes) {
  const std::string dir = FixtureCopy("nocontact");
  const std::string solution = dir + "/cases/A/solution.json";
  ReplaceInFile(solution, "\"tc\": 0.355556", "\"tc\": null");
  ReplaceInFile(solution, "\"length\": 0.4", "\"length\": 0.5");
  ReportOutcome outcome;
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  EXPECT_EQ(outcome.num_cases_drawn, 2);
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0].rfind("case A: The stick figure", 0), 0u);
  const std::string grf = ReadText(dir + "/cases/A/figures/grf.svg");
  EXPECT_NE(grf.find("single support (no contact predicted)"),
            std::string::npos);
  EXPECT_EQ(grf.find("t_c ="), std::string::npos);
}

// A grid-sequenced case's stage markers name each stage's grid; a case on
// one grid keeps the short labels.
TEST(ReportTest, ConvergenceMarkersNameTheGridsOfGridSequencing) {
  CaseReportData data;
  data.stages.resize(2);
  data.stages[0].contact_sharpness = data.stages[1].contact_sharpness = 1e5;
  data.stages[0].sliding_sharpness = data.stages[1].sliding_sharpness = 100;
  data.stages[0].num_nodes = 19;
  data.stages[1].num_nodes = 50;
  for (ReportStage& stage : data.stages) {
    stage.iterations.push_back({0, 1.0, 1e-2, 1.0});
    stage.iterations.push_back({1, 0.5, 1e-6, 1e-3});
  }
  std::string svg = ConvergenceFigure(data, "c");
  EXPECT_NE(svg.find("stage 1: a = 1e+05, b = 100, N = 19"), std::string::npos);
  EXPECT_NE(svg.find("stage 2: a = 1e+05, b = 100, N = 50"), std::string::npos);
  data.stages[1].num_nodes = 19;
  svg = ConvergenceFigure(data, "c");
  EXPECT_NE(svg.find("stage 2: a = 1e+05, b = 100<"), std::string::npos);
  EXPECT_EQ(svg.find("N = 19"), std::string::npos);
}

TEST(ReportTest, LargeStudiesDrawOnlyTheFirstCasesInline) {
  const std::string dir = FixtureCopy("inline");
  ReportOptions options;
  options.max_inline_cases = 1;
  ReportOutcome outcome;
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, options, &outcome, &error)) << error;
  EXPECT_EQ(outcome.num_cases_drawn, 2);
  EXPECT_EQ(outcome.num_cases_inline, 1);
  EXPECT_EQ(outcome.num_figures, 7);
  EXPECT_EQ(outcome.figure_files.size(), 14u);
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0],
            "1 cases beyond the first 1 are not drawn in this page: their "
            "figures are in cases/<id>/figures/");
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_EQ(Count(html, "<svg xmlns"), 7);
  EXPECT_NE(html.find("<a href=\"cases/B/figures/\">B</a>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"#case-A\">A</a>"), std::string::npos);
}

TEST(ReportTest, BadOptionsAndFoldersAreErrors) {
  ReportOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.num_snapshots = 1;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_EQ(error, "num_snapshots must be in [2, 100]");
  options = ReportOptions();
  options.animation_seconds = std::nan("");
  EXPECT_FALSE(WriteStudyReport(FixtureDir(), options, nullptr, &error));
  EXPECT_EQ(error, "animation_seconds must be in (0, 3600]");
  EXPECT_FALSE(WriteStudyReport("/nonexistent/run", &error));
  EXPECT_NE(error.find("is not a folder"), std::string::npos);
}

// ---------------------------------------------------------------------------
// The page in a browser.

struct BrowserRun {
  int status = -1;
  std::string out, err;
};

// Headless Chromium with a fresh profile, no network (every host name
// unresolvable, a dead proxy) and a hard timeout.
BrowserRun RunChromium(const std::string& name, const std::string& mode,
                       const std::string& page) {
  const std::string work =
      fs::absolute(::testing::TempDir() + "/chromium_" + name).string();
  fs::remove_all(work);
  fs::create_directories(work + "/profile");
  const std::string command =
      "timeout -k 5 90 /usr/bin/chromium --headless --no-sandbox --disable-gpu "
      "--disable-quic --no-first-run --disable-background-networking "
      "--disable-component-update --disable-sync --disable-extensions "
      "--host-resolver-rules='MAP * ~NOTFOUND' "
      "--proxy-server=127.0.0.1:9 --proxy-bypass-list='<-loopback>' "
      "--enable-logging=stderr --v=0 --user-data-dir=" +
      work + "/profile " + mode + " 'file://" + fs::absolute(page).string() +
      "' >" + work + "/out 2>" + work + "/err";
  BrowserRun run;
  const int raw = std::system(command.c_str());
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = ReadText(work + "/out");
  run.err = ReadText(work + "/err");
  return run;
}

std::string ConsoleLines(const std::string& log) {
  std::istringstream in(log);
  std::string line, found;
  while (std::getline(in, line)) {
    if (line.find("CONSOLE") != std::string::npos ||
        line.find("Uncaught") != std::string::npos) {
      found += line + "\n";
    }
  }
  return found;
}

// A report of the fixture folder in `dir`. Each test has its own, so that
// ctest may run them in parallel.
std::string BrowserReport(const std::string& dir) {
  fs::remove_all(dir);
  fs::copy(FixtureDir(), dir, fs::copy_options::recursive);
  std::string error;
  EXPECT_TRUE(WriteStudyReport(dir, &error)) << error;
  return dir + "/report.html";
}

TEST(BrowserTest, PageLoadsWithoutErrorsAndEveryFigureIsLaidOut) {
  const std::string page =
      BrowserReport(::testing::TempDir() + "/report_test_browser_dom");
  const BrowserRun run = RunChromium("dom", "--dump-dom", page);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(Attribute(run.out, "data-report-check"), "ok")
      << run.out.substr(0, 400);
  EXPECT_EQ(Attribute(run.out, "data-figures"), "14");
  EXPECT_EQ(ConsoleLines(run.err), "");
}

TEST(BrowserTest, SelfCheckReportsScriptErrors) {
  // The marker is not set blindly: a page with a failing script says so.
  const std::string page =
      BrowserReport(::testing::TempDir() + "/report_test_browser_broken");
  std::string html = ReadText(page);
  html.insert(html.find("</main>"), "<script>notAFunction();</script>");
  WriteText(page, html);
  const BrowserRun run = RunChromium("broken", "--dump-dom", page);
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string check = Attribute(run.out, "data-report-check");
  EXPECT_EQ(check.rfind("fail: ", 0), 0u) << check;
  EXPECT_NE(check.find("notAFunction"), std::string::npos) << check;
}

TEST(BrowserTest, ScreenshotIsNotBlank) {
  // The report and its screenshot are kept in the build folder (the test's
  // working directory) for people to look at.
  const std::string page =
      BrowserReport(fs::absolute("report_browser").string());
  const std::string png = fs::absolute("report_screenshot.png").string();
  fs::remove(png);
  const BrowserRun run = RunChromium(
      "shot", "--hide-scrollbars --window-size=1280,2000 --screenshot=" + png,
      page);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(ConsoleLines(run.err), "");
  PngImage image;
  std::string error;
  ASSERT_TRUE(ReadPng(ReadText(png), &image, &error)) << error;
  EXPECT_EQ(image.width, 1280);
  EXPECT_EQ(image.height, 2000);
  // The page's background at the far left, outside <main>: a decoder check.
  EXPECT_EQ(image.Pixel(2, 1000), 0xfafafau);
  std::map<uint32_t, long> histogram;
  long right_leg = 0, left_leg = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint32_t p = image.Pixel(x, y);
      ++histogram[p];
      right_leg += p == 0x1f5fbfu;
      left_leg += p == 0xe0560bu;
    }
  }
  long most = 0;
  for (const auto& entry : histogram) most = std::max(most, entry.second);
  const double pixels = 1280.0 * 2000.0;
  EXPECT_GT(histogram.size(), 200u);
  EXPECT_LT(most / pixels, 0.9);
  // Both legs' colours are on screen (the first case's figures).
  EXPECT_GT(right_leg, 500);
  EXPECT_GT(left_leg, 500);
}

}  // namespace
}  // namespace walkopt
