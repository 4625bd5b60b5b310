// The report: the SVG plot writer, reading a results folder, the stick
// figure's kinematics, report.html on the fixture folder
// (tests/data/report_fixture, written by tests/data/make_report_fixture.py),
// and the page in headless Chromium.
#include "walkopt/report.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "png_reader.h"
#include "report_data.h"
#include "report_figures.h"
#include "report_style.h"
#include "stick_figure.h"
#include "svg_plot.h"
#include "walkopt/config_error.h"
#include "walkopt/study.h"
#include "walkopt/study_runner.h"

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

std::string SourceDir() {
  const char* root = std::getenv("WALKOPT_SOURCE_DIR");
  return root != nullptr ? root : "..";
}

std::string FixtureDir() { return SourceDir() + "/tests/data/report_fixture"; }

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

// Every occurrence (solution.json repeats its summary's fields).
void ReplaceAllInFile(const std::string& path, const std::string& from,
                      const std::string& to) {
  std::string text = ReadText(path);
  ASSERT_NE(text.find(from), std::string::npos) << from << " not in " << path;
  for (size_t at; (at = text.find(from)) != std::string::npos;) {
    text.replace(at, from.size(), to);
  }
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

// A results folder solved for real: the first `num_cases` cases of
// configs/<config> with `overrides`, and its report.
std::string SolvedFolder(const std::string& name, const std::string& config,
                         const std::vector<std::string>& overrides,
                         int num_cases,
                         const std::function<void(Study*)>& edit = nullptr) {
  Study study = LoadStudy(SourceDir() + "/configs/" + config, overrides);
  study.cases.resize(num_cases);
  if (edit) edit(&study);
  RunOptions options;
  options.output_dir = ::testing::TempDir() + "/report_test_solved_" + name;
  options.threads = 1;
  fs::remove_all(options.output_dir);
  RunStudy(study, options, nullptr);
  std::string error;
  EXPECT_TRUE(WriteStudyReport(options.output_dir, &error)) << error;
  return options.output_dir;
}

// Options built in code are checked before the folder is touched.
TEST(RunStudyTest, InvalidOptionsThrowBeforeWriting) {
  const Study study = LoadStudy(SourceDir() + "/configs/table1.yaml", {});
  const std::string dir = ::testing::TempDir() + "/run_study_invalid";
  fs::remove_all(dir);
  RunOptions no_folder;
  RunOptions threads;
  threads.output_dir = dir;
  threads.threads = -3;
  RunOptions shard;
  shard.output_dir = dir;
  shard.shard = {1, 0};
  for (const RunOptions& options : {no_folder, threads, shard}) {
    std::string error;
    EXPECT_FALSE(options.IsValid(&error));
    EXPECT_FALSE(options.IsValid(nullptr));
    EXPECT_EQ(error.rfind("RunOptions: ", 0), 0u) << error;
    EXPECT_THROW(RunStudy(study, options, nullptr), std::invalid_argument);
  }
  EXPECT_FALSE(fs::exists(dir));
}

// A folder that another writer holds is refused before any case is solved
// or any file changes.
TEST(RunStudyTest, AFolderInUseIsRefused) {
  const Study study = LoadStudy(SourceDir() + "/configs/table1.yaml", {});
  const std::string dir = ::testing::TempDir() + "/run_study_in_use";
  fs::remove_all(dir);
  RunOptions options;
  options.output_dir = dir;
  fs::create_directories(dir);
  // Another process's lock: a flock through a descriptor of its own.
  const int other = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_EQ(::flock(other, LOCK_EX | LOCK_NB), 0);
  try {
    RunStudy(study, options, nullptr);
    ADD_FAILURE() << "a locked folder was written";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.problem(), "folder in use");
  }
  ::close(other);
  EXPECT_TRUE(fs::is_empty(dir));
}

// A study built in code is checked before the folder is touched: an id
// that would leave the results folder or repeat an earlier case's, and a
// warm-start source that is no earlier case.
TEST(RunStudyTest, InvalidStudiesThrowBeforeWriting) {
  const Study loaded = LoadStudy(SourceDir() + "/configs/table1.yaml", {});
  ASSERT_EQ(loaded.cases.size(), 3u);
  EXPECT_TRUE(loaded.IsValid(nullptr));
  const std::string dir = ::testing::TempDir() + "/run_study_invalid_study";
  fs::remove_all(dir);
  RunOptions options;
  options.output_dir = dir;
  options.threads = 1;
  const std::pair<const char*, std::function<void(Study*)>> spoilers[] = {
      {"case 1 ('../../escaped'): the id",
       [](Study* s) { s->cases[1].id = "../../escaped"; }},
      {"case 2 ('..'): the id", [](Study* s) { s->cases[2].id = ".."; }},
      {"case 0 (''): the id", [](Study* s) { s->cases[0].id.clear(); }},
      {"case 2 ('A'): the id of an earlier case",
       [](Study* s) { s->cases[2].id = "A"; }},
      {"warm_start_source 5: need -1 or the index of an earlier case",
       [](Study* s) { s->cases[1].warm_start_source = 5; }},
      {"case 1 ('B'): warm_start_source 1",
       [](Study* s) { s->cases[1].warm_start_source = 1; }},
      {"case 0 ('A'): warm_start_source 2",
       [](Study* s) { s->cases[0].warm_start_source = 2; }},
      {"warm_start_source -2",
       [](Study* s) { s->cases[2].warm_start_source = -2; }}};
  for (const auto& [named, spoil] : spoilers) {
    Study study = loaded;
    spoil(&study);
    std::string error;
    EXPECT_FALSE(study.IsValid(&error)) << named;
    EXPECT_NE(error.find(named), std::string::npos) << error;
    try {
      RunStudy(study, options, nullptr);
      ADD_FAILURE() << "no exception for " << named;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), error);
    }
  }
  EXPECT_FALSE(fs::exists(dir));
  // A null result solves nothing, as SolveWalkingStep's.
  SolveStudyCase(loaded.cases[0], nullptr, false, nullptr, nullptr);
}

// Stops a run after its first case, as an interrupt would.
class StopAfterOneCase : public RunObserver {
 public:
  void OnCaseFinished(const SummaryRow&, bool resumed) override {
    if (!resumed) throw std::runtime_error("stopped");
  }
};

// A run of a changed config into a folder stopped part way leaves no
// case of the old config behind: --resume finishes it, and nothing in the
// folder passes for a result of the new config.
TEST(RunStudyTest, AStoppedRerunOfAnotherConfigCanBeResumed) {
  const std::string config =
      "name: rerun\ntask: {num_nodes: 7, num_control_points: 5}\n"
      "continuation: {stages: 1, restarts: 0}\n"
      "sweep:\n  grid:\n    task.period: [0.45, 0.5, 0.55]\n";
  const Study old_study = LoadStudyFromString(
      config + "solver: {max_iterations: 3}\n", "rerun.yaml", {});
  const Study new_study = LoadStudyFromString(
      config + "solver: {max_iterations: 4}\n", "rerun.yaml", {});
  RunOptions options;
  options.output_dir = ::testing::TempDir() + "/run_study_rerun";
  options.threads = 1;
  fs::remove_all(options.output_dir);
  RunStudy(old_study, options, nullptr);
  StopAfterOneCase stop;
  EXPECT_THROW(RunStudy(new_study, options, &stop), std::runtime_error);
  EXPECT_TRUE(fs::exists(options.output_dir + "/cases/case-000/solution.json"));
  // Nor its config, motion, log or figures, which the report would show.
  for (const char* id : {"case-001", "case-002"}) {
    for (const char* file : {"solution.json", "config.yaml", "trajectory.csv",
                             "nodes.csv", "solver.log", "figures"}) {
      EXPECT_FALSE(fs::exists(options.output_dir + "/cases/" + id + "/" + file))
          << id << "/" << file;
    }
  }
  options.resume = true;
  const RunReport report = RunStudy(new_study, options, nullptr);
  EXPECT_EQ(report.num_resumed, 1);
  EXPECT_EQ(report.num_solved, 2);
}

// A case whose neighbour failed starts from the nearest converged case up
// its chain, and solution.json names that case, not the neighbour.
TEST(RunStudyTest, AWarmStartPassesOverAFailedCaseAndNamesItsSource) {
  const Study study = LoadStudyFromString(
      "name: chain\nwarm_start: true\n"
      "task: {num_nodes: 7, num_control_points: 5, min_speed: 0.5}\n"
      "continuation: {stages: 1, restarts: 0}\n"
      "sweep:\n  zip:\n    task.period: [0.45, 0.5, 0.55]\n"
      "    solver.max_iterations: [300, 1, 300]\n",
      "chain.yaml", {});
  ASSERT_EQ(study.cases[2].warm_start_source, 1);
  RunOptions options;
  options.output_dir = ::testing::TempDir() + "/run_study_chain";
  options.threads = 1;
  fs::remove_all(options.output_dir);
  const RunReport report = RunStudy(study, options, nullptr);
  ASSERT_TRUE(report.rows[0].success);
  ASSERT_FALSE(report.rows[1].success);
  const auto source = [&](const std::string& id) {
    const YAML::Node root =
        YAML::LoadFile(options.output_dir + "/cases/" + id + "/solution.json");
    return root["warm_start_from"].IsNull()
               ? std::string("null")
               : root["warm_start_from"].as<std::string>();
  };
  EXPECT_EQ(source("case-000"), "null");
  EXPECT_EQ(source("case-001"), "case-000");
  EXPECT_EQ(source("case-002"), "case-000");
}

// A neighbour whose solution does not fit (another grid) starts nothing:
// the study chains no warm start to it, and the case starts from the
// automatic guess and says so.
TEST(RunStudyTest, AWarmStartThatDoesNotFitIsNoSource) {
  const Study study = LoadStudyFromString(
      "name: grids\nwarm_start: true\n"
      "task: {num_control_points: 5, min_speed: 0.5}\n"
      "continuation: {stages: 1, restarts: 0}\n"
      "sweep:\n  grid:\n    task.num_nodes: [7, 8]\n",
      "grids.yaml", {});
  ASSERT_EQ(study.cases[1].warm_start_source, -1);
  RunOptions options;
  options.output_dir = ::testing::TempDir() + "/run_study_grids";
  options.threads = 1;
  fs::remove_all(options.output_dir);
  const RunReport report = RunStudy(study, options, nullptr);
  ASSERT_TRUE(report.rows[0].success);
  const YAML::Node root =
      YAML::LoadFile(options.output_dir + "/cases/case-001/solution.json");
  EXPECT_TRUE(root["warm_start_from"].IsNull());
}

// The text of every <text> element, markup removed, one a line: what a
// reader sees, whatever the subscripts.
std::string Texts(const std::string& svg) {
  std::string out;
  for (size_t at = svg.find("<text "); at != std::string::npos;
       at = svg.find("<text ", at + 1)) {
    const size_t end = svg.find("</text>", at);
    if (end == std::string::npos) break;
    bool in_tag = false;
    for (size_t i = at; i < end; ++i) {
      if (svg[i] == '<') in_tag = true;
      if (!in_tag) out += svg[i];
      if (svg[i] == '>') in_tag = false;
    }
    out += "\n";
  }
  return out;
}

std::string WithoutTitles(std::string text) {
  // "<title>" and "<title id=...>" alike, not "<titlefoo".
  for (size_t at; (at = text.find("<title")) != std::string::npos;) {
    text.erase(at, text.find("</title>", at) + 8 - at);
  }
  return text;
}

bool HasText(const std::string& svg, const std::string& text) {
  return ("\n" + Texts(svg)).find("\n" + text + "\n") != std::string::npos;
}

// The <text> elements of class `css_class`: their x, y and text-anchor.
struct Label {
  double x, y;
  std::string anchor, text;
};
std::vector<Label> Labels(const std::string& svg,
                          const std::string& css_class) {
  std::vector<Label> labels;
  const std::string key = "<text class=\"" + css_class + "\"";
  for (size_t at = svg.find(key); at != std::string::npos;
       at = svg.find(key, at + 1)) {
    const std::string text =
        Texts(svg.substr(at, svg.find("</text>", at) - at + 7));
    labels.push_back(
        {std::stod(Attribute(svg, "x", at)), std::stod(Attribute(svg, "y", at)),
         Attribute(svg, "text-anchor", at), text.substr(0, text.size() - 1)});
  }
  return labels;
}

// The points of the n-th polyline.
std::vector<std::pair<double, double>> Polyline(const std::string& svg, int n) {
  size_t at = svg.find("<polyline");
  for (int k = 0; k < n && at != std::string::npos; ++k) {
    at = svg.find("<polyline", at + 1);
  }
  std::vector<std::pair<double, double>> points;
  if (at == std::string::npos) return points;
  std::istringstream in(Attribute(svg, "points", at));
  std::string point;
  while (in >> point) {
    const size_t comma = point.find(',');
    points.push_back({std::stod(point.substr(0, comma)),
                      std::stod(point.substr(comma + 1))});
  }
  return points;
}

// The figure of case `id` named `name` in a results folder.
std::string Figure(const std::string& dir, const std::string& id,
                   const std::string& name) {
  return ReadText(dir + "/cases/" + id + "/figures/" + name + ".svg");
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
  // A margin of the span on each side, out to the next tick only where
  // that is within a quarter step (not here: -5 and 10 are 1.5 and 1.8
  // beyond), and then a step that puts at least three ticks inside.
  EXPECT_NEAR(y.min, -3.2 - 0.03 * 11.1, 1e-12);
  EXPECT_NEAR(y.max, 7.9 + 0.03 * 11.1, 1e-12);
  EXPECT_EQ(y.ticks, (std::vector<double>{-2.0, 0.0, 2.0, 4.0, 6.0, 8.0}));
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

// Spans near the smallest doubles, where a tick step underflows, draw as
// constants: a valid axis, not an empty tick list or an endless one.
TEST(SvgPlotTest, SpansOfTheSmallestDoublesGiveAValidAxis) {
  const double tiny = 5e-324;
  for (const std::vector<double>& values : std::vector<std::vector<double>>{
           {0.0, tiny}, {-tiny, 0.0}, {-tiny, tiny}, {1.0, 1.0 + 1e-15}}) {
    SvgPlot plot(300, 200);
    plot.AddSeries({"c", "#000", {1.0, 2.0}, values});
    const AxisLayout y = plot.LayoutY();
    EXPECT_LT(y.min, values[0]);
    EXPECT_GT(y.max, values[1]);
    EXPECT_FALSE(y.ticks.empty());
    EXPECT_LE(y.ticks.size(), 20u);
    EXPECT_NE(plot.Render().find("<polyline"), std::string::npos);
  }
  EXPECT_EQ(LinearTicks(0.0, tiny, 5).size(), 2u);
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

TEST(SvgPlotTest, RichTextSetsSubscriptsAndSuperscripts) {
  EXPECT_EQ(SvgRichText("t_{c} = 0.4 s", 12.0),
            "t<tspan dy=\"3.00\" font-size=\"9.00\">c</tspan>"
            "<tspan dy=\"-3.00\"> = 0.4 s</tspan>");
  EXPECT_EQ(SvgRichText("sl^{IG}", 12.0),
            "sl<tspan dy=\"-4.80\" font-size=\"9.00\">IG</tspan>");
  // A bare "_" is a character; markup never lets text out unescaped.
  EXPECT_EQ(SvgRichText("right_shank & <x>", 12.0),
            "right_shank &amp; &lt;x&gt;");
  EXPECT_EQ(SvgRichText("x_{<b>}", 12.0),
            "x<tspan dy=\"3.00\" font-size=\"9.00\">&lt;b&gt;</tspan>");
  EXPECT_EQ(PlainText("\u03bb_{y} and sl^{IG}"), "\u03bb_y and sl^IG");
  EXPECT_EQ(VisibleLength("\u03c4_{2F} (N)"), 7u);
  SvgPlot plot(400, 300);
  plot.set_title("Angles at P_{k}");
  plot.x_axis().label = "t_{c} (s)";
  plot.AddSeries({"\u03bb_{y}", "#000", {0, 1}, {0, 1}});
  plot.AddMarker({0.5, "t_{c}"});
  const std::string svg = plot.Render();
  EXPECT_NE(svg.find(">Angles at P_k</title>"), std::string::npos);
  for (const char* text : {"Angles at Pk", "tc (s)", "\u03bby", "tc"}) {
    EXPECT_TRUE(HasText(svg, text)) << text;
  }
  EXPECT_EQ(svg.find("_{"), std::string::npos);
}

// Close markers with long labels (restarts a few iterations apart): the
// labels go in rows above the plot box, apart from each other, and the
// figure grows by those rows instead of shrinking the plot.
TEST(SvgPlotTest, MarkerLabelsStackAboveThePlotWithoutOverlapping) {
  SvgPlot plot(600, 300);
  plot.set_title("Convergence");
  plot.x_axis().min = 0.0;
  plot.x_axis().max = 20.0;
  plot.AddSeries({"s", "#000", {0, 20}, {0, 1}});
  const SvgPlot bare = plot;
  for (int k : {0, 1, 2, 12, 19, 20}) {
    plot.AddMarker({static_cast<double>(k),
                    "stage " + std::to_string(k) + ": a = 1e+05, b = 100"});
  }
  const std::string svg = plot.Render();
  const std::vector<double> box = ClipBox(svg),
                            bare_box = ClipBox(bare.Render());
  ASSERT_EQ(box.size(), 4u);
  EXPECT_DOUBLE_EQ(box[3], bare_box[3]);
  EXPECT_GT(plot.Height(), 300);
  EXPECT_EQ(Attribute(svg, "height"), std::to_string(plot.Height()));
  const std::vector<Label> labels = Labels(svg, "marker-label");
  ASSERT_EQ(labels.size(), 6u);
  std::set<double> rows;
  // 6.2 px a character of 11 px Helvetica, as the plot estimates it.
  auto extent = [](const Label& l) {
    const double w = 6.2 * VisibleLength(l.text);
    return l.anchor == "end" ? std::make_pair(l.x - w, l.x)
                             : std::make_pair(l.x, l.x + w);
  };
  for (size_t i = 0; i < labels.size(); ++i) {
    rows.insert(labels[i].y);
    EXPECT_LT(labels[i].y, box[1]) << labels[i].text;  // above the data
    EXPECT_GT(labels[i].y, 20.0) << labels[i].text;    // below the title
    EXPECT_GE(extent(labels[i]).first, 0.0) << labels[i].text;
    EXPECT_LE(extent(labels[i]).second, 600.0) << labels[i].text;
    for (size_t j = 0; j < i; ++j) {
      if (labels[j].y != labels[i].y) continue;
      EXPECT_TRUE(extent(labels[j]).second < extent(labels[i]).first ||
                  extent(labels[i]).second < extent(labels[j]).first)
          << labels[j].text << " / " << labels[i].text;
    }
  }
  EXPECT_GE(rows.size(), 3u);
  EXPECT_EQ(svg, plot.Render());  // deterministic
}

TEST(SvgPlotTest, LegendListsOnlyWhatIsDrawn) {
  SvgPlot plot(500, 300);
  plot.x_axis().min = 0.0;
  plot.x_axis().max = 0.4;
  plot.AddInterval({0.0, 0.4, "#eee", "single support"});
  plot.AddInterval({0.4, 0.4, "#fed", "double support"});  // contact at T
  plot.AddSeries({"drawn", "#000", {0.0, 0.4}, {1.0, 2.0}});
  plot.AddSeries({"no data", "#000", {}, {}});
  plot.AddSeries({"all NaN", "#000", {0.0, 0.4}, {std::nan(""), std::nan("")}});
  const std::string svg = plot.Render();
  EXPECT_TRUE(HasText(svg, "single support"));
  EXPECT_TRUE(HasText(svg, "drawn"));
  for (const char* absent : {"double support", "no data", "all NaN"}) {
    EXPECT_FALSE(HasText(svg, absent)) << absent;
  }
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
  EXPECT_EQ(a.stages[0].iterations.size(), 10u);  // iterations 0 to 9
  EXPECT_DOUBLE_EQ(a.stages[2].contact_sharpness, 1e5);
  EXPECT_DOUBLE_EQ(a.stages[2].complementarity_penalty, 1e3);
  EXPECT_EQ(a.stages[2].num_nodes, 19);
  EXPECT_EQ(a.nodes.rows.size(), 19u);
  EXPECT_EQ(a.trajectory.rows.size(), 41u);
  EXPECT_EQ(a.warm_start_from, "");
  ASSERT_EQ(a.swept.size(), 2u);
  EXPECT_EQ(a.swept[1].first, "task.sl_guess");
  const CaseReportData& b = study.cases[1];
  EXPECT_EQ(b.status, "iteration_limit");
  EXPECT_FALSE(b.converged);
  ASSERT_EQ(b.stages.size(), 5u);
  EXPECT_EQ(b.stages[2].restart, 0);
  EXPECT_EQ(b.stages[3].restart, 1);
  EXPECT_EQ(b.stages[4].restart, 2);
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
  EXPECT_NE(error.find("is not a results folder: cannot read '" + empty +
                       "/study.json': No such file or directory"),
            std::string::npos)
      << error;
  // A folder where study.json should be: the reason, not an abort.
  fs::create_directories(empty + "/study.json");
  EXPECT_FALSE(ReadStudyReportData(empty, &study, &error));
  EXPECT_NE(error.find("study.json': Is a directory"), std::string::npos)
      << error;
  fs::remove(empty + "/study.json");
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
      // One image to a screen reader, named by its title.
      const std::string figure = std::string(id) + "-" + name;
      EXPECT_NE(svg.find("role=\"img\" aria-labelledby=\"" + figure +
                         "-title\">\n<title id=\"" + figure + "-title\">"),
                std::string::npos)
          << path;
    }
    // Each animation's buttons say which figure they control.
    EXPECT_NE(html.find("aria-label=\"Pause the animation of case " +
                        std::string(id) + "\">Pause</button>"),
              std::string::npos);
  }
  // Tables scroll in a box of their own, keeping their table semantics,
  // with the case column in view.
  EXPECT_EQ(Count(html, "<div class=\"scroll\"><table"), Count(html, "<table"));
  EXPECT_NE(html.find("table.summary tr>:first-child{position:sticky"),
            std::string::npos);
  // Two figures side by side only where each keeps its 480 px.
  EXPECT_NE(html.find("@media (max-width:1000px){.figures{grid-template-"
                      "columns:minmax(0,1fr)}"),
            std::string::npos);
  // The seed's published Table 1 beside ours (cases A and B here).
  for (const char* seed : {"0.304", "0.355", "77.8", "72.2", "0.145", "0.0899",
                           "0.338", "0.246", "0.76", "0.71"}) {
    EXPECT_NE(html.find(">" + std::string(seed) + "</td>"), std::string::npos)
        << seed;
  }
  EXPECT_EQ(html.find(">0.336</td>"), std::string::npos);  // no case C
  // Each case's worst violation per family, one cell each.
  EXPECT_NE(html.find("<dl class=\"violations\"><div><dt>dynamics</dt><dd>"
                      "1.0e-10</dd></div><div><dt>friction_cone</dt>"),
            std::string::npos);
  // Labelled axes with units and the support phases.
  for (const char* text :
       {"t (s)", "force (N)", "angle (deg)", "torque (N m)", "height (mm)",
        "x (m)", "y (m)", "value (log scale)", "single support",
        "double support", "swing-foot path (P4)", "right leg (stance)",
        "left leg (swing)", "primal infeasibility", "dual infeasibility",
        "tc = 0.356 s (88.9 % T)", "right_thigh (P1)", "left_shank (P3)"}) {
    EXPECT_TRUE(HasText(html, text)) << text;
  }
  // The seed biped's colour key, from its links.
  EXPECT_NE(html.find("right (stance) leg, links 0-1, stance-foot reactions"),
            std::string::npos);
  EXPECT_NE(html.find("left (swing) leg, links 2-3, swing-foot reactions"),
            std::string::npos);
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

// Cases of the other shards, each in the page's table, are one warning.
TEST(ReportTest, CasesWithoutResultsForOneReasonAreOneWarning) {
  const std::string dir = FixtureCopy("other_shards");
  ReplaceInFile(dir + "/study.json",
                "\"A\",\n    \"B\"\n  ],\n  \"shard_cases\"",
                "\"A\",\n    \"B\",\n    \"C\",\n    \"D\",\n    \"E\",\n"
                "    \"F\"\n  ],\n  \"shard_cases\"");
  ReportOutcome outcome;
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  EXPECT_EQ(outcome.num_cases, 6);
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0],
            "4 cases (C, D, E and 1 more): in another shard of the study "
            "(walkopt merge)");
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_EQ(Count(html, "<td class=\"id other reason\">in another shard"), 4);
  EXPECT_EQ(Count(html, "<li>4 cases (C, D, E and 1 more)"), 1);
  // The outcome counts this shard's cases; the others' are no failure.
  EXPECT_NE(html.find("<b>1 of 2 cases in this shard converged.</b> Not "
                      "converged: B (iteration_limit). 4 cases in other "
                      "shards of the study (walkopt merge).</p>"),
            std::string::npos);
  EXPECT_EQ(html.find("Without results"), std::string::npos);

  // A shard that ran nothing (its cases' warm-start chain went to another
  // shard) failed nothing.
  ReplaceInFile(dir + "/study.json",
                "\"shard_cases\": [\n    \"A\",\n    \"B\"\n  ]",
                "\"shard_cases\": []");
  fs::remove_all(dir + "/cases");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  EXPECT_NE(
      ReadText(dir + "/report.html")
          .find("<p class=\"outcome\"><b>No case in this shard.</b> 6 "
                "cases in other shards of the study (walkopt merge).</p>"),
      std::string::npos);
}

// Sets one field of a CSV file: `column` of data row `row` (0-based).
void SetCsvField(const std::string& path, const std::string& column, int row,
                 const std::string& value) {
  std::istringstream in(ReadText(path));
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream parts(line);
    for (std::string field; std::getline(parts, field, ',');) {
      fields.push_back(field);
    }
    lines.push_back(fields);
  }
  ASSERT_GT(lines.size(), static_cast<size_t>(row + 1)) << path;
  const auto at = std::find(lines[0].begin(), lines[0].end(), column);
  ASSERT_NE(at, lines[0].end()) << column << " not in " << path;
  lines[row + 1][at - lines[0].begin()] = value;
  std::string text;
  for (const auto& fields : lines) {
    for (size_t k = 0; k < fields.size(); ++k) {
      text += (k ? "," : "") + fields[k];
    }
    text += "\n";
  }
  WriteText(path, text);
}

// A swing foot that dips under its clearance between the nodes (the rows
// hold at the nodes only) is noted in its case's section, with the depth
// and the time of the deepest sample; a dip of 0.1 mm or less is not.
TEST(ReportTest, AClearanceDipBetweenTheNodesIsNoted) {
  const std::string dir = FixtureCopy("dip");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  EXPECT_EQ(ReadText(dir + "/report.html").find("dips"), std::string::npos);
  const std::string trajectory = dir + "/cases/A/trajectory.csv";
  SetCsvField(trajectory, "foot_y", 10, "-0.00004");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  EXPECT_EQ(ReadText(dir + "/report.html").find("dips"), std::string::npos);
  SetCsvField(trajectory, "foot_y", 12, "-0.0023");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_EQ(Count(html, "swing foot dips"), 1);
  EXPECT_NE(html.find("<p class=\"note\">Between the nodes the swing foot "
                      "dips up to 2.3 mm below its clearance (at t = 0.12 s "
                      "in trajectory.csv)"),
            std::string::npos);
  EXPECT_LT(html.find("swing foot dips"), html.find("id=\"case-B\""));
}

// A long list of failed cases names the first five at the top of the page.
TEST(ReportTest, TheOutcomeLineNamesTheFirstFiveCases) {
  const std::string dir = FixtureCopy("many_missing");
  ReplaceInFile(dir + "/study.json",
                "\"A\",\n    \"B\"\n  ],\n  \"shard_cases\"",
                "\"A\",\n    \"B\",\n    \"C\",\n    \"D\",\n    \"E\",\n"
                "    \"F\",\n    \"G\",\n    \"H\"\n  ],\n  \"shard_cases\"");
  ReplaceInFile(dir + "/study.json",
                "\"shard_cases\": [\n    \"A\",\n    \"B\"\n  ]",
                "\"shard_cases\": null");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  EXPECT_NE(ReadText(dir + "/report.html")
                .find("<b>1 of 8 cases converged.</b> Not converged: B "
                      "(iteration_limit). Without results: C, D, E, F, G and "
                      "1 more.</p>"),
            std::string::npos);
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
            "case B: trajectory.csv:3: 2 fields, the header has 38 (no "
            "figures drawn)");
  // Its solution.json reads: its summary row, its outcome and its section
  // stand, with the solver history; only the figures of its motion are
  // missing, and the section says why.
  EXPECT_EQ(outcome.num_cases_drawn, 2);
  EXPECT_EQ(outcome.num_figures, 8);
  html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("<b>1 of 2 cases converged.</b> Not converged: B "
                      "(iteration_limit)."),
            std::string::npos);
  EXPECT_EQ(html.find("Without results"), std::string::npos);
  EXPECT_NE(html.find("<tr><td class=\"id\"><a href=\"#case-B\">B</a></td>"
                      "<td>0.5</td><td>0.4</td>"),
            std::string::npos);
  const size_t section = html.find("id=\"case-B\"");
  ASSERT_NE(section, std::string::npos);
  const std::string b = html.substr(section);
  EXPECT_NE(b.find("The motion is not drawn: trajectory.csv:3: 2 fields, the "
                   "header has 38."),
            std::string::npos);
  EXPECT_NE(b.find("id=\"B-convergence\""), std::string::npos);
  EXPECT_EQ(b.find("id=\"B-grf\""), std::string::npos);
  EXPECT_EQ(b.find("cases/B/trajectory.csv"), std::string::npos);
  EXPECT_NE(b.find("cases/B/solution.json"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/cases/B/figures/convergence.svg"));

  // A file that cannot be read is named within its case, not by the path
  // the folder was given as: the page stays the same from anywhere.
  fs::remove(dir + "/cases/B/trajectory.csv");
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(
      outcome.warnings[0].rfind("case B: cannot read 'trajectory.csv'", 0), 0u)
      << outcome.warnings[0];
  html = ReadText(dir + "/report.html");
  EXPECT_EQ(html.find(dir), std::string::npos);

  // A truncated solution.json is located where the parser gave up: at its
  // end, after the second line.
  WriteText(dir + "/cases/B/solution.json", "{\n  \"summary\": [1, 2\n");
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0].rfind(
                "case B: solution.json:3:1: not valid JSON: ", 0),
            0u)
      << outcome.warnings[0];

  // Valid JSON of another layout (a number where a stage belongs) is a
  // broken case too, not an exception out of the report.
  std::string solution = ReadText(FixtureDir() + "/cases/B/solution.json");
  const size_t stages = solution.find("\"stages\": [");
  ASSERT_NE(stages, std::string::npos);
  solution.insert(stages + 11, "5, ");
  WriteText(dir + "/cases/B/solution.json", solution);
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0].rfind(
                "case B: solution.json: not laid out as walkopt writes it "
                "(docs/results.md): ",
                0),
            0u)
      << outcome.warnings[0];
}

// output.trajectory_samples may reach 1e6: the figures draw at most 2001
// of the samples, every k-th and the last.
TEST(ReportDataTest, LongTrajectoriesAreThinnedForDrawing) {
  const std::string dir = FixtureCopy("thinned");
  const std::string path = dir + "/cases/A/trajectory.csv";
  std::istringstream in(ReadText(path));
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 41u);
  // 100 copies of every row but the last: 4001 rows, first and last kept.
  std::string csv = header + "\n";
  for (size_t r = 0; r + 1 < rows.size(); ++r) {
    for (int k = 0; k < 100; ++k) csv += rows[r] + "\n";
  }
  csv += rows.back() + "\n";
  WriteText(path, csv);
  StudyReportData study;
  std::string error;
  ASSERT_TRUE(ReadStudyReportData(dir, &study, &error)) << error;
  const CsvTable& t = study.cases[0].trajectory;
  EXPECT_LE(t.rows.size(), 2001u);
  EXPECT_GE(t.rows.size(), 1334u);  // stride 3
  const int time = t.Find("t");
  ASSERT_GE(time, 0);
  EXPECT_EQ(t.rows.front()[time], 0.0);
  EXPECT_DOUBLE_EQ(t.rows.back()[time], study.cases[0].period);
  EXPECT_EQ(study.cases[1].trajectory.rows.size(), 41u);  // B, untouched
  ReportOutcome outcome;
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  // A figure that cannot be written names itself and the reason.
  const std::string figure = dir + "/cases/A/figures/grf.svg";
  fs::remove(figure);
  fs::create_directories(figure);
  EXPECT_FALSE(WriteStudyReport(dir, ReportOptions(), &outcome, &error));
  EXPECT_EQ(error, "cannot write '" + figure + "': Is a directory");
}

// Case folders that study.json does not list (a run of another version of
// the study) are named in a warning and left out of the page.
TEST(ReportTest, CaseFoldersOfAnotherRunAreNamedNotDrawn) {
  const std::string dir = FixtureCopy("foreign");
  fs::create_directories(dir + "/cases/case-007");
  fs::copy(FixtureDir() + "/cases/B", dir + "/cases/old-B",
           fs::copy_options::recursive);
  WriteText(dir + "/cases/notes.txt", "not a folder\n");
  ReportOutcome outcome;
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  EXPECT_EQ(outcome.num_cases, 2);
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0],
            "cases/ holds 2 folders that study.json does not list, left by "
            "another run (case-007, old-B): not in this report");
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("left by another run (case-007, old-B)"),
            std::string::npos);
  EXPECT_EQ(html.find("id=\"case-old-B\""), std::string::npos);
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
  EXPECT_EQ(Texts(grf).find("tc ="), std::string::npos);
  // Said in words, not with placeholder dashes.
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("m/s, no contact predicted, f<sub>0</sub> ="),
            std::string::npos);
  EXPECT_EQ(html.find("t<sub>c</sub> = \u2013"), std::string::npos);
  EXPECT_NE(html.find("<td title=\"no contact predicted\">none</td>"),
            std::string::npos);
}

// Links without a side (a trunk, an arm: no side in the name, no mirror)
// share the grey: their curves keep apart by their dashes, as a side's
// links do.
TEST(ReportTest, GreyLinksGetDashesOfTheirOwn) {
  const std::string dir = FixtureCopy("grey_links");
  ReplaceAllInFile(dir + "/cases/A/solution.json", "\"mirror\": \"right_",
                   "\"mirror\": \"none_");
  for (const char* file : {"solution.json", "trajectory.csv", "nodes.csv"}) {
    const std::string path = dir + "/cases/A/" + file;
    ReplaceAllInFile(path, "left_thigh", "trunk");
    ReplaceAllInFile(path, "left_shank", "arm");
  }
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string svg = Figure(dir, "A", "joint_angles");
  std::set<std::string> grey_dashes;
  int grey = 0;
  for (size_t at = svg.find("<polyline"); at != std::string::npos;
       at = svg.find("<polyline", at + 1)) {
    const std::string line = svg.substr(at, svg.find('>', at) - at);
    if (line.find("stroke=\"#555555\"") == std::string::npos) continue;
    ++grey;
    const size_t dash = line.find("stroke-dasharray=\"");
    grey_dashes.insert(
        dash == std::string::npos
            ? std::string("solid")
            : line.substr(dash, line.find('"', dash + 18) - dash));
  }
  EXPECT_EQ(grey, 2);
  EXPECT_EQ(grey_dashes.size(), 2u);
}

// Contact at T: no double support, so none in the legends; the t_c label
// sits above the plot box, off the curves.
TEST(ReportTest, ContactAtTheEndHasNoDoubleSupportAndLabelsStayOffTheData) {
  const std::string dir = FixtureCopy("contact_at_t");
  const std::string solution = dir + "/cases/A/solution.json";
  ReplaceAllInFile(solution, "\"tc\": 0.355556", "\"tc\": 0.4");
  ReplaceAllInFile(solution, "\"tc_percent\": 88.8889", "\"tc_percent\": 100");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  for (const char* name :
       {"grf", "joint_angles", "joint_torques", "clearance"}) {
    const std::string svg = Figure(dir, "A", name);
    EXPECT_TRUE(HasText(svg, "single support")) << name;
    EXPECT_FALSE(HasText(svg, "double support")) << name;
    const std::vector<Label> labels = Labels(svg, "marker-label");
    ASSERT_EQ(labels.size(), 1u) << name;
    EXPECT_EQ(labels[0].text, "tc = 0.400 s (100.0 % T)");
    EXPECT_LT(labels[0].y, ClipBox(svg)[1]) << name;
  }
  // Case B, contact before T: both phases, and its label above the box too.
  const std::string angles = Figure(dir, "B", "joint_angles");
  EXPECT_TRUE(HasText(angles, "double support"));
  const std::vector<Label> labels = Labels(angles, "marker-label");
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_LT(labels[0].y, ClipBox(angles)[1]);
}

// Case B of the fixture did not converge: the page says so at the top, its
// Table 1 values are greyed, and each of its figures says so in its title,
// in the page and in the figure files.
TEST(ReportTest, FailedCasesAreFlaggedEverywhere) {
  const std::string dir = FixtureCopy("failed");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("<p class=\"outcome warn\"><b>1 of 2 cases "
                      "converged.</b> Not converged: B (iteration_limit).</p>"),
            std::string::npos);
  EXPECT_LT(html.find("class=\"outcome"), html.find("<h2>Summary"));
  EXPECT_NE(html.find("(B) T = 0.5 s<br><span class=\"fail\">not "
                      "converged</span></th>"),
            std::string::npos);
  EXPECT_NE(html.find("(A) T = 0.4 s</th>"), std::string::npos);
  // Five figures of merit of B in the comparison and its six results in
  // the summary (sl, t_c in s and % T, v, f0, COT), none of A.
  EXPECT_EQ(Count(html, "<td class=\"unconverged\" title=\"not converged\">"),
            11);
  EXPECT_NE(html.find("<td class=\"unconverged\" title=\"not "
                      "converged\">0.350</td>"),
            std::string::npos);
  for (const char* name : kFigureNames) {
    const std::string b = Figure(dir, "B", name);
    EXPECT_NE(b.find(" (not converged)</title>"), std::string::npos) << name;
    EXPECT_NE(Texts(b).find(" (not converged)\n"), std::string::npos) << name;
    EXPECT_EQ(Figure(dir, "A", name).find("not converged"), std::string::npos)
        << name;
  }
  // Without a predicted contact, its "none" is greyed as well.
  ReplaceInFile(dir + "/cases/B/solution.json",
                "\"tc\": 0.416667,\n  \"tc_percent\": 83.3333,",
                "\"tc\": null,\n  \"tc_percent\": null,");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  html = ReadText(dir + "/report.html");
  EXPECT_EQ(Count(html,
                  "<td class=\"unconverged\" title=\"no contact "
                  "predicted, not converged\">none</td>"),
            2);
  ReplaceAllInFile(dir + "/cases/B/solution.json", "\"converged\": false",
                   "\"converged\": true");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  html = ReadText(dir + "/report.html");
  EXPECT_EQ(Count(html, "<td title=\"no contact predicted\">none</td>"), 2);
  EXPECT_NE(
      html.find("<p class=\"outcome\"><b>2 of 2 cases converged.</b></p>"),
      std::string::npos);
  EXPECT_EQ(html.find("not converged"), std::string::npos);
}

// A case without results still shows its period: from its own config.yaml,
// else from the study's config file when that lists the same cases.
TEST(ReportTest, CasesWithoutResultsKeepTheirPeriod) {
  const std::string dir = FixtureCopy("period");
  fs::remove(dir + "/cases/B/solution.json");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  std::string html = ReadText(dir + "/report.html");
  const std::string head =
      "(B) T = 0.5 s<br><span class=\"fail\">no results</span></th>";
  EXPECT_NE(html.find(head), std::string::npos);
  EXPECT_NE(html.find("<td class=\"id\">B</td><td>0.5</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<p class=\"outcome warn\"><b>1 of 2 cases "
                      "converged.</b> Without results: B.</p>"),
            std::string::npos);

  // No case folder at all (another shard): nothing says which step it was,
  // and nothing outside the folder is read; not knowing its model and
  // period, the report does not set it beside the seed's B.
  fs::remove_all(dir + "/cases/B");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("<td class=\"id\">B</td><td>\u2013</td>"),
            std::string::npos);
  EXPECT_EQ(html.find("(B)"), std::string::npos);
  EXPECT_EQ(html.find("T = \u2013"), std::string::npos);
}

// The case heading names the swept keys and values, the info line the case
// a warm start came from.
TEST(ReportTest, CaseHeadingsNameSweptValuesAndWarmStarts) {
  const std::string dir = FixtureCopy("swept");
  const std::string solution = dir + "/cases/B/solution.json";
  ReplaceInFile(solution, "\"task.sl_guess\": 0.4\n",
                "\"task.sl_guess\": 0.4,\n   \"contact.mu_static\": 0.65\n");
  ReplaceInFile(solution, "\"warm_start_from\": null",
                "\"warm_start_from\": \"A\"");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("<h2>Case A: T = 0.4 s, sl<sup>IG</sup> = 0.3 m, <span"),
            std::string::npos);
  EXPECT_NE(html.find("<h2>Case B: T = 0.5 s, sl<sup>IG</sup> = 0.4 m, "
                      "contact.mu_static = 0.65, <span"),
            std::string::npos);
  // The list of cases wraps between its links, as their headings wrap.
  EXPECT_NE(html.find("<nav>Cases: <a href=\"#case-A\">A</a>\n<a "
                      "href=\"#case-B\">B</a>\n</nav>"),
            std::string::npos);
  // Its column heading may wrap at the dots.
  EXPECT_NE(html.find("<th class=\"swept\">contact.<wbr>mu_static</th>"),
            std::string::npos);
  EXPECT_NE(html.find("<p class=\"meta\">Warm-started from <a "
                      "href=\"#case-A\">A</a>. Model seed_biped"),
            std::string::npos);
  EXPECT_EQ(Count(html, "Warm-started from"), 1);

  // A boolean key's values are written as 1 and 0 in the summaries, and
  // shown as the config writes them.
  ReplaceInFile(solution, "\"contact.mu_static\": 0.65\n",
                "\"task.soft_landing\": 1\n");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string boolean = ReadText(dir + "/report.html");
  EXPECT_NE(boolean.find("sl<sup>IG</sup> = 0.4 m, task.soft_landing = true, "
                         "<span"),
            std::string::npos);
  EXPECT_EQ(boolean.find("task.soft_landing = 1"), std::string::npos);

  // Keys with units show them, in the column heading and the case's.
  ReplaceInFile(solution, "\"task.soft_landing\": 1\n",
                "\"model.links.left_shank.mass\": 4,\n   "
                "\"model.gravity\": 9.7\n");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string units = ReadText(dir + "/report.html");
  EXPECT_NE(units.find("<th class=\"swept\">model.<wbr>links.<wbr>left_shank."
                       "<wbr>mass (kg)</th><th class=\"swept\">model.<wbr>"
                       "gravity (m/s<sup>2</sup>)</th>"),
            std::string::npos);
  EXPECT_NE(units.find("sl<sup>IG</sup> = 0.4 m, model.links.left_shank.mass = "
                       "4 kg, model.gravity = 9.7 m/s<sup>2</sup>, <span"),
            std::string::npos);

  // Without results, a case's swept values are not known: "?", not the
  // "–" of a key it does not set.
  fs::remove(dir + "/cases/A/solution.json");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string without = ReadText(dir + "/report.html");
  EXPECT_NE(without.find("<td class=\"id\">A</td><td title=\"not known "
                         "without results\">?</td>"),
            std::string::npos);
}

// A case whose solution.json was solved from another config than the one
// study.json lists for it (a shard's folder that an earlier run of another
// config left, say) is not shown as a result: in another shard when the
// folder's run did not solve it, else a broken case.
TEST(ReportTest, ResultsOfAnotherConfigAreNoResults) {
  const std::string dir = FixtureCopy("foreign_config");
  ReplaceInFile(dir + "/study.json", "  \"shard_cases\"",
                "  \"case_fingerprints\": [\"0123456789abcdef\", "
                "\"ffffffffffffffff\"],\n  \"shard_cases\"");
  ReportOutcome outcome;
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0].rfind("case B: results of another config", 0),
            0u)
      << outcome.warnings[0];
  EXPECT_EQ(outcome.num_cases_drawn, 1);
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_EQ(html.find("id=\"case-B\""), std::string::npos);
  ReplaceInFile(dir + "/study.json",
                "\"shard_cases\": [\n    \"A\",\n    \"B\"",
                "\"shard_cases\": [\n    \"A\"");
  ASSERT_TRUE(WriteStudyReport(dir, ReportOptions(), &outcome, &error))
      << error;
  ASSERT_EQ(outcome.warnings.size(), 1u);
  EXPECT_EQ(outcome.warnings[0],
            "case B: in another shard of the study (walkopt merge)");
}

// A choice key whose value differs between the cases (set by a case entry,
// without a column in the summaries) is swept too: a column and a heading
// with the value each case's config has; one they share is not.
TEST(ReportTest, ChoicesThatDifferBetweenCasesAreSwept) {
  const std::string dir = FixtureCopy("choices");
  ReplaceInFile(dir + "/cases/B/solution.json",
                "\"solver\": {\n   \"backend\": \"sqp\"",
                "\"solver\": {\n   \"backend\": \"ipopt\"");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("<th class=\"swept\">solver.<wbr>backend</th>"),
            std::string::npos);
  EXPECT_EQ(html.find("solver.<wbr>hessian"), std::string::npos);
  EXPECT_NE(html.find("<td>sqp</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>ipopt</td>"), std::string::npos);
  EXPECT_NE(html.find("sl<sup>IG</sup> = 0.4 m, solver.backend = ipopt, <span"),
            std::string::npos);
  EXPECT_NE(html.find("sl<sup>IG</sup> = 0.3 m, solver.backend = sqp, <span"),
            std::string::npos);
  // Two models of one name: their links tell them apart.
  EXPECT_EQ(html.find("model.<wbr>links"), std::string::npos);
  ReplaceAllInFile(dir + "/cases/B/solution.json", "\"left_shank\"",
                   "\"left_foot\"");
  for (const char* csv : {"/cases/B/trajectory.csv", "/cases/B/nodes.csv"})
    ReplaceAllInFile(dir + csv, "_left_shank", "_left_foot");
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string renamed = ReadText(dir + "/report.html");
  EXPECT_NE(renamed.find("<th class=\"swept\">model.<wbr>links</th>"),
            std::string::npos);
  EXPECT_NE(renamed.find("model.links = right_shank, right_thigh, "
                         "left_thigh, left_foot, <span"),
            std::string::npos);
}

// A case is compared with the seed's Table 1 only as the seed's biped at
// the seed's period for its id, as its config.yaml says: a study's own A,
// B and C are not the seed's, and neither is a case of another shard.
TEST(ReportTest, OnlyTheSeedsCasesAreComparedWithTheSeed) {
  const std::string dir = FixtureCopy("not_seed");
  ReplaceAllInFile(dir + "/cases/B/solution.json", "\"period\": 0.5,",
                   "\"period\": 0.55,");
  ReplaceInFile(dir + "/study.json",
                "\"A\",\n    \"B\"\n  ],\n  \"shard_cases\"",
                "\"A\",\n    \"B\",\n    \"C\"\n  ],\n  \"shard_cases\"");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("A (seed)"), std::string::npos);
  EXPECT_NE(html.find(">0.304</td>"), std::string::npos);
  EXPECT_EQ(html.find("B (seed)"), std::string::npos);
  EXPECT_EQ(html.find(">0.355</td>"), std::string::npos);
  EXPECT_EQ(html.find(">0.336</td>"), std::string::npos);  // C's, elsewhere

  // Another setting of the task or the contact, or another guess, poses
  // another problem than the seed's A.
  const std::string config = dir + "/cases/A/config.yaml";
  const std::string seeds = ReadText(config);
  for (const auto& [from, to] :
       std::vector<std::pair<std::string, std::string>>{
           {"min_speed: 0.5", "min_speed: 0.7"},
           {"sl_guess: 0.3", "sl_guess: 0.35"},
           {"cases:", "contact:\n  mu_static: 1.0\ncases:"},
           {"min_speed: 0.5", "min_speed: 0.5\n  num_nodes: 31"}}) {
    std::ofstream(config) << seeds;
    ReplaceInFile(config, from, to);
    EXPECT_NO_THROW(LoadStudy(config, {})) << to;  // refused for its values
    ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
    EXPECT_EQ(ReadText(dir + "/report.html").find("(seed)"), std::string::npos)
        << to;
  }
  std::ofstream(config) << seeds;

  // Another gravity makes another model, whatever its name.
  std::ofstream(dir + "/cases/A/config.yaml", std::ios::app)
      << "model:\n  gravity: 3\n";
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  html = ReadText(dir + "/report.html");
  EXPECT_EQ(html.find("(seed)"), std::string::npos);
  EXPECT_EQ(html.find("Against the seed's Table 1"), std::string::npos);
}

// A model whose link names give no side takes its legs' colours from its
// structure: of each mirror pair, the link nearer P0 is the stance leg's.
TEST(ReportTest, LegsWithoutSideNamesTakeTheirColoursFromTheMirrors) {
  const std::string dir = FixtureCopy("unnamed_legs");
  for (const char* file : {"solution.json", "trajectory.csv", "nodes.csv"}) {
    const std::string path = dir + "/cases/A/" + file;
    for (const auto& [from, to] :
         std::vector<std::pair<const char*, const char*>>{
             {"right_shank", "sa"},
             {"right_thigh", "ta"},
             {"left_thigh", "tb"},
             {"left_shank", "sb"}}) {
      ReplaceAllInFile(path, from, to);
    }
  }
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("stance leg, links 0-1, stance-foot reactions"),
            std::string::npos);
  EXPECT_NE(html.find("swing leg, links 2-3, swing-foot reactions"),
            std::string::npos);
  const std::string svg = Figure(dir, "A", "joint_angles");
  EXPECT_EQ(svg.find("stroke=\"#555555\""), std::string::npos);
  EXPECT_NE(svg.find(std::string("stroke=\"") + kRightColour),
            std::string::npos);
  EXPECT_NE(svg.find(std::string("stroke=\"") + kLeftColour),
            std::string::npos);
}

// Symbols are set alike in the figures and the page (subscripts, no raw
// "t_c"), a zero is never signed, and figures of merit have three
// significant figures whatever their size.
TEST(ReportTest, TypographyIsConsistent) {
  const std::string dir = FixtureCopy("typography");
  const std::string solution = dir + "/cases/A/solution.json";
  ReplaceInFile(solution, "\"friction_cone\": 0,", "\"friction_cone\": -0.0,");
  ReplaceAllInFile(solution, "\"cot\": 0.641895", "\"cot\": 0.0396");
  ReplaceAllInFile(solution, "\"f0\": 1.92547", "\"f0\": 0.04");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("<dt>friction_cone</dt><dd>0.0e+00</dd>"),
            std::string::npos);
  EXPECT_EQ(html.find("-0.0e+00"), std::string::npos);
  EXPECT_NE(html.find("<td>0.0400</td><td>0.0396</td>"), std::string::npos);
  EXPECT_NE(html.find("f<sub>0</sub> = 0.0400, COT = 0.0396."),
            std::string::npos);
  EXPECT_NE(html.find("<td>0.145</td>"), std::string::npos);  // the seed's f0
  EXPECT_NE(html.find("ground reaction torque \u03c4<sub>3F</sub>"),
            std::string::npos);
  // What a reader sees; an SVG's <title> (a tooltip) is plain text.
  std::vector<std::string> texts = {WithoutTitles(html)};
  for (const char* id : {"A", "B"}) {
    for (const char* name : kFigureNames) {
      texts.push_back(WithoutTitles(Figure(dir, id, name)));
    }
  }
  for (const std::string& text : texts) {
    for (const char* raw : {"t_c", "\u03bb_y", "\u03bb_x", "P_k", "tau_3F",
                            "tau_i", "q_i", "\u2082", "\u2084", "_{", "^{"}) {
      EXPECT_EQ(text.find(raw), std::string::npos) << raw;
    }
  }
  const std::string grf = Figure(dir, "A", "grf");
  for (const char* label : {"right normal \u03c42F", "left normal \u03bby",
                            "left tangential \u03bbx"}) {
    EXPECT_TRUE(HasText(grf, label)) << label;
  }
  // Dots where lambda is a decision variable, nodes 1 .. N-1, for both
  // components, and one in the legend.
  size_t dots = 0;
  for (size_t at = grf.find("<circle"); at != std::string::npos;
       at = grf.find("<circle", at + 1)) {
    ++dots;
  }
  EXPECT_EQ(dots, 2 * (19 - 1) + 1u);
}

std::vector<std::string> MarkerTexts(const std::string& svg) {
  std::vector<std::string> texts;
  for (const Label& l : Labels(svg, "marker-label")) texts.push_back(l.text);
  return texts;
}

// A grid-sequenced case's markers name each solve's grid, a raised
// complementarity penalty is named, and (a, b) only where a stage starts.
TEST(ReportTest, ConvergenceMarkersNameGridsAndPenalties) {
  CaseReportData data;
  data.converged = true;
  data.stages.resize(3);
  for (ReportStage& stage : data.stages) {
    stage.contact_sharpness = 1e5;
    stage.sliding_sharpness = 100;
    stage.complementarity_penalty = 1e3;
    stage.num_nodes = 19;
    stage.num_iterations = 1;
    stage.iterations.push_back({0, 1.0, 1e-2, 1.0});
    stage.iterations.push_back({1, 0.5, 1e-6, 1e-3});
  }
  data.stages[1].num_nodes = data.stages[2].num_nodes = 50;
  data.stages[2].restart = 1;
  EXPECT_EQ(MarkerTexts(ConvergenceFigure(data, "c")),
            (std::vector<std::string>{"stage 1, N = 19: a = 1e+05, b = 100",
                                      "stage 1, N = 50",
                                      "stage 1, N = 50, restart 1"}));
  for (ReportStage& stage : data.stages) stage.num_nodes = 19;
  data.stages[1].complementarity_penalty = 1e4;
  data.stages[2].complementarity_penalty = 1e4;
  EXPECT_EQ(MarkerTexts(ConvergenceFigure(data, "c")),
            (std::vector<std::string>{"stage 1: a = 1e+05, b = 100",
                                      "stage 1, \u03c0 = 1e+04",
                                      "stage 1, \u03c0 = 1e+04, restart 1"}));
}

// Solves that all ended at their start (a time limit): one marker and a
// title that says so, not a stack of labels over one point.
TEST(ReportTest, ConvergenceWithoutIterationsSaysSo) {
  CaseReportData data;
  data.stages.resize(3);
  for (size_t s = 0; s < data.stages.size(); ++s) {
    data.stages[s].contact_sharpness = 1e3 * (s + 1);
    data.stages[s].sliding_sharpness = 20;
    data.stages[s].iterations.push_back({0, 1.0, 1e-2, 1.0});
  }
  const std::string svg = ConvergenceFigure(data, "c");
  EXPECT_EQ(MarkerTexts(svg),
            (std::vector<std::string>{"stage 1: a = 1e+03, b = 20"}));
  EXPECT_NE(svg.find("no iterations (not converged)"), std::string::npos);
  data.stages[1].num_iterations = 2;
  data.stages[1].iterations.push_back({1, 0.5, 1e-3, 1e-1});
  data.stages[1].iterations.push_back({2, 0.4, 1e-4, 1e-2});
  EXPECT_EQ(MarkerTexts(ConvergenceFigure(data, "c")).size(), 3u);
}

// The fixture's case B restarted its last stage twice: "stage 3, restart
// k", three stages counted, and one x per iteration as the summary counts
// them (a solve's iteration 0 where the solve before ended).
TEST(ReportTest, ConvergenceNamesRestartsAndCountsIterationsOnce) {
  const std::string dir = FixtureCopy("restarts");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(dir, &error)) << error;
  const std::string svg = Figure(dir, "B", "convergence");
  EXPECT_EQ(MarkerTexts(svg),
            (std::vector<std::string>{
                "stage 1: a = 1e+03, b = 20", "stage 2: a = 1e+04, b = 44.7",
                "stage 3: a = 1e+05, b = 100", "stage 3, restart 1",
                "stage 3, restart 2"}));
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("; 24 iterations in 3 continuation stages and 2 "
                      "restarts; "),
            std::string::npos);
  EXPECT_NE(html.find("; 18 iterations in 3 continuation stages; "),
            std::string::npos);
  const std::vector<double> box = ClipBox(svg);
  const std::vector<std::pair<double, double>> objective = Polyline(svg, 0);
  ASSERT_EQ(objective.size(), 24u + 5u);  // 0..n of each solve
  EXPECT_NEAR(objective.front().first, box[0], 0.01);
  EXPECT_NEAR(objective.back().first, box[0] + box[2], 0.01);
  // Solves of 11, 6, 2, 2 and 3 iterations: each starts where one ended.
  for (size_t start : {12u, 19u, 22u, 25u}) {
    EXPECT_DOUBLE_EQ(objective[start].first, objective[start - 1].first)
        << start;
  }
}

// The audit's run: Table 1's case A with every solve capped at 3
// iterations fails, its last stage restarted twice.
// A solve of a few iterations: the iteration axis still has ticks on
// whole iterations, out to 10.
TEST(ReportTest, ConvergenceOfAShortSolveTicksWholeIterations) {
  const std::string dir =
      SolvedFolder("short", "table1.yaml",
                   {"solver.max_iterations=2", "continuation.stages=1",
                    "continuation.restarts=0"},
                   1);
  const std::string texts = "\n" + Texts(Figure(dir, "A", "convergence"));
  EXPECT_NE(texts.find("\n10\n"), std::string::npos) << texts;
  EXPECT_NE(texts.find("\n1\n"), std::string::npos) << texts;
  EXPECT_EQ(texts.find("\n0.5\n"), std::string::npos) << texts;
}

TEST(ReportTest, ConvergenceOfARealFailedSolve) {
  const std::string dir =
      SolvedFolder("restarts", "table1.yaml", {"solver.max_iterations=3"}, 1);
  const std::string svg = Figure(dir, "A", "convergence");
  const std::vector<std::string> labels = MarkerTexts(svg);
  ASSERT_EQ(labels.size(), 5u);
  EXPECT_EQ(labels[3], "stage 3, restart 1");
  EXPECT_EQ(labels[4], "stage 3, restart 2");
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("; 15 iterations in 3 continuation stages and 2 "
                      "restarts; "),
            std::string::npos);
  EXPECT_NE(html.find("<b>0 of 1 case converged.</b>"), std::string::npos);
  const std::vector<double> box = ClipBox(svg);
  const std::vector<std::pair<double, double>> objective = Polyline(svg, 0);
  ASSERT_EQ(objective.size(), 15u + 5u);
  EXPECT_NEAR(objective.back().first, box[0] + box[2], 0.01);
}

// A case whose input the solve refused has no motion: the report names the
// outcome and its reason instead of a missing-file complaint. (The config
// loader refuses such a step; a program can still build one.)
TEST(ReportTest, ACaseWithoutASolutionGivesItsReason) {
  const std::string dir = SolvedFolder(
      "invalid", "table1.yaml", {}, 1,
      [](Study* study) { study->cases[0].options.task.min_speed = 5.0; });
  const std::string html = ReadText(dir + "/report.html");
  EXPECT_NE(html.find("no solution: invalid_input (task.min_speed: the "
                      "guessed half step "
                      "max(task.sl_guess, task.min_speed * task.period) = 2 "
                      "m is too long for the model&#39;s legs"),
            std::string::npos)
      << html.substr(0, 2000);
  EXPECT_EQ(html.find("time samples"), std::string::npos);
}

// The five-link biped, solved for real (capped: the labels do not depend
// on convergence): colours, legends and points follow its links, not the
// four-link layout.
TEST(ReportTest, FiveLinkLabelsComeFromTheModel) {
  const std::string dir = SolvedFolder("five_link", "five_link.yaml",
                                       {"solver.max_iterations=5"}, 1);
  const std::string html = ReadText(dir + "/report.html");
  for (const char* key :
       {"</span>right (stance) leg, links 0-1, stance-foot reactions",
        "</span>trunk, link 2<span", "</span>left (swing) leg, links 3-4, "}) {
    EXPECT_NE(html.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(html.find("links 2-3"), std::string::npos);
  EXPECT_NE(html.find("P<sub>5</sub> the swing foot (the end of left_shank)"),
            std::string::npos);
  for (const char* name : {"snapshots", "animation"}) {
    const std::string svg = Figure(dir, "T0.4", name);
    for (const char* label : {"right leg (stance)", "trunk", "left leg (swing)",
                              "swing-foot path (P5)"}) {
      EXPECT_TRUE(HasText(svg, label)) << name << ": " << label;
    }
    EXPECT_FALSE(HasText(svg, "swing-foot path (P4)")) << name;
  }
  const std::string angles = Figure(dir, "T0.4", "joint_angles");
  for (const char* label : {"right_thigh (P1)", "trunk (P2)", "left_thigh (P2)",
                            "left_shank (P4)"}) {
    EXPECT_TRUE(HasText(angles, label)) << label;
  }
  EXPECT_TRUE(HasText(Figure(dir, "T0.4", "clearance"), "swing foot y5(t)"));
}

// The energy figure marks the level the next step starts from: a gap at T
// with the seed's free landing, none when the foot lands at rest.
TEST(ReportTest, TheEnergyFigureShowsTheLandingJump) {
  const std::string dir =
      SolvedFolder("energy", "soft_landing.yaml", {}, 6, [](Study* study) {
        study->cases = {study->cases[0], study->cases[3]};  // A and A_soft
      });
  double gap[2] = {};
  for (int k = 0; k < 2; ++k) {
    const std::string svg = Figure(dir, k == 0 ? "A" : "A_soft", "energy");
    ASSERT_FALSE(svg.empty());
    EXPECT_TRUE(HasText(svg, "kinetic energy"));
    EXPECT_TRUE(HasText(svg, "at 0, where the next step starts"));
    const auto curve = Polyline(svg, 0), start_level = Polyline(svg, 1);
    ASSERT_GE(curve.size(), 2u);
    ASSERT_EQ(start_level.size(), 2u);
    EXPECT_NEAR(curve.front().second, start_level.front().second, 0.05);
    gap[k] = std::abs(curve.back().second - start_level.back().second);
  }
  EXPECT_GT(gap[0], 5.0);   // pixels: 0.60 J on a range of a few J
  EXPECT_LT(gap[1], 0.05);  // at rest: none
  // Results of a version without the column keep the other figures.
  const std::string fixture = FixtureCopy("no_energy");
  std::string error;
  ASSERT_TRUE(WriteStudyReport(fixture, &error)) << error;
  EXPECT_TRUE(Figure(fixture, "A", "energy").empty());
  EXPECT_FALSE(Figure(fixture, "A", "clearance").empty());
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
            "1 case beyond the first 1 is not drawn in this page: its "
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

TEST(BrowserTest, SelfCheckReportsOverlappingLabels) {
  // Measured with the browser's fonts: a label put on another is caught.
  const std::string page =
      BrowserReport(::testing::TempDir() + "/report_test_browser_overlap");
  std::string html = ReadText(page);
  const size_t at = html.find("<text class=\"marker-label\"");
  ASSERT_NE(at, std::string::npos);
  const std::string label = html.substr(at, html.find("</text>", at) + 7 - at);
  html.insert(at, label);
  WriteText(page, html);
  const BrowserRun run = RunChromium("overlap", "--dump-dom", page);
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string check = Attribute(run.out, "data-report-check");
  EXPECT_EQ(check.rfind("fail: overlapping labels in A-", 0), 0u) << check;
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
