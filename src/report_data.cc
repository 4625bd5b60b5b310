#include "report_data.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "option_keys.h"
#include "walkopt/results.h"
#include "walkopt/study.h"

namespace walkopt {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

// Locale-independent: a results folder reads the same everywhere.
bool ParseNumber(std::string text, double* value) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\r')) {
    text.pop_back();
  }
  size_t start = 0;
  while (start < text.size() && text[start] == ' ') ++start;
  text = text.substr(start);
  if (text.empty() || text == "nan" || text == "-nan") {
    *value = kNaN;
    return true;
  }
  if (text == "inf" || text == "+inf") {
    *value = std::numeric_limits<double>::infinity();
    return true;
  }
  if (text == "-inf") {
    *value = -std::numeric_limits<double>::infinity();
    return true;
  }
  const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(begin, end, *value);
  return result.ec == std::errc() && result.ptr == end;
}

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  for (char c : line) {
    if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

// False with *reason ("cannot read 'name': why") when the file cannot be
// read. The reason names the file as `name`: a case's reasons go into the
// page, which must not depend on how the folder was named on the command
// line.
bool ReadFile(const std::string& path, const std::string& name,
              std::string* text, std::string* reason) {
  try {
    *text = ReadWholeFile(path);
    return true;
  } catch (const IoError& e) {
    *reason = e.what();
    const std::string quoted = "'" + path + "'";
    const size_t at = reason->find(quoted);
    if (at != std::string::npos)
      reason->replace(at, quoted.size(), "'" + name + "'");
    return false;
  }
}

// --- JSON through yaml-cpp (JSON is YAML).

// False with *error ("name:line:column: not valid JSON: what") when `text`
// does not parse; the position is where the parser gave up.
bool ParseJson(const std::string& text, const std::string& name,
               YAML::Node* root, std::string* error) {
  try {
    *root = YAML::Load(text);
    return true;
  } catch (const YAML::Exception& e) {
    std::string where = name;
    if (!e.mark.is_null()) {
      where += ":" + std::to_string(e.mark.line + 1) + ":" +
               std::to_string(e.mark.column + 1);
    }
    return Fail(error, where + ": not valid JSON: " + e.msg);
  }
}

double Number(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull() || !node.IsScalar()) return kNaN;
  double value = kNaN;
  return ParseNumber(node.Scalar(), &value) ? value : kNaN;
}

std::string Text(const YAML::Node& node) {
  return node.IsDefined() && node.IsScalar() ? node.Scalar() : std::string();
}

bool Bool(const YAML::Node& node) { return Text(node) == "true"; }

int Integer(const YAML::Node& node) {
  const double value = Number(node);
  return std::isfinite(value) ? static_cast<int>(value) : 0;
}

std::vector<std::pair<std::string, double>> NumberMap(const YAML::Node& node) {
  std::vector<std::pair<std::string, double>> values;
  if (!node.IsMap()) return values;
  for (const auto& item : node) {
    values.emplace_back(item.first.Scalar(), Number(item.second));
  }
  return values;
}

std::vector<ReportStage> ReadStages(const YAML::Node& node) {
  std::vector<ReportStage> stages;
  if (!node.IsSequence()) return stages;
  for (const YAML::Node& item : node) {
    ReportStage stage;
    stage.contact_sharpness = Number(item["contact_sharpness"]);
    stage.sliding_sharpness = Number(item["sliding_sharpness"]);
    stage.complementarity_penalty = Number(item["complementarity_penalty"]);
    stage.restart = Integer(item["restart"]);
    stage.num_nodes = Integer(item["num_nodes"]);
    const YAML::Node summary = item["summary"];
    stage.termination_type = Text(summary["termination_type"]);
    stage.num_iterations = Integer(summary["num_iterations"]);
    const YAML::Node iterations = summary["iterations"];
    if (iterations.IsSequence()) {
      for (const YAML::Node& it : iterations) {
        ReportIteration row;
        row.iteration = Integer(it["iteration"]);
        row.objective = Number(it["objective"]);
        row.primal_infeasibility = Number(it["primal_infeasibility"]);
        row.dual_infeasibility = Number(it["dual_infeasibility"]);
        stage.iterations.push_back(row);
      }
    }
    stages.push_back(stage);
  }
  return stages;
}

bool ReadModel(const YAML::Node& model, CaseReportData* data,
               std::string* error) {
  if (!model.IsMap() || !model["links"].IsSequence()) {
    return Fail(error, "solution.json: no config.model.links");
  }
  data->model_name = Text(model["name"]);
  data->gravity = Number(model["gravity"]);
  const std::string tip = Text(model["tip_link"]);
  for (const YAML::Node& item : model["links"]) {
    ReportLink link;
    link.name = Text(item["name"]);
    const std::string parent = Text(item["parent"]);
    link.parent = -2;
    if (parent == "root") link.parent = -1;
    for (size_t j = 0; j < data->links.size(); ++j) {
      if (data->links[j].name == parent) link.parent = static_cast<int>(j);
    }
    if (link.parent == -2) {
      return Fail(error, "solution.json: link '" + link.name + "': parent '" +
                             parent + "' is neither root nor an earlier link");
    }
    link.length = Number(item["length"]);
    link.mass = Number(item["mass"]);
    link.mass_position = Number(item["mass_position"]);
    link.attach_to_parent_proximal = Bool(item["attach_to_parent_proximal"]);
    if (!std::isfinite(link.length) || link.length < 0.0) {
      return Fail(error, "solution.json: link '" + link.name +
                             "': length is not a number >= 0");
    }
    if (link.name == tip) data->tip_link = static_cast<int>(data->links.size());
    data->links.push_back(link);
  }
  if (data->links.empty())
    return Fail(error, "solution.json: model has no links");
  // Mirrors may name later links: resolved once every link is known.
  size_t i = 0;
  for (const YAML::Node& item : model["links"]) {
    const std::string mirror = Text(item["mirror"]);
    for (size_t j = 0; j < data->links.size(); ++j) {
      if (j != i && data->links[j].name == mirror) {
        data->links[i].mirror = static_cast<int>(j);
      }
    }
    ++i;
  }
  if (data->tip_link < 0) {
    return Fail(error, "solution.json: tip_link '" + tip + "' is not a link");
  }
  return true;
}

// A node of an unexpected kind (a number where an object belongs) throws
// in yaml-cpp's lookups: that is a file laid out otherwise, not a crash.
template <typename Read>
bool Guarded(const std::string& name, std::string* error, Read read) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    return Fail(error, name +
                           ": not laid out as walkopt writes it "
                           "(docs/results.md): " +
                           e.msg);
  }
}

// The model's links by name, stance ankle first: what tells two models of
// one name apart (another preset, or a definition).
std::string LinkNames(const YAML::Node& links) {
  std::string names;
  if (!links.IsSequence()) return names;
  for (const YAML::Node& link : links) {
    names += (names.empty() ? "" : ", ") + Text(link["name"]);
  }
  return names;
}

// Every choice key of the config, and the model's name and links: what the
// report compares between cases (KeepChoicesThatDiffer).
std::vector<std::pair<std::string, std::string>> ConfiguredChoices(
    const YAML::Node& config) {
  std::vector<std::pair<std::string, std::string>> choices;
  for (const OptionKey& key : OptionKeys()) {
    if (key.type != OptionType::kEnum) continue;
    const YAML::Node section = config[key.section];
    if (section.IsMap())
      choices.push_back({key.path(), Text(section[key.name])});
  }
  const YAML::Node model = config["model"];
  if (model.IsMap()) {
    choices.push_back({"model.name", Text(model["name"])});
    choices.push_back({"model.links", LinkNames(model["links"])});
  }
  return choices;
}

bool ReadSolutionFields(const YAML::Node& root, CaseReportData* data,
                        std::string* error) {
  if (!root.IsMap()) return Fail(error, "solution.json: not a JSON object");
  const YAML::Node summary = root["summary"];
  if (!summary.IsMap()) return Fail(error, "solution.json: no summary");
  data->fingerprint = Text(root["fingerprint"]);
  data->status = Text(root["termination_type"]);
  if (data->status.empty()) data->status = Text(summary["status"]);
  data->message = Text(root["message"]);
  data->warm_start_from = Text(root["warm_start_from"]);
  data->num_samples = Integer(root["num_trajectory_samples"]);
  data->converged = Bool(root["converged"]);
  data->period = Number(summary["period"]);
  data->sl_guess = Number(summary["sl_guess"]);
  data->sl_lower = Number(summary["sl_lower"]);
  data->sl = Number(summary["sl"]);
  data->speed = Number(summary["speed"]);
  data->tc = Number(summary["tc"]);
  data->tc_percent = Number(summary["tc_percent"]);
  data->f0 = Number(summary["f0"]);
  data->cot = Number(summary["cot"]);
  data->iterations = Integer(summary["iterations"]);
  data->solve_seconds = Number(summary["solve_seconds"]);
  data->max_violation = Number(summary["max_violation"]);
  data->total_mass = Number(root["total_mass"]);
  data->violations = NumberMap(root["violations"]);
  data->swept = NumberMap(summary["swept"]);
  data->stages = ReadStages(root["stages"]);
  const YAML::Node config = root["config"];
  if (!config.IsMap()) return Fail(error, "solution.json: no config");
  data->choices = ConfiguredChoices(config);
  data->clearance_height = Number(config["task"]["clearance_height"]);
  data->contact_threshold = Number(config["contact"]["contact_threshold"]);
  if (!(data->period > 0.0)) {
    return Fail(error, "solution.json: summary.period is not a number > 0");
  }
  return ReadModel(config["model"], data, error);
}

bool ReadSolution(const std::string& path, CaseReportData* data,
                  std::string* error) {
  std::string text, reason;
  if (!ReadFile(path, "solution.json", &text, &reason)) {
    return Fail(error, reason);
  }
  YAML::Node root;
  if (!ParseJson(text, "solution.json", &root, error)) return false;
  return Guarded("solution.json", error,
                 [&] { return ReadSolutionFields(root, data, error); });
}

bool ReadTable(const std::string& dir, const std::string& name,
               const std::vector<std::string>& required, CsvTable* table,
               std::string* error) {
  std::string text, reason;
  const std::string path = (fs::path(dir) / name).string();
  if (!ReadFile(path, name, &text, &reason)) return Fail(error, reason);
  if (!ParseCsv(text, name, table, error)) return false;
  for (const std::string& column : required) {
    if (table->Find(column) < 0) {
      return Fail(error, name + ": no column '" + column + "'");
    }
  }
  if (table->rows.size() < 2) {
    return Fail(error, name + ": fewer than two time samples");
  }
  return true;
}

std::vector<std::string> RequiredColumns(const CaseReportData& data) {
  std::vector<std::string> names = {"x0", "y0", "rot0"};
  for (const ReportLink& link : data.links) names.push_back(link.name);
  std::vector<std::string> columns = {"t"};
  for (const char* prefix : {"q_", "tau_"}) {
    for (const std::string& name : names) columns.push_back(prefix + name);
  }
  for (const char* name :
       {"lambda_x", "lambda_y", "foot_x", "foot_y", "clearance"}) {
    columns.push_back(name);
  }
  return columns;
}

// The case's own config.yaml, resolved: false when it is missing or does
// not load.
bool ConfiguredOptions(const std::string& run_dir, const std::string& id,
                       WalkingStepOptions* options) {
  const std::string path =
      (fs::path(run_dir) / "cases" / id / "config.yaml").string();
  std::error_code code;
  if (!fs::is_regular_file(path, code)) return false;
  try {
    for (const StudyCase& c : LoadStudy(path, {}).cases) {
      if (c.id != id) continue;
      *options = c.options;
      return true;
    }
  } catch (const std::exception&) {
  }
  return false;
}

bool SameLink(const Link& a, const Link& b) {
  return a.name == b.name && a.parent == b.parent && a.length == b.length &&
         a.mass == b.mass && a.mass_position == b.mass_position &&
         a.inertia == b.inertia &&
         a.attach_to_parent_proximal == b.attach_to_parent_proximal &&
         a.joint_min == b.joint_min && a.joint_max == b.joint_max &&
         a.mirror == b.mirror && a.mirror_reversed == b.mirror_reversed;
}

// Every parameter but the name: a preset's values are computed, and one
// written out in a config is another model in its last bit.
bool IsSeedBiped(const PlanarModel& model) {
  const PlanarModel seed = PlanarModel::SeedBiped();
  return model.gravity() == seed.gravity() &&
         model.tip_link() == seed.tip_link() &&
         std::equal(model.links().begin(), model.links().end(),
                    seed.links().begin(), seed.links().end(), SameLink);
}

// The seed's problem but for the period and the guess's half step, which
// set its case: the seed's biped, and for every other task and contact key
// walkopt's default, which is the seed's Table 1 setting.
bool PosesTheSeedsProblem(const WalkingStepOptions& o) {
  const WalkingStepOptions seed;
  const StepTask &t = o.task, &st = seed.task;
  const ContactParameters &c = o.contact, &sc = seed.contact;
  return IsSeedBiped(o.model) && t.min_speed == st.min_speed &&
         t.num_nodes == st.num_nodes &&
         t.num_control_points == st.num_control_points &&
         t.clearance_height == st.clearance_height &&
         t.joint_limits == st.joint_limits &&
         t.soft_landing == st.soft_landing && c.mu_static == sc.mu_static &&
         c.mu_dynamic == sc.mu_dynamic &&
         c.contact_sharpness == sc.contact_sharpness &&
         c.sliding_sharpness == sc.sliding_sharpness;
}

}  // namespace

int CsvTable::Find(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<double> CsvTable::Column(const std::string& name) const {
  const int index = Find(name);
  std::vector<double> values;
  if (index < 0) return values;
  values.reserve(rows.size());
  for (const std::vector<double>& row : rows) values.push_back(row[index]);
  return values;
}

bool ParseCsv(const std::string& text, const std::string& name, CsvTable* table,
              std::string* error) {
  *table = CsvTable();
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitLine(line);
    const std::string where = name + ":" + std::to_string(number) + ": ";
    if (table->columns.empty()) {
      std::set<std::string> seen;
      for (const std::string& field : fields) {
        if (field.empty()) return Fail(error, where + "empty column name");
        if (!seen.insert(field).second) {
          return Fail(error, where + "duplicate column '" + field + "'");
        }
      }
      table->columns = fields;
      continue;
    }
    if (fields.size() != table->columns.size()) {
      return Fail(error, where + std::to_string(fields.size()) +
                             " fields, the header has " +
                             std::to_string(table->columns.size()));
    }
    std::vector<double> row(fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      if (!ParseNumber(fields[i], &row[i])) {
        return Fail(error, where + "column '" + table->columns[i] +
                               "': not a number: '" + fields[i].substr(0, 40) +
                               "'");
      }
    }
    table->rows.push_back(std::move(row));
  }
  if (table->columns.empty()) return Fail(error, name + ": no header line");
  return true;
}

namespace {

// The report draws at most this many trajectory samples: its figures are
// 580 px wide, and output.trajectory_samples may reach 1e6.
constexpr size_t kMaxDrawnSamples = 2001;

// Every k-th row from the first, and the last, so that at most `limit` stay.
void ThinRows(size_t limit, CsvTable* table) {
  std::vector<std::vector<double>>& rows = table->rows;
  if (rows.size() <= limit || limit < 2) return;
  const size_t stride = (rows.size() - 2) / (limit - 1) + 1;
  std::vector<std::vector<double>> kept;
  for (size_t r = 0; r + 1 < rows.size(); r += stride) {
    kept.push_back(std::move(rows[r]));
  }
  kept.push_back(std::move(rows.back()));
  rows = std::move(kept);
}

}  // namespace

bool ReadCaseReportData(const std::string& case_dir, const std::string& id,
                        CaseReportData* data) {
  *data = CaseReportData();
  data->id = id;
  std::error_code code;
  if (!fs::exists(fs::path(case_dir) / "solution.json", code)) {
    data->problem = code && code != std::errc::no_such_file_or_directory
                        ? "cannot read " + case_dir + ": " + code.message()
                        : "not finished (no solution.json)";
    return false;
  }
  std::string error;
  if (!ReadSolution((fs::path(case_dir) / "solution.json").string(), data,
                    &error)) {
    data->problem = error;
    return false;
  }
  if (data->num_samples == 0) {
    // Invalid input or a start that cannot be evaluated: a reported
    // outcome without a motion to draw.
    data->problem = "no solution: " + data->status +
                    (data->message.empty() ? "" : " (" + data->message + ")");
    return false;
  }
  data->available = true;
  const std::vector<std::string> required = RequiredColumns(*data);
  if (!ReadTable(case_dir, "trajectory.csv", required, &data->trajectory,
                 &error) ||
      !ReadTable(case_dir, "nodes.csv", required, &data->nodes, &error)) {
    data->problem = error;
    return false;
  }
  ThinRows(kMaxDrawnSamples, &data->trajectory);
  data->drawable = true;
  return true;
}

namespace {

// Of each case's choices, those whose values are not the same in every
// case with results.
void KeepChoicesThatDiffer(std::vector<CaseReportData>* cases) {
  std::map<std::string, std::set<std::string>> values;
  for (const CaseReportData& c : *cases) {
    for (const auto& choice : c.choices)
      values[choice.first].insert(choice.second);
  }
  for (CaseReportData& c : *cases) {
    std::vector<std::pair<std::string, std::string>> kept;
    for (const auto& choice : c.choices) {
      if (values[choice.first].size() > 1) kept.push_back(choice);
    }
    c.choices = std::move(kept);
  }
}

}  // namespace

bool ReadStudyReportData(const std::string& run_dir, StudyReportData* study,
                         std::string* error) {
  *study = StudyReportData();
  const std::string path = (fs::path(run_dir) / "study.json").string();
  std::error_code code;
  if (!fs::is_directory(run_dir, code)) {
    // exists() tells a missing folder (no error) from one it cannot see.
    const bool there = fs::exists(run_dir, code);
    return Fail(error, code ? "cannot read '" + run_dir + "': " + code.message()
                            : "'" + run_dir + "' is not a folder" +
                                  (there ? "" : " (no such folder)"));
  }
  std::string text, reason;
  if (!ReadFile(path, path, &text, &reason)) {
    // A study.json that is there but does not read is no missing one.
    const bool present = fs::exists(path, code) || code;
    return Fail(error, present ? reason
                               : "'" + run_dir +
                                     "' is not a results folder: " + reason);
  }
  YAML::Node root;
  if (!ParseJson(text, path, &root, error)) return false;
  if (!root.IsMap() || !root["cases"].IsSequence()) {
    return Fail(error, path + ": no list of cases");
  }
  study->name = Text(root["study"]);
  study->source = Text(root["source"]);
  if (root["warnings"].IsSequence()) {
    for (const YAML::Node& warning : root["warnings"]) {
      study->warnings.push_back(Text(warning));
    }
  }
  std::set<std::string> in_shard;
  const YAML::Node shard = root["shard_cases"];
  if (shard.IsSequence()) {
    for (const YAML::Node& id : shard) in_shard.insert(Text(id));
  }
  // A case solved from another config than the study's (another shard's
  // folder of an earlier run, say) is no result of this study.
  std::vector<std::string> fingerprints;
  if (root["case_fingerprints"].IsSequence()) {
    for (const YAML::Node& f : root["case_fingerprints"]) {
      fingerprints.push_back(Text(f));
    }
  }
  std::set<std::string> seen;
  for (const YAML::Node& node : root["cases"]) {
    const std::string id = Text(node);
    // Ids become folder names and HTML ids: refuse anything that could
    // leave the results folder.
    if (id.empty() || id.find('/') != std::string::npos || id == "." ||
        id == ".." || !seen.insert(id).second) {
      return Fail(error, path + ": bad or duplicate case id '" + id + "'");
    }
    CaseReportData data;
    const std::string dir = (fs::path(run_dir) / "cases" / id).string();
    const bool read = ReadCaseReportData(dir, id, &data);
    const size_t index = study->cases.size();
    const bool foreign = data.available && index < fingerprints.size() &&
                         data.fingerprint != fingerprints[index];
    if (foreign) {
      data = CaseReportData();
      data.id = id;
      data.problem =
          "results of another config (solution.json's fingerprint is not "
          "the one study.json lists): run the case again";
    }
    const bool other_shard = shard.IsSequence() && in_shard.count(id) == 0;
    if (other_shard && (foreign || (!read && !fs::exists(dir, code)))) {
      data.problem = "in another shard of the study (walkopt merge)";
      data.in_other_shard = true;
    }
    study->cases.push_back(std::move(data));
  }
  KeepChoicesThatDiffer(&study->cases);
  // A case without results keeps the period its config.yaml gives it, so
  // that the report can still say which step it was (NaN without one).
  for (CaseReportData& c : study->cases) {
    WalkingStepOptions options;
    const bool configured = ConfiguredOptions(run_dir, c.id, &options);
    c.seed_problem = configured && PosesTheSeedsProblem(options);
    c.configured_sl_guess = configured ? options.task.sl_guess : kNaN;
    if (!c.available) c.period = configured ? options.task.period : kNaN;
  }
  return true;
}

}  // namespace walkopt
