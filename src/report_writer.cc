// report.html: the study table, the comparison with the seed's Table 1 and
// every case's figures, assembled from the results folder's files.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "number_format.h"
#include "option_keys.h"
#include "report_data.h"
#include "report_figures.h"
#include "report_style.h"
#include "stick_figure.h"
#include "svg_plot.h"
#include "walkopt/report.h"
#include "walkopt/results.h"
#include "walkopt/version.h"

namespace walkopt {

namespace fs = std::filesystem;

namespace {

// Above this distance (m) the recomputed stick figure is not the written
// motion.
constexpr double kTipTolerance = 1e-3;

// Below this depth (m) a dip of the swing foot under its clearance between
// the nodes is noted: the rows hold at the nodes only.
constexpr double kClearanceDipNoted = 1e-4;

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

// A zero that printf signs ("-0.0e+00", from -0 or a tiny negative) is
// written unsigned: a sign on nothing reads as a negative violation.
std::string Format(const char* format, double value) {
  if (!std::isfinite(value)) return "\u2013";
  std::string text = FormatPrintf(format, value);
  const std::string mantissa = text.substr(0, text.find_first_of("eE"));
  if (text[0] == '-' &&
      mantissa.find_first_of("123456789") == std::string::npos)
    text.erase(0, 1);
  return text;
}

// Three significant figures, trailing zeros kept (0.0396, 0.0400, 1.45,
// 145): figures of merit of different sizes read alike.
std::string Significant(double value) {
  std::string text = Format("%#.3g", value);
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

// Rich text (svg_plot.h) as HTML: the same symbols as in the figures.
std::string HtmlRichText(const std::string& text) {
  std::string out;
  for (const TextRun& run : ParseRichText(text)) {
    const char* tag = run.shift < 0 ? "sub" : run.shift > 0 ? "sup" : nullptr;
    out += tag == nullptr ? XmlEscape(run.text)
                          : std::string("<") + tag + ">" + XmlEscape(run.text) +
                                "</" + tag + ">";
  }
  return out;
}

// Through WriteFileAtomically: a reader never sees half a report, and the
// temporary's name is one RunFolder::Prepare() cleans up.
bool WriteReportFile(const std::string& path, const std::string& text,
                     std::string* error) {
  try {
    WriteFileAtomically(path, text);
    return true;
  } catch (const IoError& e) {
    return Fail(error, e.what());
  }
}

// --- The seed's Table 1 (contact-prediction-walking, section 4).

struct SeedRow {
  double period, sl_guess;  // T, s; sl_IG, m
  double sl, tc_percent, speed, f0, cot;
};

const std::map<std::string, SeedRow>& SeedTable1() {
  static const std::map<std::string, SeedRow>* rows =
      new std::map<std::string, SeedRow>{
          {"A", {0.4, 0.3, 0.304, 77.8, 0.76, 1.45e-1, 0.338}},
          {"B", {0.5, 0.4, 0.355, 72.2, 0.71, 8.99e-2, 0.246}},
          {"C", {0.6, 0.5, 0.336, 72.2, 0.56, 7.53e-2, 0.198}},
      };
  return *rows;
}

// The seed's row a case compares with: that of its id, when the case is
// the seed's problem at the period and guess of that row (its config.yaml
// says so).
const SeedRow* SeedRowFor(const CaseReportData& c) {
  const auto it = SeedTable1().find(c.id);
  if (it == SeedTable1().end() || !c.seed_problem) return nullptr;
  const SeedRow& row = it->second;
  const bool same_case = std::abs(c.period - row.period) < 1e-9 &&
                         std::abs(c.configured_sl_guess - row.sl_guess) < 1e-9;
  return same_case ? &row : nullptr;
}

// The deepest dip of the swing foot under its clearance profile over the
// samples of trajectory.csv, and when: NaN depth where it never dips.
struct ClearanceDip {
  double depth = std::nan("");  // m, > 0
  double t = std::nan("");
};

ClearanceDip DeepestClearanceDip(const CaseReportData& c) {
  const std::vector<double> t = c.trajectory.Column("t");
  const std::vector<double> y = c.trajectory.Column("foot_y");
  const std::vector<double> eps = c.trajectory.Column("clearance");
  ClearanceDip dip;
  for (size_t k = 0; k < t.size() && k < y.size() && k < eps.size(); ++k) {
    const double depth = eps[k] - y[k];
    if (depth > 0.0 && !(depth <= dip.depth)) dip = {depth, t[k]};
  }
  return dip;
}

std::string ClearanceDipNote(const CaseReportData& c) {
  const ClearanceDip dip = DeepestClearanceDip(c);
  if (!(dip.depth > kClearanceDipNoted)) return "";
  return "Between the nodes the swing foot dips up to " +
         Format("%.2g", 1e3 * dip.depth) +
         " mm below its clearance (at t = " + Format("%.3g", dip.t) +
         " s in trajectory.csv): the clearance row, like every row, holds at "
         "the nodes only (docs/formulation.md, \"Clearance\"); a finer grid "
         "(task.num_nodes) narrows the gaps.";
}

// The notes on a case's motion: a stick figure that misses the written
// foot (also a warning), a dip between the nodes; without readable CSVs,
// why its motion is not drawn.
std::vector<std::string> MotionNotes(const CaseReportData& c,
                                     std::vector<std::string>* warnings) {
  if (!c.drawable) {
    return {"The motion is not drawn: " + c.problem +
            ". The outcome and the solver history come from solution.json."};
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
    warnings->push_back("case " + c.id + ": " + notes.back());
  }
  const std::string dip = ClearanceDipNote(c);
  if (!dip.empty()) notes.push_back(dip);
  return notes;
}

// --- Page parts.

const char kStyle[] = R"(<style>
body{font-family:Helvetica,Arial,sans-serif;color:#222;margin:0;background:#fafafa}
main{max-width:1220px;margin:0 auto;padding:16px 20px 40px;background:#fff}
h1{font-size:24px;margin:8px 0 4px}h2{font-size:19px;margin:28px 0 6px;border-bottom:2px solid #ddd;padding-bottom:4px}
h3{font-size:15px;margin:14px 0 6px}p{margin:4px 0 8px;line-height:1.4}
.meta{color:#555;font-size:13px}
.scroll{max-width:100%;overflow-x:auto;margin:6px 0 12px}table{border-collapse:collapse;font-size:13px}
th,td{border:1px solid #d0d0d0;padding:3px 8px;text-align:right;white-space:nowrap}
th{background:#f0f0f0}td.id,th.id{text-align:left}th.swept{white-space:normal;min-width:4em}
table.summary tr>:first-child{position:sticky;left:0;background:#fff;z-index:1}table.summary th:first-child{background:#f0f0f0}
.ok{color:#1a7f37;font-weight:bold}.fail{color:#c62828;font-weight:bold}
.outcome{padding:6px 10px;font-size:14px;border:1px solid #9fd3ad;background:#eef8f0}
.outcome.warn{border-color:#e0a0a0;background:#fdecea}
td.unconverged{color:#767676;font-style:italic}td.other{color:#555}td.reason{white-space:normal;min-width:16em}th .fail{font-size:11px}
.seed{color:#666}.note{background:#fff8e1;border:1px solid #f0d080;padding:6px 10px;font-size:13px}
.key{font-size:13px}.swatch{display:inline-block;width:22px;height:4px;vertical-align:middle;margin:0 4px 0 10px}
.violations{display:grid;grid-template-columns:repeat(auto-fill,minmax(230px,1fr));font-size:13px;margin:6px 0 12px}
.violations div{display:flex;justify-content:space-between;border:1px solid #d0d0d0;margin:0 -1px -1px 0;padding:3px 8px}
.violations dt{color:#444}.violations dd{margin:0 0 0 10px}
.figures{display:grid;grid-template-columns:repeat(2,minmax(0,1fr));gap:14px 18px}
.figures figure{margin:0}.figures figure.wide{grid-column:1/-1;overflow-x:auto}
.figures figure.wide svg{min-width:900px}
@media (max-width:1040px){main{padding-left:8px;padding-right:8px}}
@media (max-width:1000px){.figures{grid-template-columns:minmax(0,1fr)}main{padding:10px 8px 30px}.figures figure{overflow-x:auto}.figures svg{min-width:480px}}
.figures svg{width:100%;height:auto;display:block;border:1px solid #eee;box-sizing:border-box}
figcaption{font-size:12px;color:#555;margin-top:3px}
button{font-size:13px;margin:4px 6px 0 0;padding:2px 10px}
nav a{margin-right:10px;white-space:nowrap}
</style>
)";

// Runs first: any script error on the page is recorded for the check below.
const char kErrorTrap[] = R"(<script>
window.reportErrors=[];
window.addEventListener('error',function(e){window.reportErrors.push(String(e.message));});
</script>
)";

// Play/pause of the SMIL animations, and a self-check that the browser test
// reads back from the DOM: every figure laid out with a non-empty box, its
// marker labels and title apart from each other (as the browser's fonts
// measure them) and off the plot box, and no script error.
const char kScript[] = R"(<script>
(function(){
  var buttons=document.querySelectorAll('button[data-target]');
  for(var i=0;i<buttons.length;i++){(function(b){
    b.addEventListener('click',function(){
      var svg=document.getElementById(b.getAttribute('data-target'));
      if(b.getAttribute('data-action')==='restart'){svg.setCurrentTime(0);return;}
      var label=function(word){b.textContent=word;b.setAttribute('aria-label',b.getAttribute('aria-label').replace(/^\w+/,word));};
      if(svg.animationsPaused()){svg.unpauseAnimations();label('Pause');}
      else{svg.pauseAnimations();label('Play');}
    });})(buttons[i]);}
  function meet(a,c){return a.x<c.x+c.width&&c.x<a.x+a.width&&a.y<c.y+c.height&&c.y<a.y+a.height;}
  function labelsApart(f){
    var texts=f.querySelectorAll('text.marker-label,text.plot-title'),boxes=[];
    var clip=f.querySelector('clipPath rect'),top=clip?clip.y.baseVal.value:Infinity;
    for(var i=0;i<texts.length;i++){
      var t=texts[i].getBBox();
      for(var j=0;j<boxes.length;j++)if(meet(t,boxes[j]))return 'overlapping labels in '+f.id;
      if(texts[i].classList.contains('marker-label')&&t.y+t.height>top)return 'a label on the plot in '+f.id;
      boxes.push(t);
    }
    return '';
  }
  var figures=document.querySelectorAll('svg.figure'),bad=[];
  for(var k=0;k<figures.length;k++){
    var f=figures[k],r=f.getBoundingClientRect(),b=f.getBBox();
    var drawn=f.querySelectorAll('polyline,circle').length;
    if(!(r.width>0&&r.height>0&&b.width>0&&b.height>0&&drawn>0))bad.push('empty figure '+f.id);
    var apart=labelsApart(f);
    if(apart)bad.push(apart);
  }
  var problems=window.reportErrors.concat(bad);
  document.body.setAttribute('data-figures',String(figures.length));
  document.body.setAttribute('data-report-check',problems.length?'fail: '+problems.join('; '):'ok');
})();
</script>
)";

std::string StatusCell(const CaseReportData& c) {
  // Another shard's case is no failure: it is solved elsewhere.
  if (!c.available) {
    return std::string("<td class=\"id ") +
           (c.in_other_shard ? "other" : "fail") + " reason\">" +
           XmlEscape(c.problem) + "</td>";
  }
  return std::string("<td class=\"id ") + (c.converged ? "ok" : "fail") +
         "\">" + XmlEscape(c.status) + "</td>";
}

// t_c in s and % T; "none" where no contact is predicted, which is a
// result, not a missing value.
std::string ContactCells(const CaseReportData& c, const std::string& td) {
  if (!std::isfinite(c.tc)) {
    const std::string none =
        std::string(c.converged ? "<td title=\"no contact predicted\">"
                                : "<td class=\"unconverged\" title=\"no "
                                  "contact predicted, not converged\">") +
        "none</td>";
    return none + none;
  }
  return td + Format("%.3f", c.tc) + "</td>" + td +
         Format("%.1f", c.tc_percent) + "</td>";
}

// A result cell: greyed where the solve did not converge, since its values
// are where the solver stopped, not an optimum.
std::string ResultTd(const CaseReportData& c) {
  return c.converged ? "<td>"
                     : "<td class=\"unconverged\" title=\"not converged\">";
}

// "m/s^2" as m/s<sup>2</sup>.
std::string HtmlUnit(const std::string& unit) {
  const size_t caret = unit.find('^');
  if (caret == std::string::npos) return XmlEscape(unit);
  return XmlEscape(unit.substr(0, caret)) + "<sup>" +
         XmlEscape(unit.substr(caret + 1)) + "</sup>";
}

// A swept value as a config writes it: a boolean key's 1 and 0 (the
// summary files' numbers) as true and false.
std::string SweptValueText(const std::string& key, double value) {
  const OptionKey* option = FindOptionKey(key);
  if (option != nullptr && option->type == OptionType::kBool &&
      (value == 0.0 || value == 1.0)) {
    return value == 1.0 ? "true" : "false";
  }
  return Format("%.4g", value);
}

// A swept key's column heading, free to wrap after each dot: a study of
// many model keys would otherwise be wider than any window.
std::string SweptKeyHeading(const std::string& key) {
  std::string out = "<th class=\"swept\">";
  for (char ch : XmlEscape(key)) {
    out += ch;
    if (ch == '.') out += "<wbr>";
  }
  const std::string unit = KeyUnit(key);
  if (!unit.empty()) out += " (" + HtmlUnit(unit) + ")";
  return out + "</th>";
}

// The swept keys of the summary's columns: the numbers (but T and sl_IG,
// which have their own), then the choices.
std::vector<std::string> SweptKeys(const StudyReportData& study) {
  std::vector<std::string> keys;
  const auto add = [&keys](const std::string& key) {
    if (key == "task.period" || key == "task.sl_guess") return;
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      keys.push_back(key);
    }
  };
  for (const CaseReportData& c : study.cases) {
    for (const auto& swept : c.swept) add(swept.first);
  }
  for (const CaseReportData& c : study.cases) {
    for (const auto& choice : c.choices) add(choice.first);
  }
  return keys;
}

// A case's value of a swept key, number or choice, as a config writes it.
std::string SweptText(const CaseReportData& c, const std::string& key) {
  for (const auto& choice : c.choices) {
    if (choice.first == key) return XmlEscape(choice.second);
  }
  double value = std::nan("");
  for (const auto& s : c.swept) {
    if (s.first == key) value = s.second;
  }
  return SweptValueText(key, value);
}

std::string SummaryTable(const StudyReportData& study,
                         const std::set<std::string>& inline_cases) {
  const std::vector<std::string> swept = SweptKeys(study);
  std::string out =
      "<div class=\"scroll\"><table class=\"summary\">\n<tr><th "
      "class=\"id\">case</th>";
  for (const std::string& key : swept) out += SweptKeyHeading(key);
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
      // Without results a case's swept values are not known here.
      out += c.available ? "<td>" + SweptText(c, key) + "</td>"
                         : "<td title=\"not known without results\">?</td>";
    }
    if (!c.available) {
      out += "<td>" + Format("%.3g", c.period) +
             "</td><td colspan=\"8\"></td>" + StatusCell(c) +
             "<td></td><td></td></tr>\n";
      continue;
    }
    const std::string td = ResultTd(c);
    out += "<td>" + Format("%.3g", c.period) + "</td><td>" +
           Format("%.3g", c.sl_guess) + "</td><td>" +
           Format("%.3g", c.sl_lower) + "</td>" + td + Format("%.3f", c.sl) +
           "</td>" + ContactCells(c, td) + td + Format("%.2f", c.speed) +
           "</td>" + td + Significant(c.f0) + "</td>" + td +
           Significant(c.cot) + "</td>" + StatusCell(c) + "<td>" +
           std::to_string(c.iterations) + "</td><td>" +
           Format("%.1e", c.max_violation) + "</td></tr>\n";
    if (const SeedRow* seed = SeedRowFor(c)) {
      const SeedRow& s = *seed;
      out += "<tr class=\"seed\"><td class=\"id\">" + XmlEscape(c.id) +
             " (seed)</td>";
      for (size_t k = 0; k < swept.size(); ++k) out += "<td></td>";
      out += "<td></td><td></td><td></td><td>" + Format("%.3f", s.sl) +
             "</td><td></td><td>" + Format("%.1f", s.tc_percent) + "</td><td>" +
             Format("%.2f", s.speed) + "</td><td>" + Significant(s.f0) +
             "</td><td>" + Significant(s.cot) +
             "</td><td class=\"id\">published</td><td></td><td></td></tr>\n";
    }
  }
  return out + "</table></div>\n";
}

// " T = 0.4 s", or nothing for a case whose period is not known (no
// results, and no config.yaml: a case of another shard).
std::string PeriodText(const CaseReportData& c) {
  if (!std::isfinite(c.period)) return "";
  return " T = " + Format("%.3g", c.period) + " s";
}

// The column head of a case: its period (from its config when it has no
// results) and, when it did not converge, a note saying so.
std::string Table1Head(const CaseReportData& c) {
  std::string out =
      "<th colspan=\"2\">(" + XmlEscape(c.id) + ")" + PeriodText(c);
  if (!c.available) out += "<br><span class=\"fail\">no results</span>";
  if (c.available && !c.converged) {
    out += "<br><span class=\"fail\">not converged</span>";
  }
  return out + "</th>";
}

// The seed's layout: one column pair (ours, seed) per case, one row per
// figure of merit. A failed case's values are greyed: they are where the
// solver stopped, not an optimum.
std::string Table1Comparison(const StudyReportData& study) {
  std::vector<const CaseReportData*> cases;
  for (const CaseReportData& c : study.cases) {
    if (SeedRowFor(c) != nullptr) cases.push_back(&c);
  }
  if (cases.empty()) return "";
  std::string out =
      "<h3>Against the seed's Table 1</h3>\n<p class=\"meta\">The seed's "
      "biped parameters are not published, so absolute numbers are not "
      "expected to match; compare the trends (docs/formulation.md).</p>\n"
      "<div class=\"scroll\"><table class=\"table1\">\n<tr><th "
      "class=\"id\"></th>";
  for (const CaseReportData* c : cases) out += Table1Head(*c);
  out += "</tr>\n<tr><th class=\"id\"></th>";
  for (size_t k = 0; k < cases.size(); ++k) {
    out += "<th>walkopt</th><th class=\"seed\">seed</th>";
  }
  out += "</tr>\n";
  struct Metric {
    const char* name;
    std::string (*format)(double);
    double CaseReportData::*ours;
    double SeedRow::*seed;
  };
  const Metric metrics[] = {
      {"sl (m)", [](double v) { return Format("%.3f", v); },
       &CaseReportData::sl, &SeedRow::sl},
      {"t<sub>c</sub> (% T)", [](double v) { return Format("%.1f", v); },
       &CaseReportData::tc_percent, &SeedRow::tc_percent},
      {"v (m/s)", [](double v) { return Format("%.2f", v); },
       &CaseReportData::speed, &SeedRow::speed},
      {"f<sub>0</sub>", Significant, &CaseReportData::f0, &SeedRow::f0},
      {"COT", Significant, &CaseReportData::cot, &SeedRow::cot},
  };
  for (const Metric& m : metrics) {
    out += std::string("<tr><td class=\"id\">") + m.name + "</td>";
    for (const CaseReportData* c : cases) {
      const SeedRow& s = *SeedRowFor(*c);
      const double ours = c->available ? c->*m.ours : std::nan("");
      const bool no_contact = c->available &&
                              m.ours == &CaseReportData::tc_percent &&
                              !std::isfinite(ours);
      out += c->available && !c->converged
                 ? "<td class=\"unconverged\" title=\"not converged\">"
                 : "<td>";
      out += (no_contact ? "none" : m.format(ours)) +
             "</td><td class=\"seed\">" + m.format(s.*m.seed) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</table></div>\n";
}

// One warning per reason a case has no results or no figures, not one per
// case: a shard of a large study would list every case of the others.
void AddUnavailableWarnings(const StudyReportData& study,
                            std::vector<std::string>* warnings) {
  std::vector<std::pair<std::string, std::string>> problems;
  for (const CaseReportData& c : study.cases) {
    if (!c.available) {
      problems.push_back({c.id, c.problem});
    } else if (!c.drawable) {
      problems.push_back({c.id, c.problem + " (no figures drawn)"});
    }
  }
  for (std::string& line : CaseProblemLines(problems)) {
    warnings->push_back(std::move(line));
  }
}

// "links 0-1", "link 2", "links 0, 2".
std::string LinkList(const std::vector<int>& links) {
  const bool run =
      links.back() - links.front() + 1 == static_cast<int>(links.size());
  std::string out = links.size() == 1 ? "link " : "links ";
  if (run && links.size() > 1) {
    return out + std::to_string(links.front()) + "-" +
           std::to_string(links.back());
  }
  for (size_t i = 0; i < links.size(); ++i) {
    out += (i ? ", " : "") + std::to_string(links[i]);
  }
  return out;
}

// One entry of the colour key: "right (stance) leg, links 0-1, stance-foot
// reactions tau_F".
std::string KeyEntry(const LinkGroup& g) {
  const bool named = !g.role.empty() && g.role != g.side;
  std::string text = g.side.empty() ? XmlEscape(g.label)
                     : named        ? g.side + " (" + g.role + ") leg"
                                    : g.side + " leg";
  text += ", " + LinkList(g.links);
  if (g.role == "stance") text += ", stance-foot reactions \u03c4<sub>F</sub>";
  if (g.role == "swing") text += ", swing-foot reactions \u03bb";
  return "<span class=\"swatch\" style=\"background:" + std::string(g.colour) +
         "\"></span>" + text;
}

// Same links by name and the same tip: the same colour key.
bool SameModel(const CaseReportData& a, const CaseReportData& b) {
  if (a.model_name != b.model_name || a.links.size() != b.links.size() ||
      a.tip_link != b.tip_link) {
    return false;
  }
  for (size_t i = 0; i < a.links.size(); ++i) {
    if (a.links[i].name != b.links[i].name) return false;
  }
  return true;
}

// The colours as the model defines them (LinkGroups): one key for each
// model of the study (grid_sequencing has two), named when there are
// several.
std::string ColourKey(const StudyReportData& study) {
  std::vector<const CaseReportData*> models;
  for (const CaseReportData& c : study.cases) {
    if (!c.available) continue;
    bool known = false;
    for (const CaseReportData* m : models) known = known || SameModel(*m, c);
    if (!known) models.push_back(&c);
  }
  std::string out;
  for (const CaseReportData* m : models) {
    out += "<p class=\"key\">Colours in every figure" +
           (models.size() > 1 ? " of model " + XmlEscape(m->model_name) : "") +
           ":";
    for (const LinkGroup& g : LinkGroups(*m)) out += KeyEntry(g);
    out += "<span class=\"swatch\" style=\"background:" +
           std::string(kContactColour) +
           "\"></span>predicted contact time t<sub>c</sub>.</p>\n";
  }
  return out;
}

// One cell per constraint family, in as many columns as the page is wide:
// a row of 15 families overflowed even a desktop page.
std::string ViolationList(const CaseReportData& c) {
  if (c.violations.empty()) return "";
  std::string out =
      "<p class=\"meta\">Largest violation of each constraint family:</p>\n"
      "<dl class=\"violations\">";
  for (const auto& v : c.violations) {
    out += "<div><dt>" + XmlEscape(v.first) + "</dt><dd>" +
           Format("%.1e", v.second) + "</dd></div>";
  }
  return out + "</dl>\n";
}

// "a", "a and b", "a, b and c".
std::string Joined(const std::vector<std::string>& parts) {
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == parts.size() ? " and " : ", ") + parts[i];
  }
  return out;
}

// "52 iterations in 3 continuation stages", with the solves that repeat a
// stage (SolveRoles) counted apart: "... in 3 continuation stages and 2
// restarts", "... on 3 grids (N = 19, 195, 2000)".
std::string SolveText(const CaseReportData& c) {
  const std::string iterations = Counted(c.iterations, "iteration");
  if (c.stages.empty()) return iterations;
  const std::vector<SolveRole> roles = SolveRoles(c.stages);
  int stages = 0, restarts = 0, raised = 0;
  std::vector<int> grids;
  for (size_t i = 0; i < roles.size(); ++i) {
    const ReportStage& stage = c.stages[i];
    stages = std::max(stages, roles[i].stage);
    restarts += stage.restart > 0;
    raised += roles[i].raised_penalty && stage.restart == 0;
    if (stage.num_nodes > 0 &&
        std::find(grids.begin(), grids.end(), stage.num_nodes) == grids.end()) {
      grids.push_back(stage.num_nodes);
    }
  }
  std::vector<std::string> parts = {Counted(stages, "continuation stage")};
  if (restarts > 0) parts.push_back(Counted(restarts, "restart"));
  if (raised > 0) {
    parts.push_back(Counted(raised, "solve") +
                    " at a raised complementarity penalty");
  }
  std::string text = iterations + " in " + Joined(parts);
  if (grids.size() > 1) {
    text += " on " + std::to_string(grids.size()) + " grids (N = ";
    for (size_t i = 0; i < grids.size(); ++i) {
      text += (i ? ", " : "") + std::to_string(grids[i]);
    }
    text += ")";
  }
  return text;
}

// The heading names what sets the case apart: T and every swept key.
std::string CaseHeading(const CaseReportData& c) {
  std::string out = "<h2>Case " + XmlEscape(c.id);
  const std::string period = PeriodText(c);
  if (!period.empty()) out += ":" + period;
  for (const auto& swept : c.swept) {
    if (swept.first == "task.period") continue;
    if (swept.first == "task.sl_guess") {
      out += ", sl<sup>IG</sup> = " + Format("%.4g", swept.second) + " m";
    } else {
      const std::string unit = KeyUnit(swept.first);
      out += ", " + XmlEscape(swept.first) + " = " +
             SweptValueText(swept.first, swept.second) +
             (unit.empty() ? "" : " " + HtmlUnit(unit));
    }
  }
  for (const auto& choice : c.choices) {
    out += ", " + XmlEscape(choice.first) + " = " + XmlEscape(choice.second);
  }
  return out + ", <span class=\"" + (c.converged ? "ok" : "fail") + "\">" +
         XmlEscape(c.status) + "</span></h2>\n";
}

// The figures of merit; a case without predicted contact says so.
std::string MeritLine(const CaseReportData& c) {
  const std::string contact =
      std::isfinite(c.tc) ? "t<sub>c</sub> = " + Format("%.3f", c.tc) + " s (" +
                                Format("%.1f", c.tc_percent) + " % T)"
                          : "no contact predicted";
  return "<p>sl = " + Format("%.3f", c.sl) + " m (IG " +
         Format("%.3g", c.sl_guess) + " m, LB " + Format("%.3g", c.sl_lower) +
         " m), v = " + Format("%.2f", c.speed) + " m/s, " + contact +
         ", f<sub>0</sub> = " + Significant(c.f0) +
         ", COT = " + Significant(c.cot) + ".</p>\n";
}

// Links to the case's files; the CSVs only where they could be read (a
// link to a missing file would be broken).
std::string CaseFileLinks(const CaseReportData& c) {
  std::vector<std::string> files = {"solution.json"};
  if (c.drawable) {
    files.push_back("trajectory.csv");
    files.push_back("nodes.csv");
  }
  files.push_back("solver.log");
  std::string out;
  for (const std::string& file : files) {
    out += (out.empty() ? "" : ", ") + std::string("<a href=\"cases/") +
           XmlEscape(c.id) + "/" + file + "\">" + file + "</a>";
  }
  return out;
}

std::string CaseSection(const CaseReportData& c,
                        const std::vector<ReportFigure>& figures,
                        const std::vector<std::string>& notes,
                        const std::set<std::string>& inline_cases) {
  const std::string id = XmlEscape(c.id);
  std::string out =
      "<section class=\"case\" id=\"case-" + id + "\">\n" + CaseHeading(c);
  out += MeritLine(c);
  out += "<p class=\"meta\">";
  if (!c.warm_start_from.empty()) {
    const std::string from = XmlEscape(c.warm_start_from);
    out += "Warm-started from " +
           (inline_cases.count(c.warm_start_from)
                ? "<a href=\"#case-" + from + "\">" + from + "</a>"
                : from) +
           ". ";
  }
  out += "Model " + XmlEscape(c.model_name) + ", total mass " +
         Format("%.4g", c.total_mass) + " kg; " + SolveText(c) +
         "; max violation " + Format("%.1e", c.max_violation) +
         ". Solver: " + XmlEscape(c.message) + ". Files: " + CaseFileLinks(c) +
         ".</p>\n";
  out += ViolationList(c);
  for (const std::string& note : notes) {
    out += "<p class=\"note\">" + XmlEscape(note) + "</p>\n";
  }
  out += "<div class=\"figures\">\n";
  for (const ReportFigure& f : figures) {
    const bool wide = f.name == "convergence";
    out += std::string("<figure") + (wide ? " class=\"wide\"" : "") + ">\n" +
           f.svg + "<figcaption>" + HtmlRichText(f.caption) +
           " <a href=\"cases/" + id + "/figures/" + f.name + ".svg\">" +
           f.name + ".svg</a>";
    if (f.name == "animation") {
      out += "<br><button data-target=\"" + id +
             "-animation\" aria-label=\"Pause the animation of case " + id +
             "\">Pause</button><button data-target=\"" + id +
             "-animation\" data-action=\"restart\" aria-label=\"Restart "
             "the animation of case " +
             id + "\">Restart</button>";
    }
    out += "</figcaption>\n</figure>\n";
  }
  return out + "</div>\n</section>\n";
}

// "k of n cases converged", at the top, in a warning style when a case
// failed or has no results, naming the first of those cases. A shard's
// report counts its own cases; the other shards' are no failure.
std::string OutcomeLine(const StudyReportData& study) {
  constexpr size_t kNamed = 5;
  int converged = 0, other_shards = 0;
  std::vector<std::string> failed, missing;
  for (const CaseReportData& c : study.cases) {
    if (c.in_other_shard) {
      ++other_shards;
    } else if (!c.available) {
      missing.push_back(XmlEscape(c.id));
    } else if (c.converged) {
      ++converged;
    } else {
      failed.push_back(XmlEscape(c.id) + " (" + XmlEscape(c.status) + ")");
    }
  }
  const int n = static_cast<int>(study.cases.size()) - other_shards;
  std::string out = std::string("<p class=\"outcome") +
                    (converged < n ? " warn" : "") + "\"><b>";
  out += n > 0 ? std::to_string(converged) + " of " + Counted(n, "case") +
                     (other_shards > 0 ? " in this shard" : "") + " converged."
               : std::string("No case in this shard.");
  out += "</b>";
  if (!failed.empty())
    out += " Not converged: " + NamedList(failed, kNamed) + ".";
  if (!missing.empty()) {
    out += " Without results: " + NamedList(missing, kNamed) + ".";
  }
  if (other_shards > 0) {
    out += " " + Counted(other_shards, "case") +
           " in other shards of the study (walkopt merge).";
  }
  return out + "</p>\n";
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
         Counted(static_cast<long>(study.cases.size()), "case") + ", " +
         std::to_string(drawn) + " drawn below; config " +
         XmlEscape(study.source) +
         ". Written by walkopt " WALKOPT_VERSION_STRING
         " from this folder's files; regenerate with <code>walkopt report "
         "DIR</code>.</p>\n" +
         OutcomeLine(study);
  if (!warnings.empty()) {
    out += "<div class=\"note\"><b>Notes</b><ul>\n";
    for (const std::string& w : warnings)
      out += "<li>" + XmlEscape(w) + "</li>\n";
    out += "</ul></div>\n";
  }
  return out + body + "</main>\n" + kScript + "</body>\n</html>\n";
}

// Folders in cases/ that are not the study's cases: left by a run of an
// earlier version of the study (fewer cases, other ids) or of another
// study written to the same folder. They are not the run's to delete; the
// report names them so that no reader takes them for its cases.
std::vector<std::string> ForeignCaseFolders(const std::string& run_dir,
                                            const StudyReportData& study) {
  std::set<std::string> ids;
  for (const CaseReportData& c : study.cases) ids.insert(c.id);
  std::vector<std::string> foreign;
  std::error_code code;
  for (fs::directory_iterator it(fs::path(run_dir) / "cases", code), end;
       !code && it != end; it.increment(code)) {
    const std::string name = it->path().filename().string();
    if (it->is_directory(code) && !ids.count(name)) foreign.push_back(name);
  }
  std::sort(foreign.begin(), foreign.end());
  return foreign;
}

std::string ForeignCaseWarning(const std::vector<std::string>& foreign) {
  return "cases/ holds " +
         Counted(static_cast<long>(foreign.size()), "folder") +
         " that study.json does not list, left by another run (" +
         NamedList(foreign, 5) + "): not in this report";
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
  result.warnings = study.warnings;  // the config's, first
  const std::vector<std::string> foreign = ForeignCaseFolders(run_dir, study);
  if (!foreign.empty()) result.warnings.push_back(ForeignCaseWarning(foreign));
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
        Counted(not_inline, "case") + " beyond the first " +
        std::to_string(options.max_inline_cases) +
        (not_inline == 1 ? " is" : " are") + " not drawn in this page" +
        (options.write_figure_files
             ? std::string(not_inline == 1 ? ": its" : ": their") +
                   " figures are in cases/<id>/figures/"
             : ""));
  }

  std::string body = "<h2>Summary</h2>\n" + SummaryTable(study, inline_cases);
  body += Table1Comparison(study);
  body += ColourKey(study);
  AddUnavailableWarnings(study, &result.warnings);
  std::string nav;
  for (const CaseReportData& c : study.cases) {
    if (!c.available) continue;
    std::vector<std::string> notes = MotionNotes(c, &result.warnings);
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
        if (!WriteReportFile(
                path, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + f.svg,
                error)) {
          return false;
        }
        result.figure_files.push_back(path);
      }
    }
    ++result.num_cases_drawn;
    if (!inline_cases.count(c.id)) continue;
    // The space between the links lets a long list wrap.
    nav += "<a href=\"#case-" + XmlEscape(c.id) + "\">" + XmlEscape(c.id) +
           "</a>\n";
    body += CaseSection(c, figures, notes, inline_cases);
    result.num_figures += static_cast<int>(figures.size());
    ++result.num_cases_inline;
  }
  if (!nav.empty()) body = "<nav>Cases: " + nav + "</nav>\n" + body;
  result.num_cases = static_cast<int>(study.cases.size());
  result.report_path = (fs::path(run_dir) / "report.html").string();
  return WriteReportFile(
      result.report_path,
      Page(study, body, result.warnings, result.num_cases_inline), error);
}

bool WriteStudyReport(const std::string& run_dir, std::string* error) {
  return WriteStudyReport(run_dir, ReportOptions(), nullptr, error);
}

}  // namespace walkopt
