// Study: sharding and the resolved-config writers. Loading is in
// config_loader.cc.
#include "walkopt/study.h"

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "config_loader.h"
#include "json_writer.h"
#include "number_format.h"
#include "option_keys.h"

namespace walkopt {

int Study::FindCase(const std::string& id) const {
  for (size_t i = 0; i < cases.size(); ++i) {
    if (cases[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace

bool Study::IsValid(std::string* error) const {
  std::set<std::string> ids;
  for (size_t i = 0; i < cases.size(); ++i) {
    const StudyCase& c = cases[i];
    const std::string what =
        "Study: case " + std::to_string(i) + " ('" + c.id + "'): ";
    if (!IsValidCaseId(c.id)) {
      return Fail(error, what +
                             "the id must be 1 to 64 characters of "
                             "[A-Za-z0-9_.-], other than '.' and '..'");
    }
    if (!ids.insert(c.id).second) {
      return Fail(error, what + "the id of an earlier case");
    }
    if (c.warm_start_source < -1 ||
        c.warm_start_source >= static_cast<int>(i)) {
      return Fail(error, what + "warm_start_source " +
                             std::to_string(c.warm_start_source) +
                             ": need -1 or the index of an earlier case");
    }
  }
  return true;
}

// ---------------------------------------------------------------------------
// Sharding.

namespace {

bool ParsePositive(const std::string& text, int* value) {
  return ParseInt(text, value) && *value >= 0 && text[0] != '+' &&
         text[0] != '-';
}

}  // namespace

bool ParseShard(const std::string& text, Shard* shard, std::string* error) {
  const size_t slash = text.find('/');
  int index = 0, count = 0;
  if (slash == std::string::npos ||
      !ParsePositive(text.substr(0, slash), &index) ||
      !ParsePositive(text.substr(slash + 1), &count)) {
    return Fail(error, "--shard '" + text +
                           "': expected K/N with integers 1 <= K <= N <= "
                           "2147483647, e.g. 2/8");
  }
  const Shard parsed{index, count};
  if (!parsed.IsValid(nullptr)) {
    return Fail(error, "--shard '" + text + "': need 1 <= K <= N");
  }
  *shard = parsed;
  return true;
}

bool ShardFromEnvironment(Shard* shard, std::string* error) {
  if (error != nullptr) error->clear();
  const char* id_text = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count_text = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (id_text == nullptr || count_text == nullptr) return false;
  const char* min_text = std::getenv("SLURM_ARRAY_TASK_MIN");
  const char* step_text = std::getenv("SLURM_ARRAY_TASK_STEP");
  int id = 0, count = 0, min = 0, step = 1;
  const bool ok = ParsePositive(id_text, &id) &&
                  ParsePositive(count_text, &count) &&
                  (min_text == nullptr || ParsePositive(min_text, &min)) &&
                  (step_text == nullptr || ParsePositive(step_text, &step));
  if (!ok || count < 1 || step < 1 || id < min || (id - min) % step != 0 ||
      (id - min) / step >= count) {
    return Fail(error,
                std::string("inconsistent Slurm array variables: "
                            "SLURM_ARRAY_TASK_ID=") +
                    id_text + " SLURM_ARRAY_TASK_COUNT=" + count_text +
                    " SLURM_ARRAY_TASK_MIN=" + (min_text ? min_text : "") +
                    " SLURM_ARRAY_TASK_STEP=" + (step_text ? step_text : ""));
  }
  shard->index = (id - min) / step + 1;
  shard->count = count;
  return true;
}

bool Shard::IsValid(std::string* error) const {
  if (count >= 1 && index >= 1 && index <= count) return true;
  return Fail(error, "shard " + std::to_string(index) + "/" +
                         std::to_string(count) + ": need 1 <= K <= N");
}

std::vector<int> ShardCaseIndices(const Study& study, const Shard& shard) {
  std::string error;
  if (!shard.IsValid(&error)) throw std::invalid_argument(error);
  // Each case belongs to the chain of its first warm-start ancestor; chains
  // are dealt round-robin in the order of their first case, so cases
  // without warm starts are simply dealt one by one.
  const int n = static_cast<int>(study.cases.size());
  std::vector<int> chain(n, -1);
  std::map<int, int> chain_number;  // root case -> chain index
  std::vector<int> indices;
  for (int i = 0; i < n; ++i) {
    const int source = study.cases[i].warm_start_source;
    const int root = (source >= 0 && source < i) ? chain[source] : i;
    chain[i] = root;
    const auto inserted =
        chain_number.emplace(root, static_cast<int>(chain_number.size()));
    if (inserted.first->second % shard.count == shard.index - 1) {
      indices.push_back(i);
    }
  }
  return indices;
}

// ---------------------------------------------------------------------------
// Resolved configs.

namespace {

// A link reference in a written config.
std::string LinkName(const PlanarModel& model, int index,
                     const std::string& none) {
  return index < 0 ? none : model.links()[index].name;
}

void WriteModelYaml(const PlanarModel& model, std::ostringstream& out) {
  out << "model:\n";
  out << "  name: " << QuoteString(model.name()) << "\n";
  out << "  gravity: " << FormatDouble(model.gravity()) << "\n";
  out << "  tip_link: " << LinkName(model, model.tip_link(), "") << "\n";
  out << "  links:\n";
  for (const Link& link : model.links()) {
    out << "    - name: " << link.name << "\n";
    out << "      parent: " << LinkName(model, link.parent, "root") << "\n";
    out << "      length: " << FormatDouble(link.length) << "\n";
    out << "      mass: " << FormatDouble(link.mass) << "\n";
    out << "      mass_position: " << FormatDouble(link.mass_position) << "\n";
    out << "      inertia: " << FormatDouble(link.inertia) << "\n";
    if (!std::isinf(link.joint_min)) {
      out << "      joint_min: " << FormatDouble(link.joint_min) << "\n";
    }
    if (!std::isinf(link.joint_max)) {
      out << "      joint_max: " << FormatDouble(link.joint_max) << "\n";
    }
    out << "      mirror: " << LinkName(model, link.mirror, "none") << "\n";
    out << "      mirror_reversed: "
        << (link.mirror_reversed ? "true" : "false") << "\n";
    out << "      attach_to_parent_proximal: "
        << (link.attach_to_parent_proximal ? "true" : "false") << "\n";
  }
}

void WriteModelJson(const PlanarModel& model, JsonWriter* json) {
  json->Key("model");
  json->BeginObject();
  json->Field("name", model.name());
  json->Field("gravity", model.gravity());
  json->Field("tip_link", LinkName(model, model.tip_link(), ""));
  json->Field("total_mass", model.total_mass());
  json->Key("links");
  json->BeginArray();
  for (const Link& link : model.links()) {
    json->BeginObject();
    json->Field("name", link.name);
    json->Field("parent", LinkName(model, link.parent, "root"));
    json->Field("length", link.length);
    json->Field("mass", link.mass);
    json->Field("mass_position", link.mass_position);
    json->Field("inertia", link.inertia);
    json->Field("joint_min", link.joint_min);  // null when unlimited
    json->Field("joint_max", link.joint_max);
    json->Field("mirror", LinkName(model, link.mirror, "none"));
    json->Field("mirror_reversed", link.mirror_reversed);
    json->Field("attach_to_parent_proximal", link.attach_to_parent_proximal);
    json->EndObject();
  }
  json->EndArray();
  json->EndObject();
}

// The name of a case's resolved config: with the study's, a rerun would go
// into the study's folder and replace the study with its one case. The
// case's whole id keeps the cases' names apart, within the 64 characters a
// name may have; the study's name is shortened to fit.
std::string RerunName(const std::string& study, const std::string& id) {
  const size_t room = id.size() < 63 ? 63 - id.size() : 0;
  std::string name = room > 0 ? study.substr(0, room) + "-" + id : id;
  if (name == study) name[0] = name[0] == '_' ? 'x' : '_';
  return name;
}

}  // namespace

std::string CaseConfigYaml(const Study& study, const StudyCase& study_case) {
  std::ostringstream out;
  out << "# The resolved config of case '" << study_case.id << "' of study '"
      << study.name << "' (from " << PrintableText(study.source) << ").\n"
      << "# `walkopt run` on this file reruns exactly this case"
      << (study.warm_start ? " (from the automatic initial guess, not "
                             "warm-started)"
                           : "")
      << ",\n# as a study of its own: its default folder is not the study's.\n";
  out << "name: " << RerunName(study.name, study_case.id) << "\n";
  if (!study.description.empty()) {
    out << "description: " << QuoteString(study.description) << "\n";
  }
  WriteModelYaml(study_case.options.model, out);
  std::string section;
  for (const OptionKey& key : OptionKeys()) {
    if (key.section != section) {
      section = key.section;
      out << section << ":\n";
    }
    out << "  " << key.name << ": " << key.ValueText(study_case.options)
        << "\n";
  }
  out << "cases:\n  - id: " << study_case.id << "\n";
  return out.str();
}

std::string CaseConfigJson(const StudyCase& study_case) {
  JsonWriter json;
  json.BeginObject();
  WriteModelJson(study_case.options.model, &json);
  std::string section;
  for (const OptionKey& key : OptionKeys()) {
    if (key.section != section) {
      if (!section.empty()) json.EndObject();
      section = key.section;
      json.Key(section);
      json.BeginObject();
    }
    WalkingStepOptions& o = const_cast<WalkingStepOptions&>(study_case.options);
    json.Key(key.name);
    switch (key.type) {
      case OptionType::kDouble:
        json.Number(key.number(o));
        break;
      case OptionType::kInt:
        json.Integer(key.integer(o));
        break;
      case OptionType::kBool:
        json.Bool(key.boolean(o));
        break;
      case OptionType::kEnum:
        json.String(key.get_choice(o));
        break;
    }
  }
  json.EndObject();
  json.EndObject();
  return json.str();
}

}  // namespace walkopt
