// report.html: the study table, the comparison with the seed's Table 1 and
// every case's figures, assembled from the results folder's files.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "number_format.h"
#include "report_data.h"
#include "report_figures.h"
#include "stick_figure.h"
#include "svg_plot.h"
#include "walkopt/report.h"
#include "walkopt/version.h"

namespace walkopt {

namespace fs = std::filesystem;

namespace {

// Above this distance (m) the recomputed stick figure is not the written
// motion.
constexpr double kTipTolerance = 1e-3;

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

std::string Format(const char* format, double value) {
  if (!std::isfinite(value)) return "\u2013";
  return FormatPrintf(format, value);
}

// A temporary in the same folder, then a rename: a reader never sees half a
// report. The name matches what RunFolder::Prepare() cleans up.
bool WriteFileAtomically(const std::string& path, const std::string& text,
                         std::string* error) {
  const fs::path target(path);
  const fs::path temporary =
      target.parent_path() /
      ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      return Fail(error, "cannot write '" + temporary.string() + "'");
    }
  }
  std::error_code code;
  fs::rename(temporary, target, code);
  if (code) {
    fs::remove(temporary, code);
    return Fail(error, "cannot write '" + path + "': " + code.message());
  }
  return true;
}

// --- The seed's Table 1 (contact-prediction-walking, section 4).

struct SeedRow {
  double sl, tc_percent, speed, f0, cot;
};

const std::map<std::string, SeedRow>& SeedTable1() {
  static const std::map<std::string, SeedRow>* rows =
      new std::map<std::string, SeedRow>{
          {"A", {0.304, 77.8, 0.76, 1.45e-1, 0.338}},
          {"B", {0.355, 72.2, 0.71, 8.99e-2, 0.246}},
          {"C", {0.336, 72.2, 0.56, 7.53e-2, 0.198}},
      };
  return *rows;
}

bool IsTable1Study(const StudyReportData& study) {
  if (study.name == "table1") return true;
  int matches = 0;
  for (const CaseReportData& c : study.cases) {
    matches += SeedTable1().count(c.id) > 0;
  }
  return matches > 0 && matches == static_cast<int>(study.cases.size());
}

// --- Page parts.

const char kStyle[] = R"(<style>
body{font-family:Helvetica,Arial,sans-serif;color:#222;margin:0;background:#fafafa}
main{max-width:1220px;margin:0 auto;padding:16px 20px 40px;background:#fff}
h1{font-size:24px;margin:8px 0 4px}h2{font-size:19px;margin:28px 0 6px;border-bottom:2px solid #ddd;padding-bottom:4px}
h3{font-size:15px;margin:14px 0 6px}p{margin:4px 0 8px;line-height:1.4}
.meta{color:#555;font-size:13px}
table{border-collapse:collapse;font-size:13px;margin:6px 0 12px;display:block;max-width:100%;overflow-x:auto}
th,td{border:1px solid #d0d0d0;padding:3px 8px;text-align:right;white-space:nowrap}
th{background:#f0f0f0}td.id,th.id{text-align:left}
.ok{color:#1a7f37;font-weight:bold}.fail{color:#c62828;font-weight:bold}
.seed{color:#666}.note{background:#fff8e1;border:1px solid #f0d080;padding:6px 10px;font-size:13px}
.key{font-size:13px}.swatch{display:inline-block;width:22px;height:4px;vertical-align:middle;margin:0 4px 0 10px}
.figures{display:grid;grid-template-columns:repeat(2,minmax(0,1fr));gap:14px 18px}
.figures figure{margin:0}.figures figure.wide{grid-column:1/-1}
@media (max-width:900px){.figures{grid-template-columns:minmax(0,1fr)}main{padding:10px 8px 30px}}
.figures svg{width:100%;height:auto;display:block;border:1px solid #eee}
figcaption{font-size:12px;color:#555;margin-top:3px}
button{font-size:13px;margin:4px 6px 0 0;padding:2px 10px}
nav a{margin-right:10px}
</style>
)";

// Runs first: any script error on the page is recorded for the check below.
const char kErrorTrap[] = R"(<script>
window.reportErrors=[];
window.addEventListener('error',function(e){window.reportErrors.push(String(e.message));});
</script>
)";

// Play/pause of the SMIL animations, and a self-check that the browser test
// reads back from the DOM: every figure laid out with a non-empty box and no
// script error.
const char kScript[] = R"(<script>
(function(){
  var buttons=document.querySelectorAll('button[data-target]');
  for(var i=0;i<buttons.length;i++){(function(b){
    b.addEventListener('click',function(){
      var svg=document.getElementById(b.getAttribute('data-target'));
      if(b.getAttribute('data-action')==='restart'){svg.setCurrentTime(0);return;}
      if(svg.animationsPaused()){svg.unpauseAnimations();b.textContent='Pause';}
      else{svg.pauseAnimations();b.textContent='Play';}
    });})(buttons[i]);}
  var figures=document.querySelectorAll('svg.figure'),bad=[];
  for(var k=0;k<figures.length;k++){
    var f=figures[k],r=f.getBoundingClientRect(),b=f.getBBox();
    var drawn=f.querySelectorAll('polyline,circle').length;
    if(!(r.width>0&&r.height>0&&b.width>0&&b.height>0&&drawn>0))bad.push(f.id);
  }
  var problems=window.reportErrors.concat(bad.map(function(id){return 'empty figure '+id;}));
  document.body.setAttribute('data-figures',String(figures.length));
  document.body.setAttribute('data-report-check',problems.length?'fail: '+problems.join('; '):'ok');
})();
</script>
)";

std::string StatusCell(const CaseReportData& c) {
  if (!c.available)
    return "<td class=\"id fail\">" + XmlEscape(c.problem) + "</td>";
  return std::string("<td class=\"id ") + (c.converged ? "ok" : "fail") +
         "\">" + XmlEscape(c.status) + "</td>";
}

std::vector<std::string> SweptKeys(const StudyReportData& study) {
  std::vector<std::string> keys;
  for (const CaseReportData& c : study.cases) {
    for (const auto& swept : c.swept) {
      if (swept.first == "task.period" || swept.first == "task.sl_guess")
        continue;
      bool known = false;
      for (const std::string& k : keys) known = known || k == swept.first;
      if (!known) keys.push_back(swept.first);
    }
  }
  return keys;
}

std::string SummaryTable(const StudyReportData& study, bool table1,
                         const std::set<std::string>& inline_cases) {
  const std::vector<std::string> swept = SweptKeys(study);
  std::string out = "<table class=\"summary\">\n<tr><th class=\"id\">case</th>";
  for (const std::string& key : swept) out += "<th>" + XmlEscape(key) + "</th>";
  out +=
      "<th>T (s)</th><th>sl<sup>IG</sup> (m)</th><th>sl<sup>LB</sup> "
      "(m)</th><th>sl (m)</th><th>t<sub>c</sub> (s)</th><th>t<sub>c</sub> "
      "(% T)</th><th>v (m/s)</th><th>f<sub>0</sub></th><th>COT</th>"
      "<th class=\"id\">status</th><th>iterations</th><th>max "
      "violation</th></tr>\n";
  for (const CaseReportData& c : study.cases) {
    out += "<tr><td class=\"id\">";
    if (!c.available) {
      out += XmlEscape(c.id);
    } else if (inline_cases.count(c.id)) {
      out += "<a href=\"#case-" + XmlEscape(c.id) + "\">" + XmlEscape(c.id) +
             "</a>";
    } else {
      out += "<a href=\"cases/" + XmlEscape(c.id) + "/figures/\">" +
             XmlEscape(c.id) + "</a>";
    }
    out += "</td>";
    for (const std::string& key : swept) {
      double value = std::nan("");
      for (const auto& s : c.swept) {
        if (s.first == key) value = s.second;
      }
      out += "<td>" + Format("%.4g", value) + "</td>";
    }
    if (!c.available) {
      out += "<td colspan=\"9\"></td>" + StatusCell(c) +
             "<td></td><td></td></tr>\n";
      continue;
    }
    out += "<td>" + Format("%.3g", c.period) + "</td><td>" +
           Format("%.3g", c.sl_guess) + "</td><td>" +
           Format("%.3g", c.sl_lower) + "</td><td>" + Format("%.3f", c.sl) +
           "</td><td>" + Format("%.3f", c.tc) + "</td><td>" +
           Format("%.1f", c.tc_percent) + "</td><td>" +
           Format("%.2f", c.speed) + "</td><td>" + Format("%.3g", c.f0) +
           "</td><td>" + Format("%.3f", c.cot) + "</td>" + StatusCell(c) +
           "<td>" + std::to_string(c.iterations) + "</td><td>" +
           Format("%.1e", c.max_violation) + "</td></tr>\n";
    if (table1 && SeedTable1().count(c.id)) {
      const SeedRow& s = SeedTable1().at(c.id);
      out += "<tr class=\"seed\"><td class=\"id\">" + XmlEscape(c.id) +
             " (seed)</td>";
      for (size_t k = 0; k < swept.size(); ++k) out += "<td></td>";
      out += "<td></td><td></td><td></td><td>" + Format("%.3f", s.sl) +
             "</td><td></td><td>" + Format("%.1f", s.tc_percent) + "</td><td>" +
             Format("%.2f", s.speed) + "</td><td>" + Format("%.3g", s.f0) +
             "</td><td>" + Format("%.3f", s.cot) +
             "</td><td class=\"id\">published</td><td></td><td></td></tr>\n";
    }
  }
  return out + "</table>\n";
}

// The seed's layout: one column pair (ours, seed) per case, one row per
// figure of merit.
std::string Table1Comparison(const StudyReportData& study) {
  std::vector<const CaseReportData*> cases;
  for (const CaseReportData& c : study.cases) {
    if (SeedTable1().count(c.id)) cases.push_back(&c);
  }
  if (cases.empty()) return "";
  std::string out =
      "<h3>Against the seed's Table 1</h3>\n<p class=\"meta\">The seed's "
      "biped parameters are not published, so absolute numbers are not "
      "expected to match; compare the trends (docs/formulation.md).</p>\n"
      "<table class=\"table1\">\n<tr><th class=\"id\"></th>";
  for (const CaseReportData* c : cases) {
    out += "<th colspan=\"2\">(" + XmlEscape(c->id) +
           ") T = " + Format("%.3g", c->available ? c->period : std::nan("")) +
           " s</th>";
  }
  out += "</tr>\n<tr><th class=\"id\"></th>";
  for (size_t k = 0; k < cases.size(); ++k) {
    out += "<th>walkopt</th><th class=\"seed\">seed</th>";
  }
  out += "</tr>\n";
  struct Metric {
    const char* name;
    const char* format;
    double CaseReportData::*ours;
    double SeedRow::*seed;
  };
  const Metric metrics[] = {
      {"sl (m)", "%.3f", &CaseReportData::sl, &SeedRow::sl},
      {"t<sub>c</sub> (% T)", "%.1f", &CaseReportData::tc_percent,
       &SeedRow::tc_percent},
      {"v (m/s)", "%.2f", &CaseReportData::speed, &SeedRow::speed},
      {"f<sub>0</sub>", "%.3g", &CaseReportData::f0, &SeedRow::f0},
      {"COT", "%.3f", &CaseReportData::cot, &SeedRow::cot},
  };
  for (const Metric& m : metrics) {
    out += std::string("<tr><td class=\"id\">") + m.name + "</td>";
    for (const CaseReportData* c : cases) {
      const SeedRow& s = SeedTable1().at(c->id);
      out += "<td>" +
             Format(m.format, c->available ? c->*m.ours : std::nan("")) +
             "</td><td class=\"seed\">" + Format(m.format, s.*m.seed) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</table>\n";
}

std::string ColourKey() {
  return "<p class=\"key\">Colours in every figure:"
         "<span class=\"swatch\" style=\"background:#1f5fbf\"></span>right "
         "(stance) leg, links 0-1, stance-foot reactions "
         "\u03c4<sub>F</sub>"
         "<span class=\"swatch\" style=\"background:#e0560b\"></span>left "
         "(swing) leg, links 2-3, swing-foot reactions \u03bb"
         "<span class=\"swatch\" style=\"background:#8a2be2\"></span>predicted "
         "contact time t<sub>c</sub>.</p>\n";
}

std::string ViolationTable(const CaseReportData& c) {
  if (c.violations.empty()) return "";
  std::string out = "<table class=\"violations\"><tr>";
  for (const auto& v : c.violations)
    out += "<th>" + XmlEscape(v.first) + "</th>";
  out += "</tr><tr>";
  for (const auto& v : c.violations)
    out += "<td>" + Format("%.1e", v.second) + "</td>";
  return out + "</tr></table>\n";
}

std::string CaseSection(const CaseReportData& c,
                        const std::vector<ReportFigure>& figures,
                        const std::vector<std::string>& notes) {
  const std::string id = XmlEscape(c.id);
  std::string out = "<section class=\"case\" id=\"case-" + id +
                    "\">\n<h2>Case " + id +
                    ": T = " + Format("%.3g", c.period) + " s, <span class=\"" +
                    (c.converged ? "ok" : "fail") + "\">" +
                    XmlEscape(c.status) + "</span></h2>\n";
  out += "<p>sl = " + Format("%.3f", c.sl) + " m (IG " +
         Format("%.3g", c.sl_guess) + " m, LB " + Format("%.3g", c.sl_lower) +
         " m), v = " + Format("%.2f", c.speed) +
         " m/s, t<sub>c</sub> = " + Format("%.3f", c.tc) + " s (" +
         Format("%.1f", c.tc_percent) +
         " % T), f<sub>0</sub> = " + Format("%.3g", c.f0) +
         ", COT = " + Format("%.3f", c.cot) + ".</p>\n";
  out +=
      "<p class=\"meta\">Model " + XmlEscape(c.model_name) + ", total mass " +
      Format("%.4g", c.total_mass) + " kg; " + std::to_string(c.iterations) +
      " iterations in " + std::to_string(c.stages.size()) +
      " continuation stages; max violation " + Format("%.1e", c.max_violation) +
      ". Solver: " + XmlEscape(c.message) + ". Files: <a href=\"cases/" + id +
      "/solution.json\">solution.json</a>, <a href=\"cases/" + id +
      "/trajectory.csv\">trajectory.csv</a>, <a href=\"cases/" + id +
      "/nodes.csv\">nodes.csv</a>, <a href=\"cases/" + id +
      "/solver.log\">solver.log</a>.</p>\n";
  out += ViolationTable(c);
  for (const std::string& note : notes) {
    out += "<p class=\"note\">" + XmlEscape(note) + "</p>\n";
  }
  out += "<div class=\"figures\">\n";
  for (const ReportFigure& f : figures) {
    const bool wide = f.name == "convergence";
    out += std::string("<figure") + (wide ? " class=\"wide\"" : "") + ">\n" +
           f.svg + "<figcaption>" + XmlEscape(f.caption) + " <a href=\"cases/" +
           id + "/figures/" + f.name + ".svg\">" + f.name + ".svg</a>";
    if (f.name == "animation") {
      out += "<br><button data-target=\"" + id +
             "-animation\">Pause</button><button data-target=\"" + id +
             "-animation\" data-action=\"restart\">Restart</button>";
    }
    out += "</figcaption>\n</figure>\n";
  }
  return out + "</div>\n</section>\n";
}

std::string Page(const StudyReportData& study, const std::string& body,
                 const std::vector<std::string>& warnings, int drawn) {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, "
      "initial-scale=1\">\n"
      "<title>walkopt report: " +
      XmlEscape(study.name) + "</title>\n" + kStyle + kErrorTrap +
      "</head>\n<body>\n<main>\n";
  out += "<h1>Study " + XmlEscape(study.name) + "</h1>\n<p class=\"meta\">" +
         std::to_string(study.cases.size()) + " cases, " +
         std::to_string(drawn) + " drawn below; config " +
         XmlEscape(study.source) +
         ". Written by walkopt " WALKOPT_VERSION_STRING
         " from this folder's files; regenerate with <code>walkopt report "
         "DIR</code>.</p>\n";
  if (!warnings.empty()) {
    out += "<div class=\"note\"><b>Notes</b><ul>\n";
    for (const std::string& w : warnings)
      out += "<li>" + XmlEscape(w) + "</li>\n";
    out += "</ul></div>\n";
  }
  return out + body + "</main>\n" + kScript + "</body>\n</html>\n";
}

}  // namespace

bool ReportOptions::IsValid(std::string* error) const {
  if (max_inline_cases < 0) return Fail(error, "max_inline_cases must be >= 0");
  if (num_snapshots < 2 || num_snapshots > 100) {
    return Fail(error, "num_snapshots must be in [2, 100]");
  }
  if (!(animation_seconds > 0.0) || !std::isfinite(animation_seconds) ||
      animation_seconds > 3600.0) {
    return Fail(error, "animation_seconds must be in (0, 3600]");
  }
  return true;
}

bool WriteStudyReport(const std::string& run_dir, const ReportOptions& options,
                      ReportOutcome* outcome, std::string* error) {
  if (!options.IsValid(error)) return false;
  ReportOutcome local;
  ReportOutcome& result = outcome != nullptr ? *outcome : local;
  result = ReportOutcome();
  StudyReportData study;
  if (!ReadStudyReportData(run_dir, &study, error)) return false;
  const bool table1 = IsTable1Study(study);
  std::set<std::string> inline_cases;
  int not_inline = 0;
  for (const CaseReportData& c : study.cases) {
    if (!c.available) continue;
    if (static_cast<int>(inline_cases.size()) < options.max_inline_cases) {
      inline_cases.insert(c.id);
    } else {
      ++not_inline;
    }
  }
  if (not_inline > 0) {
    result.warnings.push_back(
        std::to_string(not_inline) + " cases beyond the first " +
        std::to_string(options.max_inline_cases) +
        " are not drawn in this page" +
        (options.write_figure_files
             ? ": their figures are in cases/<id>/figures/"
             : ""));
  }

  std::string body =
      "<h2>Summary</h2>\n" + SummaryTable(study, table1, inline_cases);
  if (table1) body += Table1Comparison(study);
  body += ColourKey();
  std::string nav;
  for (const CaseReportData& c : study.cases) {
    if (!c.available) {
      result.warnings.push_back("case " + c.id + ": " + c.problem);
      continue;
    }
    std::vector<std::string> notes;
    const double mismatch = TipMismatch(c);
    if (mismatch > kTipTolerance) {
      notes.push_back(
          "The stick figure, recomputed from q and the link data of "
          "solution.json, misses the written swing-foot position (foot_x, "
          "foot_y) by up to " +
          Format("%.3g", mismatch) +
          " m: the link data do not describe the model that produced q (a "
          "link hanging from its parent's proximal joint needs "
          "attach_to_parent_proximal), or the files disagree.");
      result.warnings.push_back("case " + c.id + ": " + notes.back());
    }
    if (!options.write_figure_files && !inline_cases.count(c.id)) continue;
    const std::vector<ReportFigure> figures =
        CaseFigures(c, options.num_snapshots, options.animation_seconds);
    if (options.write_figure_files) {
      const fs::path dir = fs::path(run_dir) / "cases" / c.id / "figures";
      std::error_code code;
      fs::create_directories(dir, code);
      if (code) {
        return Fail(error, "cannot create folder '" + dir.string() +
                               "': " + code.message());
      }
      for (const ReportFigure& f : figures) {
        const std::string path = (dir / (f.name + ".svg")).string();
        if (!WriteFileAtomically(
                path, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + f.svg,
                error)) {
          return false;
        }
        result.figure_files.push_back(path);
      }
    }
    ++result.num_cases_drawn;
    if (!inline_cases.count(c.id)) continue;
    nav +=
        "<a href=\"#case-" + XmlEscape(c.id) + "\">" + XmlEscape(c.id) + "</a>";
    body += CaseSection(c, figures, notes);
    result.num_figures += static_cast<int>(figures.size());
    ++result.num_cases_inline;
  }
  if (!nav.empty()) body = "<nav>Cases: " + nav + "</nav>\n" + body;
  result.num_cases = static_cast<int>(study.cases.size());
  result.report_path = (fs::path(run_dir) / "report.html").string();
  return WriteFileAtomically(
      result.report_path,
      Page(study, body, result.warnings, result.num_cases_inline), error);
}

bool WriteStudyReport(const std::string& run_dir, std::string* error) {
  return WriteStudyReport(run_dir, ReportOptions(), nullptr, error);
}

}  // namespace walkopt
