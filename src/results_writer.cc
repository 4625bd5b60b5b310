// The results folder: atomic files, CSV/JSON writers, reading back with
// yaml-cpp (which parses JSON) for resume and merge.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "config_loader.h"
#include "folder_lock.h"
#include "json_writer.h"
#include "number_format.h"
#include "walkopt/results.h"

namespace walkopt {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------
// Files.

namespace {

std::string SystemError(const std::string& what, const std::string& path,
                        int code) {
  return what + " '" + path + "': " + std::strerror(code);
}

std::string TemporaryPath(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  const fs::path target(path);
  const std::string name = "." + target.filename().string() + ".tmp." +
                           std::to_string(::getpid()) + "." +
                           std::to_string(counter++);
  return (target.parent_path() / name).string();
}

// TemporaryPath's names, ".<name>.tmp.<pid>.<count>", and no others: a
// user's hidden file that merely contains ".tmp." is no file of walkopt's.
bool IsTemporaryName(const std::string& name) {
  static const std::regex temporary(R"(\..+\.tmp\.[0-9]+\.[0-9]+)");
  return std::regex_match(name, temporary);
}

// What a run writes beside its cases, and into each case folder but for
// solution.json, which it writes last.
const std::vector<std::string> kSummaryFiles = {"summary.csv", "summary.md",
                                                "summary.json", "report.html"};
const std::vector<std::string> kCaseFiles = {"config.yaml", "trajectory.csv",
                                             "nodes.csv", "solver.log"};

// Whether `path` exists; IoError when that cannot be told (a folder on its
// way that cannot be searched), which is no missing file.
bool Exists(const fs::path& path) {
  std::error_code code;
  const bool exists = fs::exists(path, code);
  if (code) {
    throw IoError("cannot read '" + path.string() + "': " + code.message());
  }
  return exists;
}

// What is wrong with a JSON file walkopt wrote: where its syntax breaks
// ("path:line:column: not valid JSON: what"), or that its values are not
// of the kinds walkopt writes.
std::string JsonFileError(const std::string& path, const YAML::Exception& e) {
  if (dynamic_cast<const YAML::ParserException*>(&e) == nullptr) {
    return path + ": not laid out as walkopt writes it (docs/results.md): " +
           e.msg;
  }
  std::string where = path;
  if (!e.mark.is_null()) {
    where += ":" + std::to_string(e.mark.line + 1) + ":" +
             std::to_string(e.mark.column + 1);
  }
  return where + ": not valid JSON: " + e.msg;
}

void SyncDirectory(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);  // best effort: some file systems refuse it on folders
    ::close(fd);
  }
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string temporary = TemporaryPath(path);
  const int fd =
      ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(SystemError("cannot write", path, errno));
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n =
        ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int code = errno;
      ::close(fd);
      ::unlink(temporary.c_str());
      throw IoError(SystemError("cannot write", path, code));
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int code = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    throw IoError(SystemError("cannot sync", path, code));
  }
  if (::close(fd) != 0) {
    const int code = errno;
    ::unlink(temporary.c_str());
    throw IoError(SystemError("cannot close", path, code));
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int code = errno;
    ::unlink(temporary.c_str());
    throw IoError(SystemError("cannot write", path, code));
  }
  SyncDirectory(path);
}

void MakeDirectories(const std::string& path) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error || !fs::is_directory(path)) {
    std::error_code ignored;
    const bool dangling = fs::is_symlink(fs::symlink_status(path, ignored)) &&
                          !fs::exists(path, ignored);
    throw IoError("cannot create folder '" + path + "': " +
                  (dangling ? "a symbolic link to nothing is in its place"
                   : error  ? error.message()
                            : "a file of that name exists"));
  }
}

void RemoveFiles(const std::string& folder,
                 const std::vector<std::string>& names) {
  std::vector<fs::path> paths;
  for (const std::string& name : names) {
    paths.push_back(fs::path(folder) / name);
  }
  for (const fs::path& path : paths) {
    std::error_code error;
    if (fs::is_directory(fs::symlink_status(path, error))) {
      throw IoError("cannot remove " + path.string() +
                    ": a folder where walkopt writes a file; remove or rename "
                    "it");
    }
  }
  for (const fs::path& path : paths) {
    std::error_code error;
    fs::remove(path, error);
    if (error) {
      throw IoError("cannot remove " + path.string() + ": " + error.message());
    }
  }
}

// POSIX reads: an ifstream opens a folder and throws from inside its
// buffer (EISDIR) instead of failing. O_NONBLOCK: a FIFO in a file's place
// is refused below instead of waiting for a writer.
std::string ReadWholeFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw IoError(SystemError("cannot read", path, errno));
  struct stat status;
  if (::fstat(fd, &status) != 0) {
    const int code = errno;
    ::close(fd);
    throw IoError(SystemError("cannot read", path, code));
  }
  if (!S_ISREG(status.st_mode)) {
    ::close(fd);
    if (S_ISDIR(status.st_mode)) {
      throw IoError(SystemError("cannot read", path, EISDIR));
    }
    throw IoError("cannot read '" + path + "': not a regular file");
  }
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int code = errno;
      ::close(fd);
      throw IoError(SystemError("cannot read", path, code));
    }
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return text;
}

// ---------------------------------------------------------------------------
// Summary rows.

const std::vector<std::string>& SummaryColumns() {
  static const std::vector<std::string>* columns = new std::vector<std::string>{
      "case",   "period",     "sl_guess",      "sl_lower",     "sl",
      "speed",  "tc",         "tc_percent",    "f0",           "cot",
      "status", "iterations", "solve_seconds", "max_violation"};
  return *columns;
}

SummaryRow MakeSummaryRow(const StudyCase& study_case,
                          const WalkingStepResult& result) {
  SummaryRow row;
  row.case_id = study_case.id;
  row.period = study_case.options.task.period;
  row.sl_guess = study_case.options.task.sl_guess;
  row.sl_lower = result.sl_lower;
  row.sl = result.sl;
  row.speed = result.speed;
  row.tc = result.contact_time;
  row.tc_percent = result.contact_time_percent;
  row.f0 = result.f0;
  row.cot = result.cot;
  row.status = TerminationTypeToString(result.termination_type);
  for (const ContinuationStage& stage : result.stages) {
    row.iterations += stage.summary.num_iterations;
  }
  row.solve_seconds = result.solve_seconds;
  row.max_violation = result.max_violation;
  row.success = result.converged();
  row.swept = study_case.swept;
  return row;
}

namespace {

std::vector<std::string> RowFields(const SummaryRow& row) {
  return {row.case_id,
          FormatDouble(row.period),
          FormatDouble(row.sl_guess),
          FormatDouble(row.sl_lower),
          FormatDouble(row.sl),
          FormatDouble(row.speed),
          FormatDouble(row.tc),
          FormatDouble(row.tc_percent),
          FormatDouble(row.f0),
          FormatDouble(row.cot),
          row.status,
          std::to_string(row.iterations),
          FormatDouble(row.solve_seconds),
          FormatDouble(row.max_violation)};
}

std::string Short(double value) {
  if (std::isnan(value)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4g", value);
  return buffer;
}

int CountSuccesses(const std::vector<SummaryRow>& rows) {
  int count = 0;
  for (const SummaryRow& row : rows) count += row.success;
  return count;
}

}  // namespace

std::string SummaryCsv(const std::vector<SummaryRow>& rows) {
  std::string out;
  for (size_t i = 0; i < SummaryColumns().size(); ++i) {
    out += (i ? "," : "") + SummaryColumns()[i];
  }
  out += "\n";
  for (const SummaryRow& row : rows) {
    const std::vector<std::string> fields = RowFields(row);
    for (size_t i = 0; i < fields.size(); ++i)
      out += (i ? "," : "") + fields[i];
    out += "\n";
  }
  return out;
}

std::string SummaryMarkdown(const std::string& study_name,
                            const std::vector<SummaryRow>& rows) {
  // Swept keys other than the period and sl_guess columns get columns too.
  std::vector<std::string> extra;
  for (const SummaryRow& row : rows) {
    for (const SweptValue& value : row.swept) {
      if (value.key == "task.period" || value.key == "task.sl_guess") continue;
      bool known = false;
      for (const std::string& key : extra) known = known || key == value.key;
      if (!known) extra.push_back(value.key);
    }
  }
  std::ostringstream out;
  const int successes = CountSuccesses(rows);
  out << "# " << study_name << "\n\n"
      << Counted(static_cast<long>(rows.size()), "case") << ": " << successes
      << " converged, " << rows.size() - successes << " not converged.\n\n";
  out << "| case |";
  for (const std::string& key : extra) out << " " << key << " |";
  out << " T (s) | sl_IG (m) | sl_lower (m) | sl (m) | v (m/s) | t_c (s) "
         "| t_c (% T) | f0 | COT | status | iterations | time (s) "
         "| max violation |\n|---|";
  for (size_t i = 0; i < extra.size() + 13; ++i) out << "---|";
  out << "\n";
  for (const SummaryRow& row : rows) {
    out << "| " << row.case_id << " |";
    for (const std::string& key : extra) {
      std::string text = "-";
      for (const SweptValue& value : row.swept) {
        if (value.key == key) text = Short(value.value);
      }
      out << " " << text << " |";
    }
    out << " " << Short(row.period) << " | " << Short(row.sl_guess) << " | "
        << Short(row.sl_lower) << " | " << Short(row.sl) << " | "
        << Short(row.speed) << " | " << Short(row.tc) << " | "
        << Short(row.tc_percent) << " | " << Short(row.f0) << " | "
        << Short(row.cot) << " | " << row.status << " | " << row.iterations
        << " | " << Short(row.solve_seconds) << " | "
        << Short(row.max_violation) << " |\n";
  }
  return out.str();
}

namespace {

void WriteRowJson(const SummaryRow& row, JsonWriter* json) {
  json->BeginObject();
  json->Field("case", row.case_id);
  json->Field("period", row.period);
  json->Field("sl_guess", row.sl_guess);
  json->Field("sl_lower", row.sl_lower);
  json->Field("sl", row.sl);
  json->Field("speed", row.speed);
  json->Field("tc", row.tc);
  json->Field("tc_percent", row.tc_percent);
  json->Field("f0", row.f0);
  json->Field("cot", row.cot);
  json->Field("status", row.status);
  json->Field("iterations", row.iterations);
  json->Field("solve_seconds", row.solve_seconds);
  json->Field("max_violation", row.max_violation);
  json->Field("converged", row.success);
  json->Key("swept");
  json->BeginObject();
  for (const SweptValue& value : row.swept) json->Field(value.key, value.value);
  json->EndObject();
  json->EndObject();
}

}  // namespace

std::string SummaryJson(const std::string& study_name,
                        const std::vector<SummaryRow>& rows) {
  JsonWriter json;
  json.BeginObject();
  json.Field("study", study_name);
  json.Field("num_cases", static_cast<int>(rows.size()));
  json.Field("num_converged", CountSuccesses(rows));
  json.Key("cases");
  json.BeginArray();
  for (const SummaryRow& row : rows) WriteRowJson(row, &json);
  json.EndArray();
  json.EndObject();
  return json.str();
}

// ---------------------------------------------------------------------------
// Trajectories.

std::vector<std::string> TrajectoryColumns(const PlanarModel& model) {
  std::vector<std::string> coordinates = {"x0", "y0", "rot0"};
  for (const Link& link : model.links()) coordinates.push_back(link.name);
  std::vector<std::string> columns = {"t"};
  for (const char* prefix : {"q_", "qd_", "qdd_", "tau_"}) {
    for (const std::string& name : coordinates)
      columns.push_back(prefix + name);
  }
  for (const char* name :
       {"lambda_x", "lambda_y", "foot_x", "foot_y", "foot_xd", "foot_yd",
        "clearance", "com_x", "com_y", "kinetic_energy"}) {
    columns.push_back(name);
  }
  return columns;
}

std::string TrajectoryCsv(const PlanarModel& model,
                          const std::vector<TrajectorySample>& samples) {
  const std::vector<std::string> columns = TrajectoryColumns(model);
  const size_t n = static_cast<size_t>(model.num_coordinates());
  std::string out;
  for (size_t i = 0; i < columns.size(); ++i)
    out += (i ? "," : "") + columns[i];
  out += "\n";
  auto append_vector = [&](const std::vector<double>& values) {
    // A vector of the wrong size is padded with nan, never misaligned.
    for (size_t i = 0; i < n; ++i) {
      out += "," + FormatDouble(i < values.size() ? values[i] : std::nan(""));
    }
  };
  for (const TrajectorySample& s : samples) {
    out += FormatDouble(s.t);
    append_vector(s.q);
    append_vector(s.qd);
    append_vector(s.qdd);
    append_vector(s.tau);
    for (double value :
         {s.lambda_x, s.lambda_y, s.foot_x, s.foot_y, s.foot_xd, s.foot_yd,
          s.clearance, s.com_x, s.com_y, s.kinetic_energy}) {
      out += "," + FormatDouble(value);
    }
    out += "\n";
  }
  return out;
}

// ---------------------------------------------------------------------------
// Fingerprints.

namespace {

std::string Fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016llx",
                static_cast<unsigned long long>(hash));
  return buffer;
}

}  // namespace

std::string CaseFingerprint(const Study& study, int case_index) {
  const StudyCase& c = study.cases[case_index];
  std::string text = c.id + "\n" + CaseConfigJson(c);
  if (c.warm_start_source >= 0) {
    text += "warm_start_from " + study.cases[c.warm_start_source].id + "\n";
  }
  return Fnv1a(text);
}

std::string StudyFingerprint(const Study& study) {
  std::string text = study.name + "\n";
  for (int i = 0; i < static_cast<int>(study.cases.size()); ++i) {
    text += CaseFingerprint(study, i) + "\n";
  }
  return Fnv1a(text);
}

// ---------------------------------------------------------------------------
// solution.json.

namespace {

void WriteIterationJson(const IterationSummary& it, JsonWriter* json) {
  json->BeginObject();
  json->Field("iteration", it.iteration);
  json->Field("objective", it.objective);
  json->Field("primal_infeasibility", it.primal_infeasibility);
  json->Field("dual_infeasibility", it.dual_infeasibility);
  json->Field("complementarity", it.complementarity);
  json->Field("step_norm", it.step_norm);
  json->Field("step_length", it.step_length);
  json->Field("regularization", it.regularization);
  json->Field("penalty", it.penalty);
  json->Field("line_search_trials", it.line_search_trials);
  json->Field("factorizations", it.factorizations);
  json->Field("note", it.note);
  json->EndObject();
}

void WriteSolverSummaryJson(const SolverSummary& s, JsonWriter* json) {
  json->BeginObject();
  json->Field("backend", s.backend);
  json->Field("termination_type",
              std::string(TerminationTypeToString(s.termination_type)));
  json->Field("message", s.message);
  json->Field("objective", s.objective);
  json->Field("max_constraint_violation", s.max_constraint_violation);
  json->Field("stationarity", s.stationarity);
  json->Field("complementarity", s.complementarity);
  json->Field("unscaled_stationarity", s.unscaled_stationarity);
  json->Field("unscaled_complementarity", s.unscaled_complementarity);
  json->Field("num_iterations", s.num_iterations);
  json->Field("num_objective_evaluations", s.num_objective_evaluations);
  json->Field("num_gradient_evaluations", s.num_gradient_evaluations);
  json->Field("num_constraint_evaluations", s.num_constraint_evaluations);
  json->Field("num_jacobian_evaluations", s.num_jacobian_evaluations);
  json->Field("num_hessian_evaluations", s.num_hessian_evaluations);
  json->Field("num_factorizations", s.num_factorizations);
  json->Field("evaluation_seconds", s.evaluation_seconds);
  json->Field("linear_solver_seconds", s.linear_solver_seconds);
  json->Field("other_seconds", s.other_seconds);
  json->Field("total_seconds", s.total_seconds);
  json->Key("x");
  json->NumberArray(s.x);
  json->Key("constraint_multipliers");
  json->NumberArray(s.constraint_multipliers);
  json->Key("bound_multipliers");
  json->NumberArray(s.bound_multipliers);
  json->Key("iterations");
  json->BeginArray();
  for (const IterationSummary& it : s.iterations) WriteIterationJson(it, json);
  json->EndArray();
  json->EndObject();
}

}  // namespace

std::string SolutionJson(const Study& study, int case_index,
                         const WalkingStepResult& result,
                         int warm_started_from) {
  const StudyCase& c = study.cases[case_index];
  JsonWriter json;
  json.BeginObject();
  json.Field("case", c.id);
  json.Field("study", study.name);
  json.Field("fingerprint", CaseFingerprint(study, case_index));
  json.Key("warm_start_from");
  if (warm_started_from >= 0) {
    json.String(study.cases[warm_started_from].id);
  } else {
    json.Null();
  }
  json.Key("summary");
  WriteRowJson(MakeSummaryRow(c, result), &json);
  json.Field("termination_type",
             std::string(TerminationTypeToString(result.termination_type)));
  json.Field("message", result.message);
  json.Field("converged", result.converged());
  json.Field("total_mass", result.total_mass);
  json.Field("sl", result.sl);
  json.Field("sl_lower", result.sl_lower);
  json.Field("speed", result.speed);
  json.Field("contact_time", result.contact_time);
  json.Field("contact_time_percent", result.contact_time_percent);
  json.Field("f0", result.f0);
  json.Field("cot", result.cot);
  json.Field("max_violation", result.max_violation);
  json.Key("violations");
  json.BeginObject();
  for (const ConstraintFamilyViolation& v : result.violations) {
    json.Field(v.family, v.max_violation);
  }
  json.EndObject();
  json.Field("solve_seconds", result.solve_seconds);
  json.Key("stages");
  json.BeginArray();
  for (const ContinuationStage& stage : result.stages) {
    json.BeginObject();
    json.Field("contact_sharpness", stage.contact_sharpness);
    json.Field("sliding_sharpness", stage.sliding_sharpness);
    json.Field("complementarity_penalty", stage.complementarity_penalty);
    json.Field("restart", stage.restart);
    json.Field("num_nodes", stage.num_nodes);
    json.Field("num_control_points", stage.num_control_points);
    json.Key("summary");
    WriteSolverSummaryJson(stage.summary, &json);
    json.EndObject();
  }
  json.EndArray();
  json.Key("x");
  json.NumberArray(result.x);
  json.Field("num_nodes", static_cast<int>(result.nodes.size()));
  json.Field("nodes", std::string("nodes.csv"));
  json.Field("num_trajectory_samples",
             static_cast<int>(result.trajectory.size()));
  json.Field("trajectory", std::string("trajectory.csv"));
  json.Key("config");
  json.Raw(CaseConfigJson(c));
  json.EndObject();
  return json.str();
}

// ---------------------------------------------------------------------------
// Reading back.

namespace {

double ReadJsonNumber(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return std::nan("");
  double value = 0.0;
  if (!node.IsScalar() || !ParseDouble(node.Scalar(), &value)) {
    throw YAML::Exception(node.Mark(), "not a number");
  }
  return value;
}

std::vector<double> ReadJsonNumbers(const YAML::Node& node) {
  std::vector<double> values;
  if (!node.IsSequence()) return values;
  values.reserve(node.size());
  for (size_t i = 0; i < node.size(); ++i)
    values.push_back(ReadJsonNumber(node[i]));
  return values;
}

std::string ReadJsonString(const YAML::Node& node) {
  if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "not a string");
  return node.Scalar();
}

SummaryRow ReadRow(const YAML::Node& node) {
  SummaryRow row;
  row.case_id = ReadJsonString(node["case"]);
  row.period = ReadJsonNumber(node["period"]);
  row.sl_guess = ReadJsonNumber(node["sl_guess"]);
  row.sl_lower = ReadJsonNumber(node["sl_lower"]);
  row.sl = ReadJsonNumber(node["sl"]);
  row.speed = ReadJsonNumber(node["speed"]);
  row.tc = ReadJsonNumber(node["tc"]);
  row.tc_percent = ReadJsonNumber(node["tc_percent"]);
  row.f0 = ReadJsonNumber(node["f0"]);
  row.cot = ReadJsonNumber(node["cot"]);
  row.status = ReadJsonString(node["status"]);
  row.iterations = static_cast<int>(ReadJsonNumber(node["iterations"]));
  row.solve_seconds = ReadJsonNumber(node["solve_seconds"]);
  row.max_violation = ReadJsonNumber(node["max_violation"]);
  TerminationType type;
  row.success = StringToTerminationType(row.status, &type) && IsSuccess(type);
  const YAML::Node swept = node["swept"];
  if (swept.IsMap()) {
    for (const auto& item : swept) {
      row.swept.push_back({item.first.Scalar(), ReadJsonNumber(item.second)});
    }
  }
  return row;
}

}  // namespace

RunFolder::RunFolder(std::string root) : root_(std::move(root)) {}

std::string RunFolder::CaseDir(const std::string& case_id) const {
  return (fs::path(root_) / "cases" / case_id).string();
}

std::string RunFolder::SolutionPath(const std::string& case_id) const {
  return (fs::path(CaseDir(case_id)) / "solution.json").string();
}

void RunFolder::CheckOwner(const std::string& study_name) const {
  std::error_code code;
  if (!fs::is_directory(root_, code)) {
    if (!Exists(root_)) return;  // Prepare makes it
    throw ConfigError({root_, 0, 0}, "", "not a results folder",
                      "a file, not a folder",
                      "a new or empty folder, or one that walkopt run or "
                      "merge wrote (choose another --out)");
  }
  const std::string stored = StoredStudyName();
  if (!stored.empty()) {
    if (stored == study_name) return;
    throw ConfigError(
        {(fs::path(root_) / "study.json").string(), 0, 0}, "",
        "results of another study",
        "the folder holds study '" + stored + "', not '" + study_name + "'",
        "a new folder, or one of study '" + study_name +
            "' (choose another --out, or delete this folder)");
  }
  std::string other;
  for (fs::directory_iterator it(root_, code), end; !code && it != end;
       it.increment(code)) {
    // A run killed as it wrote study.json leaves the temporary, which
    // Prepare removes.
    const std::string name = it->path().filename().string();
    if (name != "cases" && !IsTemporaryName(name)) {
      other = name;
      break;
    }
  }
  if (code) {
    throw IoError("cannot read folder '" + root_ + "': " + code.message());
  }
  if (!other.empty()) {
    throw ConfigError(
        {root_, 0, 0}, "", "not a results folder",
        "the folder exists and holds '" + other + "', but no study.json",
        "a new or empty folder, or one that walkopt run or "
        "merge wrote (choose another --out)");
  }
}

void RunFolder::Prepare() const {
  MakeDirectories(root_);
  MakeDirectories((fs::path(root_) / "cases").string());
  // Only where walkopt writes: the folder, each case folder and its
  // figures, not in folders of the user's (a .git, a data folder).
  const fs::path root(root_), cases = root / "cases";
  const auto written_by_walkopt = [&](const fs::path& folder) {
    return folder == root || folder.parent_path() == cases ||
           (folder.filename() == "figures" &&
            folder.parent_path().parent_path() == cases);
  };
  std::error_code error;
  std::vector<fs::path> stale;
  for (fs::recursive_directory_iterator it(root_, error), end;
       !error && it != end; it.increment(error)) {
    if (it->is_regular_file(error) &&
        IsTemporaryName(it->path().filename().string()) &&
        written_by_walkopt(it->path().parent_path())) {
      stale.push_back(it->path());
    }
  }
  for (const fs::path& path : stale) fs::remove(path, error);
}

namespace {

// study.json, what a run and a merge write alike.
struct Manifest {
  std::string path;
  std::string study;
  std::string source;
  std::string fingerprint;
  Shard shard;
  std::vector<std::string> cases;
  std::vector<std::string> case_fingerprints;  // parallel to cases
  std::vector<std::string> shard_cases;
  std::vector<std::string> warnings;  // Study::warnings, for the report
};

void WriteStrings(const char* key, const std::vector<std::string>& values,
                  JsonWriter* json) {
  json->Key(key);
  json->BeginArray();
  for (const std::string& value : values) json->String(value);
  json->EndArray();
}

void WriteManifestFile(const Manifest& m, const std::string& folder) {
  JsonWriter json;
  json.BeginObject();
  json.Field("study", m.study);
  json.Field("source", m.source);
  json.Field("fingerprint", m.fingerprint);
  json.Key("shard");
  json.BeginObject();
  json.Field("index", m.shard.index);
  json.Field("count", m.shard.count);
  json.EndObject();
  WriteStrings("cases", m.cases, &json);
  WriteStrings("case_fingerprints", m.case_fingerprints, &json);
  WriteStrings("shard_cases", m.shard_cases, &json);
  WriteStrings("warnings", m.warnings, &json);
  json.EndObject();
  WriteFileAtomically((fs::path(folder) / "study.json").string(), json.str());
}

}  // namespace

void RunFolder::WriteManifest(const Study& study, const Shard& shard,
                              const std::vector<int>& case_indices) const {
  Manifest m;
  m.study = study.name;
  m.source = PrintableText(study.source);
  m.fingerprint = StudyFingerprint(study);
  m.shard = shard;
  for (size_t i = 0; i < study.cases.size(); ++i) {
    m.cases.push_back(study.cases[i].id);
    m.case_fingerprints.push_back(CaseFingerprint(study, static_cast<int>(i)));
  }
  for (int i : case_indices) m.shard_cases.push_back(study.cases[i].id);
  m.warnings = study.warnings;
  WriteManifestFile(m, root_);
}

void RunFolder::WriteCase(const Study& study, int case_index,
                          const WalkingStepResult& result,
                          const std::string& solver_log,
                          int warm_started_from) const {
  const StudyCase& c = study.cases[case_index];
  const fs::path dir = CaseDir(c.id);
  MakeDirectories(dir.string());
  const PlanarModel& model = c.options.model;
  WriteFileAtomically((dir / "config.yaml").string(), CaseConfigYaml(study, c));
  WriteFileAtomically((dir / "trajectory.csv").string(),
                      TrajectoryCsv(model, result.trajectory));
  WriteFileAtomically((dir / "nodes.csv").string(),
                      TrajectoryCsv(model, result.nodes));
  WriteFileAtomically((dir / "solver.log").string(), solver_log);
  // Last: its presence marks the case as finished.
  WriteFileAtomically(
      (dir / "solution.json").string(),
      SolutionJson(study, case_index, result, warm_started_from));
}

bool RunFolder::ReadCase(const std::string& case_id, StoredCase* stored,
                         std::string* error) const {
  const std::string path = SolutionPath(case_id);
  std::error_code code;
  // A file where a folder belongs hides the case (its path reads as
  // missing): it is a broken folder, named.
  for (const fs::path& folder :
       {fs::path(root_) / "cases", fs::path(CaseDir(case_id))}) {
    if (fs::exists(folder, code) && !fs::is_directory(folder, code)) {
      throw IoError(folder.string() + " is a file, not a folder of cases");
    }
  }
  // A folder that cannot be searched hides whether the case finished.
  if (!Exists(path)) {
    if (error != nullptr) *error = "no " + path;
    return false;
  }
  // WriteCase writes solution.json last: without the others the case did
  // not finish here (they were removed or replaced since).
  for (const std::string& name : kCaseFiles) {
    const fs::path file = fs::path(CaseDir(case_id)) / name;
    if (!fs::is_regular_file(file, code)) {
      if (error != nullptr)
        *error = file.string() + " is missing or not a file";
      return false;
    }
  }
  // A file that exists but cannot be read is an I/O failure (IoError), not
  // an unfinished case.
  const std::string text = ReadWholeFile(path);
  try {
    const YAML::Node root = YAML::Load(text);
    stored->row = ReadRow(root["summary"]);
    stored->fingerprint = ReadJsonString(root["fingerprint"]);
    stored->warm_start = WarmStart();
    stored->warm_start.x = ReadJsonNumbers(root["x"]);
    const YAML::Node stages = root["stages"];
    if (stages.IsSequence() && stages.size() > 0) {
      const YAML::Node last = stages[stages.size() - 1]["summary"];
      stored->warm_start.constraint_multipliers =
          ReadJsonNumbers(last["constraint_multipliers"]);
      stored->warm_start.bound_multipliers =
          ReadJsonNumbers(last["bound_multipliers"]);
    }
    if (stored->row.case_id != case_id) {
      if (error != nullptr)
        *error = path + " belongs to case " + stored->row.case_id;
      return false;
    }
  } catch (const YAML::Exception& e) {
    if (error != nullptr) *error = JsonFileError(path, e);
    return false;
  }
  return true;
}

void RunFolder::RemoveSummaries() const {
  RemoveFiles(root_, kSummaryFiles);
}

void RunFolder::WriteSummaries(const std::string& study_name,
                               const std::vector<SummaryRow>& rows) const {
  const fs::path root(root_);
  WriteFileAtomically((root / "summary.csv").string(), SummaryCsv(rows));
  WriteFileAtomically((root / "summary.md").string(),
                      SummaryMarkdown(study_name, rows));
  WriteFileAtomically((root / "summary.json").string(),
                      SummaryJson(study_name, rows));
}

// ---------------------------------------------------------------------------
// Merge.

namespace {

Manifest ReadManifest(const std::string& folder) {
  Manifest manifest;
  manifest.path = (fs::path(folder) / "study.json").string();
  std::error_code code;
  if (!fs::is_directory(folder, code)) {
    throw ConfigError({folder, 0, 0}, "", "not a run folder",
                      Exists(folder) ? "a file" : "no such folder",
                      "a folder written by walkopt run");
  }
  if (!Exists(manifest.path)) {
    throw ConfigError({manifest.path, 0, 0}, "", "not a run folder",
                      "no study.json", "a folder written by walkopt run");
  }
  const std::string text = ReadWholeFile(manifest.path);
  try {
    const YAML::Node root = YAML::Load(text);
    const std::string not_ours = ": not a study.json written by walkopt run";
    if (!root.IsMap()) {
      throw IoError(manifest.path + not_ours + " (empty, or not an object)");
    }
    for (const char* key :
         {"study", "source", "fingerprint", "cases", "case_fingerprints"}) {
      if (!root[key].IsDefined()) {
        throw IoError(manifest.path + not_ours + " (no '" + key + "' entry)");
      }
    }
    for (const char* key : {"cases", "case_fingerprints", "shard_cases"}) {
      if (root[key].IsDefined() && !root[key].IsSequence()) {
        throw IoError(manifest.path + not_ours + " ('" + key +
                      "' is not a list)");
      }
    }
    manifest.study = ReadJsonString(root["study"]);
    manifest.source = ReadJsonString(root["source"]);
    manifest.fingerprint = ReadJsonString(root["fingerprint"]);
    for (const auto& id : root["cases"])
      manifest.cases.push_back(ReadJsonString(id));
    for (const auto& fingerprint : root["case_fingerprints"]) {
      manifest.case_fingerprints.push_back(ReadJsonString(fingerprint));
    }
    if (manifest.case_fingerprints.size() != manifest.cases.size()) {
      throw ConfigError(
          {manifest.path, 0, 0}, "case_fingerprints", "not a run folder",
          std::to_string(manifest.case_fingerprints.size()) +
              " fingerprints for " +
              Counted(static_cast<long>(manifest.cases.size()), "case"),
          "a study.json written by walkopt run");
    }
    for (const auto& id : root["shard_cases"]) {
      manifest.shard_cases.push_back(ReadJsonString(id));
    }
    for (const auto& warning : root["warnings"]) {
      manifest.warnings.push_back(ReadJsonString(warning));
    }
  } catch (const YAML::Exception& e) {
    throw IoError(JsonFileError(manifest.path, e));
  }
  // Ids become folder names under the output: none may leave it.
  std::set<std::string> seen;
  for (const std::string& id : manifest.cases) {
    if (!IsValidCaseId(id) || !seen.insert(id).second) {
      throw IoError(manifest.path + ": bad or duplicate case id '" + id +
                    "' (allowed: 1 to 64 letters, digits, '_', '-', '.', "
                    "other than '.' and '..', once each)");
    }
  }
  for (const std::string& id : manifest.shard_cases) {
    if (!seen.count(id)) {
      throw IoError(manifest.path + ": shard case '" + id +
                    "' is not a case of the study");
    }
  }
  return manifest;
}

void CopyCaseFolder(const std::string& from, const std::string& to) {
  MakeDirectories(to);
  std::error_code error;
  std::vector<fs::path> files;
  for (fs::directory_iterator it(from, error), end; !error && it != end;
       it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (it->is_regular_file(error) && !IsTemporaryName(name) &&
        name != "solution.json") {
      files.push_back(it->path());
    }
  }
  if (error) throw IoError("cannot list '" + from + "': " + error.message());
  for (const fs::path& file : files) {
    WriteFileAtomically((fs::path(to) / file.filename()).string(),
                        ReadWholeFile(file.string()));
  }
  // Last, as in a run: solution.json marks the copy complete.
  const fs::path solution = fs::path(from) / "solution.json";
  WriteFileAtomically((fs::path(to) / "solution.json").string(),
                      ReadWholeFile(solution.string()));
}

}  // namespace

std::vector<SummaryRow> MergeRuns(const std::vector<std::string>& inputs,
                                  const std::string& output_dir) {
  if (inputs.empty()) {
    throw ConfigError({"merge", 0, 0}, "", "nothing to merge", "no folder",
                      "one or more run folders");
  }
  for (size_t k = 0; k < inputs.size(); ++k) {
    for (size_t j = 0; j < k; ++j) {
      std::error_code error;
      if (fs::equivalent(inputs[j], inputs[k], error)) {
        throw ConfigError({inputs[k], 0, 0}, "", "a folder given twice",
                          "the same folder as '" + inputs[j] + "'",
                          "each shard's folder once");
      }
    }
  }
  std::vector<Manifest> manifests;
  for (const std::string& input : inputs)
    manifests.push_back(ReadManifest(input));
  for (const Manifest& m : manifests) {
    if (m.fingerprint != manifests[0].fingerprint) {
      throw ConfigError(
          {m.path, 0, 0}, "", "runs of different studies",
          "study '" + m.study + "' (fingerprint " + m.fingerprint + ")",
          "runs of study '" + manifests[0].study + "' (fingerprint " +
              manifests[0].fingerprint + "), as in " + manifests[0].path);
    }
  }
  // For each case, the first folder that holds it finished from the
  // study's config: a folder a run of another config was stopped in may
  // hold a case solved from the old one.
  std::vector<SummaryRow> rows;
  std::vector<std::string> missing;
  std::vector<std::pair<std::string, std::string>> copies;
  for (size_t c = 0; c < manifests[0].cases.size(); ++c) {
    const std::string& id = manifests[0].cases[c];
    bool found = false;
    std::string foreign, unreadable;
    for (size_t k = 0; k < inputs.size() && !found; ++k) {
      RunFolder folder(inputs[k]);
      StoredCase stored;
      std::string why;
      if (!folder.ReadCase(id, &stored, &why)) {
        // A solution.json that is there but does not read, or whose case
        // lacks a file, is a broken case, not a missing one.
        std::error_code code;
        if (unreadable.empty() && fs::exists(folder.SolutionPath(id), code)) {
          unreadable = why;
        }
        continue;
      }
      if (stored.fingerprint != manifests[0].case_fingerprints[c]) {
        if (foreign.empty()) foreign = folder.SolutionPath(id);
        continue;
      }
      rows.push_back(stored.row);
      copies.push_back({folder.CaseDir(id), RunFolder(output_dir).CaseDir(id)});
      found = true;
    }
    if (!found && !foreign.empty()) {
      throw ConfigError(
          {foreign, 0, 0}, "", "results of another config",
          "case '" + id + "' solved from a different config or warm start",
          "results of this study's config (rerun the case's "
          "shard, or run with --resume into that folder)");
    }
    if (!found && !unreadable.empty()) {
      throw IoError("case '" + id + "' cannot be merged: " + unreadable);
    }
    if (!found) missing.push_back(id);
  }
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 10; ++i) {
      list += (i ? ", " : "") + missing[i];
    }
    if (missing.size() > 10) list += ", ...";
    throw ConfigError(
        {inputs[0], 0, 0}, "", "incomplete merge",
        std::to_string(missing.size()) + " of " +
            Counted(static_cast<long>(manifests[0].cases.size()), "case") +
            " missing from every folder (" + list + ")",
        "the folders of every shard of the study (finish "
        "missing shards with `walkopt run --resume`)");
  }
  const FolderLock lock(output_dir);
  RunFolder out(output_dir);
  out.CheckOwner(manifests[0].study);
  out.Prepare();
  // As a run does: a merge stopped part way leaves no summaries of an
  // earlier one beside the cases it copied.
  out.RemoveSummaries();
  for (const auto& copy : copies) {
    std::error_code error;
    if (fs::exists(copy.second, error) &&
        fs::equivalent(copy.first, copy.second, error)) {
      continue;
    }
    CopyCaseFolder(copy.first, copy.second);
  }
  Manifest merged = manifests[0];
  // Every folder's, once: a folder of an earlier version has none.
  for (const Manifest& m : manifests) {
    for (const std::string& warning : m.warnings) {
      if (std::find(merged.warnings.begin(), merged.warnings.end(), warning) ==
          merged.warnings.end()) {
        merged.warnings.push_back(warning);
      }
    }
  }
  merged.shard = Shard{1, 1};
  merged.shard_cases = merged.cases;
  WriteManifestFile(merged, output_dir);
  out.WriteSummaries(manifests[0].study, rows);
  return rows;
}

void RunFolder::RemoveCase(const std::string& case_id) const {
  const std::string dir = CaseDir(case_id);
  // solution.json first: stopped part way, no case looks finished.
  std::vector<std::string> files = {"solution.json"};
  files.insert(files.end(), kCaseFiles.begin(), kCaseFiles.end());
  RemoveFiles(dir, files);
  std::error_code ignored;
  fs::remove_all(fs::path(dir) / "figures", ignored);
}

void RunFolder::RemoveRun() const {
  const Manifest manifest = ReadManifest(root_);
  std::error_code code;
  for (fs::directory_iterator it(root_, code), end; !code && it != end;
       it.increment(code)) {
    const std::string name = it->path().filename().string();
    const bool ours = name == "cases" || name == "study.json" ||
                      std::count(kSummaryFiles.begin(), kSummaryFiles.end(),
                                 name) > 0 ||
                      IsTemporaryName(name);
    if (!ours) {
      throw ConfigError({root_, 0, 0}, "", "not only walkopt's results",
                        "'" + name + "' beside the results of study '" +
                            manifest.study + "'",
                        "a folder that holds only walkopt's results (move "
                        "that file, or choose another --out)");
    }
  }
  if (code) {
    throw IoError("cannot read folder '" + root_ + "': " + code.message());
  }
  std::error_code ignored;
  for (const std::string& id : manifest.cases) {
    RemoveCase(id);
    fs::remove(CaseDir(id), ignored);  // only when nothing else is in it
  }
  RemoveSummaries();
  RemoveFiles(root_, {"study.json"});
  fs::remove(fs::path(root_) / "cases", ignored);
}

std::string RunFolder::StoredStudyName() const {
  if (!Exists(fs::path(root_) / "study.json")) return "";
  return ReadManifest(root_).study;
}

}  // namespace walkopt
