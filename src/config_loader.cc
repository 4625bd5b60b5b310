// LoadStudy: YAML text -> validated Study. Every check reports the first
// problem as one ConfigError; nothing is guessed.
//
// yaml-cpp 0.7 accepts duplicate keys silently and converts quoted strings
// to numbers, so the loader walks the node tree itself: it checks
// duplicates, known keys, tags (a quoted "0.5" is a string), finiteness and
// ranges, and keeps each value's mark for the message.
#include "config_loader.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

#include "number_format.h"
#include "option_keys.h"
#include "walkopt/config_error.h"
#include "walkopt/walking_step_problem.h"

namespace walkopt {

// ---------------------------------------------------------------------------
// ConfigError.

std::string ConfigLocation::ToString() const {
  std::string text = source;
  if (line > 0) {
    text += ":" + std::to_string(line);
    if (column > 0) text += ":" + std::to_string(column);
  }
  return text;
}

namespace {

// Far above any study file (the largest in configs/ is a few kB).
constexpr std::uintmax_t kMaxConfigBytes = 16u << 20;

std::string ComposeMessage(const ConfigLocation& location,
                           const std::string& key_path,
                           const std::string& problem, const std::string& found,
                           const std::string& allowed,
                           const std::string& hint) {
  std::string message = location.ToString() + ": ";
  if (!key_path.empty()) message += key_path + ": ";
  message += problem;
  if (!found.empty()) message += ": found " + found;
  if (!allowed.empty()) message += "; allowed: " + allowed;
  if (!hint.empty()) message += " (" + hint + ")";
  // One line, whatever yaml-cpp's text or a quoted value holds.
  for (char& c : message) {
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  }
  return message;
}

// The length of the UTF-8 sequence at text[i], or 0 when it is not one
// (overlong forms, surrogates and code points above U+10FFFF included).
size_t Utf8Length(const std::string& text, size_t i) {
  const auto byte = [&](size_t k) {
    return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u;
  };
  const unsigned c = byte(i);
  if (c < 0x80) return 1;
  const auto continuation = [&](size_t k) { return (byte(k) & 0xC0) == 0x80; };
  if (c >= 0xC2 && c <= 0xDF) return continuation(i + 1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    const unsigned c1 = byte(i + 1);
    if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 > 0x9F)) return 0;
    return continuation(i + 1) && continuation(i + 2) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    const unsigned c1 = byte(i + 1);
    if ((c == 0xF0 && c1 < 0x90) || (c == 0xF4 && c1 > 0x8F)) return 0;
    return continuation(i + 1) && continuation(i + 2) && continuation(i + 3)
               ? 4
               : 0;
  }
  return 0;
}

}  // namespace

ConfigError::ConfigError(ConfigLocation location, std::string key_path,
                         std::string problem, std::string found,
                         std::string allowed, std::string hint)
    : std::runtime_error(
          ComposeMessage(location, key_path, problem, found, allowed, hint)),
      location_(std::move(location)),
      key_path_(std::move(key_path)),
      problem_(std::move(problem)),
      found_(std::move(found)),
      allowed_(std::move(allowed)),
      hint_(std::move(hint)) {}

// ---------------------------------------------------------------------------
// Small helpers shared with the writers.

std::string PrintableText(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const size_t length = Utf8Length(text, i);
    if (length == 0 || (c < 0x20 && c != '\t') || c == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02X", c);
      out += hex;
      ++i;
    } else {
      out.append(text, i, length);
      i += length;
    }
  }
  return out;
}

std::string QuoteString(const std::string& text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
          out += buffer;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

bool IsValidCaseId(const std::string& id) {
  if (id.empty() || id.size() > 64 || id == "." || id == "..") return false;
  for (char c : id) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
          c == '.')) {
      return false;
    }
  }
  return true;
}

std::string DefaultStudyName(const std::string& path) {
  std::string stem = path;
  const size_t slash = stem.find_last_of('/');
  if (slash != std::string::npos) stem = stem.substr(slash + 1);
  const size_t dot = stem.find_last_of('.');
  if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
  for (char& c : stem) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
          c == '.')) {
      c = '_';
    }
  }
  if (stem.empty() || stem == "." || stem == "..") stem = "study";
  return stem.substr(0, 64);
}

std::string ReadConfigFile(const std::string& path) {
  const ConfigLocation where{path, 0, 0};
  // An ifstream opens a folder and reads it as empty.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    throw ConfigError(where, "", "cannot read file", "a directory",
                      "a readable YAML file");
  }
  // A device or a pipe (/dev/zero) could be read forever.
  const auto status = std::filesystem::status(path, ignored);
  if (std::filesystem::exists(status) &&
      !std::filesystem::is_regular_file(status)) {
    throw ConfigError(where, "", "cannot read file", "not a regular file",
                      "a readable YAML file");
  }
  const auto size = std::filesystem::file_size(path, ignored);
  if (!ignored && size > kMaxConfigBytes) {
    throw ConfigError(where, "", "file too large",
                      std::to_string(size) + " bytes",
                      "at most " + std::to_string(kMaxConfigBytes) + " bytes");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int code = errno;
    throw ConfigError(where, "", "cannot read file",
                      code != 0 ? std::strerror(code) : "cannot open",
                      "a readable YAML file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw ConfigError(where, "", "cannot read file", "a read error",
                      "a readable YAML file");
  }
  return text.str();
}

namespace {

// Cases whose legs differ: allowed (a model of one's own may mean it), but
// the step's symmetry rows then describe no periodic gait.
std::vector<std::string> AsymmetryWarnings(
    const std::vector<StudyCase>& cases) {
  std::vector<std::pair<std::string, std::string>> problems;
  for (const StudyCase& c : cases) {
    std::string why;
    if (c.options.model.IsSymmetric(&why)) continue;
    problems.push_back(
        {c.id, why + ": the legs differ, so the step's symmetry rows describe "
                     "no periodic gait of this model (docs/model.md, Mirror "
                     "data)"});
  }
  return CaseProblemLines(problems);
}

// ---------------------------------------------------------------------------
// Node inspection.

constexpr int kMaxDepth = 64;
constexpr size_t kMaxCases = 100000;
// Aliases share their anchor's nodes, so a small file can expand to
// billions (9 aliases of 9 aliases of ...): the walk counts every visit.
constexpr long kMaxExpandedNodes = 2000000;

const char kAllowedLinkName[] = "letters, digits, '_' and '-'";

struct Context {
  std::string source;
  bool has_lines = true;  // false for --set values, parsed on their own
  const std::string* text = nullptr;  // the file's text, when has_lines

  ConfigLocation At(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (!has_lines || mark.is_null() || mark.line < 0) return {source, 0, 0};
    return {source, mark.line + 1, mark.column + 1};
  }
};

// A value together with the mark to report: for a null value yaml-cpp's mark
// points past the key, so the key's mark is used instead.
struct Entry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};

bool IsPlainScalar(const YAML::Node& node) {
  return node.IsScalar() && node.Tag() == "?";
}

// A tag other than quotes' ("!"), as written: "!!float" for YAML's own
// types, else the tag itself.
std::string WrittenTag(const std::string& tag) {
  const std::string core = "tag:yaml.org,2002:";
  return tag.rfind(core, 0) == 0 ? "!!" + tag.substr(core.size()) : tag;
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing (null)";
  if (node.IsMap()) return node.size() == 0 ? "an empty map" : "a map";
  if (node.IsSequence()) return node.size() == 0 ? "an empty list" : "a list";
  std::string text = node.Scalar();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  if (IsPlainScalar(node)) return "'" + text + "'";
  if (node.Tag() != "!") {
    // walkopt reads a scalar by its key, never by its tag.
    return "'" + text + "' tagged " + WrittenTag(node.Tag()) +
           " (write values without tags)";
  }
  return "a string " + QuoteString(text);
}

std::string Join(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& word : words)
    text += (text.empty() ? "" : ", ") + word;
  return text;
}

// Whether the quoted scalar opening at text[pos] has no closing quote:
// yaml-cpp (0.7) then reads the rest of the file into it, silently.
bool UnterminatedQuote(const std::string& text, size_t pos) {
  const char quote = text[pos];
  for (size_t i = pos + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;  // an escape: the next character is not the closing quote
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' is a quote inside a single-quoted scalar
        continue;
      }
      return false;
    }
  }
  return true;
}

void CheckQuote(const Context& context, const YAML::Node& node,
                const std::string& path) {
  if (context.text == nullptr || !node.IsScalar() || node.Tag() != "!") {
    return;
  }
  const YAML::Mark mark = node.Mark();
  if (mark.is_null() || mark.pos < 0) return;
  const size_t pos = static_cast<size_t>(mark.pos);
  if (pos >= context.text->size()) return;
  const char quote = (*context.text)[pos];
  if ((quote == '"' || quote == '\'') &&
      UnterminatedQuote(*context.text, pos)) {
    throw ConfigError(context.At(node), path, "YAML syntax error",
                      std::string("a ") + quote + " that is never closed",
                      "a quoted string closed on the same line or a later "
                      "one");
  }
}

// A model's list of links, at the top level or in a case entry.
bool IsLinkList(const std::string& path) {
  if (path == "model.links") return true;
  const std::string tail = "].model.links";
  if (path.rfind("cases[", 0) != 0 || path.size() <= 6 + tail.size() ||
      path.compare(path.size() - tail.size(), tail.size(), tail) != 0) {
    return false;
  }
  const std::string index = path.substr(6, path.size() - 6 - tail.size());
  return index.find_first_not_of("0123456789") == std::string::npos;
}

// One entry of a list of links, as messages name it: by the link's name
// (model.links.right_thigh), which is how the file tells links apart and
// how sweeps and --set write their keys; by its position only when it
// has no usable name.
std::string LinkEntryPath(const std::string& list_path, const YAML::Node& item,
                          size_t index) {
  const std::string position = list_path + "[" + std::to_string(index) + "]";
  if (!item.IsMap()) return position;
  std::string name;
  for (const auto& entry : item) {
    if (!entry.first.IsScalar() || entry.first.Scalar() != "name") continue;
    if (!name.empty()) return position;  // named twice: no one name
    if (!entry.second.IsScalar()) return position;
    name = entry.second.Scalar();
    if (!PlanarModel::IsValidLinkName(name)) return position;
  }
  return name.empty() ? position : list_path + "." + name;
}

// A key path of a deeply nested node, its middle left out.
std::string ShortPath(const std::string& path) {
  constexpr size_t kHead = 60, kTail = 30;
  if (path.size() <= kHead + kTail + 5) return path;
  return path.substr(0, kHead) + " ... " + path.substr(path.size() - kTail);
}

// Duplicate keys, non-scalar keys, unclosed quotes, excessive nesting and
// alias expansion, over the whole tree; `visited` counts the nodes walked so
// far, `ancestors` are the nodes above this one.
void CheckTree(const Context& context, const YAML::Node& node,
               const std::string& path, int depth, long* visited,
               std::vector<YAML::Node>* ancestors) {
  const bool cycle =
      (node.IsMap() || node.IsSequence()) &&
      std::any_of(ancestors->begin(), ancestors->end(),
                  [&](const YAML::Node& above) { return above.is(node); });
  if (cycle) {
    throw ConfigError(context.At(node), path, "recursive alias",
                      "an alias inside the node it names",
                      "aliases of nodes outside themselves");
  }
  if (depth > kMaxDepth) {
    throw ConfigError(context.At(node), ShortPath(path), "nested too deeply",
                      "more than " + std::to_string(kMaxDepth) + " levels",
                      "the structure of docs/config.md");
  }
  ancestors->push_back(node);
  if (++*visited > kMaxExpandedNodes) {
    throw ConfigError(context.At(node), path, "document too large",
                      "more than " + std::to_string(kMaxExpandedNodes) +
                          " values once its aliases are expanded",
                      "aliases that expand to fewer values");
  }
  CheckQuote(context, node, path);
  if (node.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& item : node) {
      const YAML::Node& key = item.first;
      CheckQuote(context, key, path);
      if (!key.IsScalar()) {
        throw ConfigError(context.At(key), path, "wrong type",
                          Describe(key) + " as a key", "a plain key name");
      }
      const std::string child =
          path.empty() ? key.Scalar() : path + "." + key.Scalar();
      const auto inserted = seen.emplace(key.Scalar(), key.Mark());
      if (!inserted.second) {
        const YAML::Mark first = inserted.first->second;
        throw ConfigError(context.At(key), child, "duplicate key",
                          "'" + key.Scalar() + "' again (first at line " +
                              std::to_string(first.line + 1) + ", column " +
                              std::to_string(first.column + 1) + ")",
                          "each key once per map");
      }
      CheckTree(context, item.second, child, depth + 1, visited, ancestors);
    }
  } else if (node.IsSequence()) {
    const bool links = IsLinkList(path);
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string child = links ? LinkEntryPath(path, node[i], i)
                                      : path + "[" + std::to_string(i) + "]";
      CheckTree(context, node[i], child, depth + 1, visited, ancestors);
    }
  }
  ancestors->pop_back();
}

// The entries of a map, each key checked against `allowed`.
std::vector<Entry> Entries(const Context& context, const YAML::Node& map,
                           const YAML::Node& map_key, const std::string& path,
                           const std::vector<std::string>& allowed) {
  if (!map.IsMap()) {
    const YAML::Node& where = map.IsNull() ? map_key : map;
    throw ConfigError(context.At(where), path, "wrong type", Describe(map),
                      "a map of " + Join(allowed));
  }
  std::vector<Entry> entries;
  for (const auto& item : map) {
    const std::string key = item.first.Scalar();
    const std::string child = path.empty() ? key : path + "." + key;
    bool known = false;
    for (const std::string& name : allowed) known = known || name == key;
    if (!known) {
      std::string hint;
      const std::string match = ClosestMatch(key, allowed);
      if (!match.empty()) {
        hint = "did you mean '" + match + "'?";
      } else {
        // A key put in the wrong section: task.mu_static -> contact.mu_static.
        for (const OptionKey& option : OptionKeys()) {
          if (option.name == key) {
            hint = "did you mean '" + option.path() + "'?";
            break;
          }
        }
      }
      throw ConfigError(context.At(item.first), child, "unknown key",
                        "'" + key + "'", Join(allowed), hint);
    }
    entries.push_back({key, item.first, item.second});
  }
  return entries;
}

const YAML::Node& WhereOf(const Entry& entry) {
  return entry.value.IsNull() ? entry.key_node : entry.value;
}

// ---------------------------------------------------------------------------
// Typed scalars.

// The infinities (YAML's .inf, -.inf) a number key takes besides its range.
enum class Infinities {
  kNone,
  kBoth,      // joint limits: no limit on either side
  kPositive,  // a limit that +inf lifts (solver.max_seconds)
};

double ReadNumber(const Context& context, const YAML::Node& value,
                  const YAML::Node& where, const std::string& path,
                  const OptionRange& range, const std::string& allowed,
                  Infinities infinities = Infinities::kNone) {
  double number = 0.0;
  if (!IsPlainScalar(value) || !ParseDouble(value.Scalar(), &number)) {
    throw ConfigError(context.At(where), path, "wrong type", Describe(value),
                      allowed);
  }
  if (std::isnan(number) ||
      (std::isinf(number) && infinities == Infinities::kNone)) {
    // Where an infinity is allowed, only NaN comes here.
    throw ConfigError(context.At(where), path,
                      infinities == Infinities::kNone ? "not a finite number"
                                                      : "not a number",
                      Describe(value), allowed);
  }
  const bool allowed_infinity =
      std::isinf(number) && (infinities == Infinities::kBoth || number > 0);
  if (!allowed_infinity && !range.Contains(number)) {
    throw ConfigError(context.At(where), path, "value out of range",
                      value.Scalar(), allowed);
  }
  return number;
}

// model.gravity, in the file and in sweeps and overrides alike.
double ReadGravity(const Context& context, const YAML::Node& value,
                   const YAML::Node& where, const std::string& path) {
  return ReadNumber(context, value, where, path, GravityRange(),
                    "a number " + GravityRange().ToString() +
                        " (m/s^2; f0 and COT divide by it)");
}

int ReadInteger(const Context& context, const YAML::Node& value,
                const YAML::Node& where, const std::string& path,
                const OptionRange& range, const std::string& allowed) {
  int number = 0;
  double real = 0.0;
  if (IsPlainScalar(value) && ParseInt(value.Scalar(), &number)) {
    if (!range.Contains(number)) {
      throw ConfigError(context.At(where), path, "value out of range",
                        value.Scalar(), allowed);
    }
    return number;
  }
  if (IsPlainScalar(value) && ParseDouble(value.Scalar(), &real)) {
    // An integer written as 19.0 or 1e8 is that integer.
    const bool integral = std::isfinite(real) && std::floor(real) == real;
    const bool fits = integral && std::abs(real) <= 2147483647.0;
    if (fits && range.Contains(real)) return static_cast<int>(real);
    throw ConfigError(context.At(where), path,
                      integral ? "value out of range" : "wrong type",
                      value.Scalar(), allowed);
  }
  throw ConfigError(context.At(where), path, "wrong type", Describe(value),
                    allowed);
}

bool ReadBool(const Context& context, const YAML::Node& value,
              const YAML::Node& where, const std::string& path) {
  if (IsPlainScalar(value)) {
    const std::string& text = value.Scalar();
    if (text == "true" || text == "True" || text == "TRUE") return true;
    if (text == "false" || text == "False" || text == "FALSE") return false;
  }
  throw ConfigError(context.At(where), path, "wrong type", Describe(value),
                    "true or false");
}

std::string ReadString(const Context& context, const YAML::Node& value,
                       const YAML::Node& where, const std::string& path,
                       const std::string& allowed) {
  if (!value.IsScalar()) {
    throw ConfigError(context.At(where), path, "wrong type", Describe(value),
                      allowed);
  }
  return value.Scalar();
}

std::string ReadChoice(const Context& context, const YAML::Node& value,
                       const YAML::Node& where, const std::string& path,
                       const std::vector<std::string>& choices) {
  std::string allowed;
  for (const std::string& c : choices)
    allowed += (allowed.empty() ? "" : " | ") + c;
  const std::string text = ReadString(context, value, where, path, allowed);
  for (const std::string& choice : choices) {
    if (choice == text) return text;
  }
  const std::string match = ClosestMatch(text, choices);
  throw ConfigError(context.At(where), path, "value not allowed",
                    Describe(value), allowed,
                    match.empty() ? "" : "did you mean '" + match + "'?");
}

// ---------------------------------------------------------------------------
// One case under construction.

struct CaseBuild {
  std::string id;
  ConfigLocation id_location;
  std::string id_path = "cases[].id";
  WalkingStepOptions options;
  std::map<std::string, ConfigLocation> origins;  // key path -> last setter
  std::vector<SweptValue> swept;
  int warm_start_source = -1;
};

void SetOption(const Context& context, const OptionKey& key,
               const YAML::Node& value, const YAML::Node& where,
               const std::string& error_path, CaseBuild* build) {
  const std::string allowed = key.AllowedText();
  switch (key.type) {
    case OptionType::kDouble:
      key.number(build->options) = ReadNumber(
          context, value, where, error_path, key.range, allowed,
          key.infinity_is_no_limit ? Infinities::kPositive : Infinities::kNone);
      break;
    case OptionType::kInt:
      key.integer(build->options) =
          ReadInteger(context, value, where, error_path, key.range, allowed);
      break;
    case OptionType::kBool:
      key.boolean(build->options) = ReadBool(context, value, where, error_path);
      break;
    case OptionType::kEnum:
      key.set_choice(build->options, ReadChoice(context, value, where,
                                                error_path, key.choices));
      break;
  }
  build->origins[key.path()] = context.At(where);
}

// A number key's value; a boolean's as 1 or 0.
double NumericValue(const OptionKey& key, const WalkingStepOptions& options) {
  WalkingStepOptions& o = const_cast<WalkingStepOptions&>(options);
  switch (key.type) {
    case OptionType::kInt:
      return key.integer(o);
    case OptionType::kBool:
      return key.boolean(o) ? 1.0 : 0.0;
    default:
      return key.number(o);
  }
}

std::vector<std::string> SectionKeyNames(const std::string& section) {
  std::vector<std::string> names;
  for (const OptionKey& key : OptionKeys()) {
    if (key.section == section) names.push_back(key.name);
  }
  return names;
}

// ---------------------------------------------------------------------------
// The model section.

std::vector<std::string> LinkNames(const std::vector<Link>& links) {
  std::vector<std::string> names;
  for (const Link& link : links) names.push_back(link.name);
  return names;
}

int FindLink(const std::vector<Link>& links, const std::string& name) {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// A link name given as a reference (parent, mirror, tip_link).
int ReadLinkReference(const Context& context, const Entry& entry,
                      const std::string& path,
                      const std::vector<std::string>& names, int limit,
                      const std::string& none_word) {
  std::vector<std::string> candidates(names.begin(), names.begin() + limit);
  std::string allowed = none_word.empty() ? std::string() : none_word + " or ";
  // The first link has no earlier link to name.
  if (candidates.empty()) {
    allowed = none_word.empty() ? "a link name" : none_word;
  } else {
    allowed += "a link name: " + Join(candidates);
  }
  const std::string text =
      ReadString(context, entry.value, WhereOf(entry), path, allowed);
  if (!none_word.empty() && text == none_word) return -1;
  for (int i = 0; i < limit; ++i) {
    if (names[i] == text) return i;
  }
  // Only a parent has limit < names.size(): it must precede its link.
  const auto later = std::find(names.begin() + limit, names.end(), text);
  if (later != names.end()) {
    const bool itself = later == names.begin() + limit;
    throw ConfigError(context.At(WhereOf(entry)), path,
                      "a parent must come before its link",
                      Describe(entry.value) +
                          (itself ? ", the link itself" : ", listed after it"),
                      allowed);
  }
  const std::string match = ClosestMatch(text, candidates);
  throw ConfigError(context.At(WhereOf(entry)), path, "unknown link",
                    Describe(entry.value), allowed,
                    match.empty() ? "" : "did you mean '" + match + "'?");
}

const std::vector<std::string>& LinkKeys() {
  static const std::vector<std::string>* keys =
      new std::vector<std::string>{"name",
                                   "parent",
                                   "length",
                                   "mass",
                                   "mass_position",
                                   "inertia",
                                   "joint_min",
                                   "joint_max",
                                   "mirror",
                                   "mirror_reversed",
                                   "attach_to_parent_proximal"};
  return *keys;
}

struct ModelBuild {
  std::string name;
  std::vector<Link> links;
  int tip_link = -1;
  double gravity = 9.81;
  std::set<std::string> overridden;  // preset links the file has changed

  static ModelBuild From(const PlanarModel& model) {
    return {model.name(), model.links(), model.tip_link(), model.gravity(), {}};
  }
  PlanarModel Build() const {
    return PlanarModel(name, links, tip_link, gravity);
  }
};

void SetLinkNumber(const Context& context, const YAML::Node& value,
                   const YAML::Node& where, const std::string& error_path,
                   const std::string& field, Link* link) {
  const bool limit = field == "joint_min" || field == "joint_max";
  LinkNumericField(*link, field) = ReadNumber(
      context, value, where, error_path, LinkFieldRange(field),
      LinkFieldAllowed(field), limit ? Infinities::kBoth : Infinities::kNone);
}

// One entry of model.links, entry `position` of the list at `list_path`.
// `define` = a full definition (no preset).
void ReadLink(const Context& context, const YAML::Node& item,
              const std::string& list_path, size_t position, bool define,
              ModelBuild* model, CaseBuild* build,
              std::vector<std::pair<int, Entry>>* refs) {
  // A problem with the name itself can only name the entry by position.
  const std::string name_path =
      list_path + "[" + std::to_string(position) + "].name";
  const std::string path = LinkEntryPath(list_path, item, position);
  const std::vector<Entry> entries =
      Entries(context, item, item, path, LinkKeys());
  const Entry* name_entry = nullptr;
  for (const Entry& entry : entries) {
    if (entry.key == "name") name_entry = &entry;
  }
  if (name_entry == nullptr) {
    throw ConfigError(context.At(item), name_path, "missing required key",
                      "a link without a name",
                      "name: " + std::string(kAllowedLinkName));
  }
  const std::string name =
      ReadString(context, name_entry->value, WhereOf(*name_entry), name_path,
                 kAllowedLinkName);
  if (!PlanarModel::IsValidLinkName(name)) {
    throw ConfigError(context.At(WhereOf(*name_entry)), name_path,
                      "value not allowed", Describe(name_entry->value),
                      "1 to 64 " + std::string(kAllowedLinkName) +
                          ", other than 'root' and 'none'");
  }
  int index = FindLink(model->links, name);
  if (define) {
    if (index >= 0) {
      throw ConfigError(context.At(WhereOf(*name_entry)), name_path,
                        "duplicate link name", "'" + name + "'",
                        "a name not used by another link");
    }
    for (const char* required : {"parent", "length", "mass", "mass_position"}) {
      bool present = false;
      for (const Entry& entry : entries)
        present = present || entry.key == required;
      if (!present) {
        throw ConfigError(context.At(item), path + "." + required,
                          "missing required key", "nothing",
                          std::string(required) == "parent"
                              ? "root or the name of an earlier link"
                              : LinkFieldAllowed(required));
      }
    }
    Link link;
    link.name = name;
    model->links.push_back(link);
    index = static_cast<int>(model->links.size()) - 1;
  } else if (index < 0) {
    const std::vector<std::string> names = LinkNames(model->links);
    const std::string match = ClosestMatch(name, names);
    throw ConfigError(context.At(WhereOf(*name_entry)), name_path,
                      "unknown link", "'" + name + "'",
                      "a link of the model: " + Join(names),
                      match.empty() ? "" : "did you mean '" + match + "'?");
  } else if (!model->overridden.insert(name).second) {
    throw ConfigError(context.At(WhereOf(*name_entry)), name_path,
                      "duplicate link name", "'" + name + "' again",
                      "each preset link once in model.links");
  }
  Link& link = model->links[index];
  for (const Entry& entry : entries) {
    const std::string field_path = path + "." + entry.key;
    const std::string origin = "model.links." + name + "." + entry.key;
    if (entry.key == "name") continue;
    if (entry.key == "parent" || entry.key == "mirror") {
      refs->push_back({index, entry});
    } else if (entry.key == "mirror_reversed") {
      link.mirror_reversed =
          ReadBool(context, entry.value, WhereOf(entry), field_path);
    } else if (entry.key == "attach_to_parent_proximal") {
      link.attach_to_parent_proximal =
          ReadBool(context, entry.value, WhereOf(entry), field_path);
    } else {
      SetLinkNumber(context, entry.value, WhereOf(entry), field_path, entry.key,
                    &link);
    }
    build->origins[origin] = context.At(WhereOf(entry));
  }
}

PlanarModel Preset(const std::string& name) {
  return name == "five_link_biped" ? PlanarModel::FiveLinkBiped()
                                   : PlanarModel::SeedBiped();
}

// The links of a model section, at `path` (model.links, or
// cases[i].model.links in a case entry).
void ReadLinks(const Context& context, const Entry& links,
               const std::string& path, bool define, ModelBuild* model,
               CaseBuild* build) {
  if (!links.value.IsSequence() || links.value.size() == 0) {
    throw ConfigError(context.At(WhereOf(links)), path, "wrong type",
                      Describe(links.value), "a non-empty list of links");
  }
  std::vector<std::pair<int, Entry>> refs;
  for (size_t i = 0; i < links.value.size(); ++i) {
    ReadLink(context, links.value[i], path, i, define, model, build, &refs);
  }
  if (model->links.size() > static_cast<size_t>(PlanarModel::kMaxLinks)) {
    throw ConfigError(context.At(WhereOf(links)), path, "too many links",
                      std::to_string(model->links.size()),
                      "at most " + std::to_string(PlanarModel::kMaxLinks));
  }
  const std::vector<std::string> names = LinkNames(model->links);
  for (const auto& ref : refs) {
    Link& link = model->links[ref.first];
    const std::string key = path + "." + link.name + "." + ref.second.key;
    if (ref.second.key == "parent") {
      link.parent =
          ReadLinkReference(context, ref.second, key, names, ref.first, "root");
    } else {
      link.mirror = ReadLinkReference(context, ref.second, key, names,
                                      static_cast<int>(names.size()), "none");
    }
  }
}

// A case entry that switches preset keeps what the top level set on top of
// its preset, as a --set would: the gravity, and the numeric fields of the
// links it overrides by name (not those of a model it defines in full,
// which the preset replaces). A link the new preset lacks is an error.
void CarryTopLevelModel(const CaseBuild& base, const std::string& path,
                        const std::string& preset, ModelBuild* model) {
  const PlanarModel& top = base.options.model;
  const auto& origins = base.origins;
  if (origins.count("model.gravity") != 0) model->gravity = top.gravity();
  const bool defined = origins.count("model.preset") == 0;
  const std::string prefix = "model.links.";
  for (const auto& [key, origin] : origins) {
    if (defined || key.rfind(prefix, 0) != 0) continue;
    const size_t dot = key.rfind('.');
    const std::string name = key.substr(prefix.size(), dot - prefix.size());
    const std::string field = key.substr(dot + 1);
    const std::vector<std::string>& numeric = LinkNumericFields();
    if (std::find(numeric.begin(), numeric.end(), field) == numeric.end()) {
      // parent, mirror and the flags shape the top level's model, not
      // another preset's.
      throw ConfigError(origin, key, "not carried to " + path,
                        "a top-level change of the link's structure, while "
                        "the case switches to preset '" +
                            preset + "'",
                        "structure keys in the case entry that switches "
                        "preset (top-level overrides of numeric fields "
                        "carry)");
    }
    const auto named = [&](const Link& link) { return link.name == name; };
    const auto from =
        std::find_if(top.links().begin(), top.links().end(), named);
    const auto to =
        std::find_if(model->links.begin(), model->links.end(), named);
    if (to == model->links.end()) {
      throw ConfigError(origin, key, "unknown link in " + path,
                        "'" + name + "', which preset '" + preset + "' lacks",
                        "top-level overrides of links every case's preset "
                        "has (or set the link in the case entries)");
    }
    Link source = *from;
    LinkNumericField(*to, field) = LinkNumericField(source, field);
  }
}

// The model section of the study (`prefix` empty, `base` null) or of a
// case entry (`prefix` "cases[i].", which its messages' key paths start
// with; `base` the study's top level).
void ReadModel(const Context& context, const Entry& section,
               const std::string& prefix, const CaseBuild* base,
               CaseBuild* build) {
  const bool top_level = base == nullptr;
  const std::string path = prefix + "model";
  const std::vector<Entry> entries =
      Entries(context, section.value, section.key_node, path,
              {"preset", "name", "tip_link", "gravity", "links"});
  ModelBuild model = ModelBuild::From(build->options.model);
  const Entry* links = nullptr;
  const Entry* tip = nullptr;
  bool has_preset = false;
  for (const Entry& entry : entries) {
    if (entry.key == "preset") {
      const std::string preset =
          ReadChoice(context, entry.value, WhereOf(entry), path + ".preset",
                     {"seed_biped", "five_link_biped"});
      model = ModelBuild::From(Preset(preset));
      if (!top_level) CarryTopLevelModel(*base, path, preset, &model);
      has_preset = true;
      build->origins["model.preset"] = context.At(WhereOf(entry));
    } else if (entry.key == "links") {
      links = &entry;
    } else if (entry.key == "tip_link") {
      tip = &entry;
    }
  }
  const bool define = top_level && !has_preset && links != nullptr;
  if (define) {
    model.links.clear();
    model.name = "custom";
    model.tip_link = -1;
    if (tip == nullptr) {
      throw ConfigError(context.At(section.key_node), path + ".tip_link",
                        "missing required key", "nothing",
                        "the name of the link that carries the swing foot "
                        "(required when model.links defines the model)",
                        "to change links of the default model instead, add "
                        "'preset: seed_biped'");
    }
  }
  for (const Entry& entry : entries) {
    if (entry.key == "name") {
      model.name = ReadString(context, entry.value, WhereOf(entry),
                              path + ".name", "a string");
    } else if (entry.key == "gravity") {
      model.gravity =
          ReadGravity(context, entry.value, WhereOf(entry), path + ".gravity");
      build->origins["model.gravity"] = context.At(WhereOf(entry));
    }
  }
  if (links != nullptr) {
    ReadLinks(context, *links, path + ".links", define, &model, build);
  }
  if (tip != nullptr) {
    model.tip_link = ReadLinkReference(
        context, *tip, path + ".tip_link", LinkNames(model.links),
        static_cast<int>(model.links.size()), "");
    build->origins["model.tip_link"] = context.At(WhereOf(*tip));
  }
  build->options.model = model.Build();
  build->origins["model"] = context.At(section.key_node);
}

// ---------------------------------------------------------------------------
// Option sections (top level and case entries).

void ReadSection(const Context& context, const Entry& section,
                 const std::string& prefix, bool top_level, CaseBuild* build,
                 std::string* output_dir) {
  std::vector<std::string> allowed = SectionKeyNames(section.key);
  if (section.key == "output" && top_level) allowed.push_back("dir");
  const std::vector<Entry> entries = Entries(
      context, section.value, section.key_node, prefix + section.key, allowed);
  for (const Entry& entry : entries) {
    const std::string path = section.key + "." + entry.key;
    if (path == "output.dir") {
      *output_dir = ReadString(context, entry.value, WhereOf(entry), path,
                               "a folder path");
      if (output_dir->empty()) {
        throw ConfigError(context.At(WhereOf(entry)), path, "value not allowed",
                          "an empty path", "a folder path");
      }
      continue;
    }
    SetOption(context, *FindOptionKey(path), entry.value, WhereOf(entry),
              prefix + path, build);
  }
}

// Keys of the model section that define its structure: the config file
// sets them, --set and sweeps do not (docs/config.md).
bool IsModelStructureKey(const std::string& path) {
  for (const char* key :
       {"model.preset", "model.name", "model.tip_link", "model.links"}) {
    if (path == key) return true;
  }
  if (path.rfind("model.links.", 0) != 0) return false;
  const size_t dot = path.find('.', 12);
  if (dot == std::string::npos) return false;
  const std::string field = path.substr(dot + 1);
  for (const char* f : {"name", "parent", "mirror", "mirror_reversed",
                        "attach_to_parent_proximal"}) {
    if (field == f) return true;
  }
  return false;
}

// Assignable paths for sweeps and --set.
std::vector<std::string> AssignablePaths(const WalkingStepOptions& options,
                                         bool numeric_only) {
  std::vector<std::string> paths;
  for (const OptionKey& key : OptionKeys()) {
    if (!numeric_only || key.numeric()) paths.push_back(key.path());
  }
  paths.push_back("model.gravity");
  for (const Link& link : options.model.links()) {
    for (const std::string& field : LinkNumericFields()) {
      paths.push_back("model.links." + link.name + "." + field);
    }
  }
  return paths;
}

// The section key with the same name as `path`'s in another section
// (task.mu_static -> contact.mu_static), which an edit distance misses.
std::string SameKeyElsewhere(const std::string& path,
                             const std::vector<std::string>& candidates) {
  const size_t dot = path.find('.');
  if (dot == std::string::npos ||
      path.find('.', dot + 1) != std::string::npos) {
    return "";
  }
  const std::string key = path.substr(dot);
  for (const std::string& candidate : candidates) {
    const size_t at = candidate.find('.');
    if (at != std::string::npos && candidate.substr(at) == key)
      return candidate;
  }
  return "";
}

// Sets one dotted path from a scalar node: used by the sweep and by --set.
// Returns the numeric value set (NaN for non-numeric keys).
double AssignPath(const Context& context, const std::string& path,
                  const YAML::Node& value, const YAML::Node& where,
                  const std::string& error_path, bool numeric_only,
                  CaseBuild* build) {
  const OptionKey* key = FindOptionKey(path);
  if (key != nullptr && (key->numeric() || !numeric_only)) {
    SetOption(context, *key, value, where, error_path, build);
    return key->numeric() ? NumericValue(*key, build->options) : std::nan("");
  }
  ModelBuild model = ModelBuild::From(build->options.model);
  double number = std::nan("");
  if (path == "model.gravity") {
    number = ReadGravity(context, value, where, error_path);
    model.gravity = number;
  } else if (path.rfind("model.links.", 0) == 0 &&
             path.find('.', 12) != std::string::npos) {
    const size_t dot = path.find('.', 12);
    const std::string link_name = path.substr(12, dot - 12);
    const std::string field = path.substr(dot + 1);
    const int index = FindLink(model.links, link_name);
    bool known_field = false;
    for (const std::string& f : LinkNumericFields()) known_field |= f == field;
    if (index >= 0 && known_field) {
      SetLinkNumber(context, value, where, error_path, field,
                    &model.links[index]);
      number = LinkNumericField(model.links[index], field);
    } else {
      key = nullptr;
    }
  }
  if (std::isnan(number) && IsModelStructureKey(path)) {
    throw ConfigError(context.At(where), error_path,
                      "a key only the config file sets", "'" + path + "'",
                      "the model's structure (preset, name, tip_link, the "
                      "links and their parent and mirror) in the model "
                      "section; --set and sweeps change numbers and options");
  }
  if (std::isnan(number)) {
    const std::vector<std::string> candidates =
        AssignablePaths(build->options, numeric_only);
    std::string match = SameKeyElsewhere(path, candidates);
    if (match.empty()) match = ClosestMatch(path, candidates);
    // The study's own keys exist too, but are neither set per case nor
    // numbers.
    const bool study_key = path == "name" || path == "description" ||
                           path == "warm_start" || path == "output.dir";
    const bool non_numeric =
        key != nullptr || FindOptionKey(path) != nullptr || study_key;
    throw ConfigError(
        context.At(where), error_path,
        non_numeric ? "not a numeric key" : "unknown key", "'" + path + "'",
        numeric_only ? "a numeric key of docs/config.md (task.period, "
                       "contact.mu_static, model.links.<link>.mass, ...)"
                     : "a key of docs/config.md",
        match.empty() ? "" : "did you mean '" + match + "'?");
  }
  build->options.model = model.Build();
  build->origins[path] = context.At(where);
  return number;
}

// ---------------------------------------------------------------------------
// Sweeps.

struct SweepAxis {
  std::vector<std::string> keys;                // one, or several for the zip
  std::vector<std::vector<YAML::Node>> values;  // [key][point]
  std::vector<std::string> paths;               // for error messages
  std::vector<YAML::Node> key_nodes;            // where each key is written
  size_t size() const { return values.empty() ? 0 : values[0].size(); }
};

std::vector<SweepAxis> ReadSweep(const Context& context, const Entry& sweep) {
  std::vector<SweepAxis> axes;
  std::map<std::string, std::string> seen;
  const std::vector<Entry> parts =
      Entries(context, sweep.value, sweep.key_node, "sweep", {"grid", "zip"});
  SweepAxis zip;
  for (const Entry& part : parts) {
    if (!part.value.IsMap() || part.value.size() == 0) {
      throw ConfigError(context.At(WhereOf(part)), "sweep." + part.key,
                        "wrong type", Describe(part.value),
                        "a map of numeric key paths to non-empty lists");
    }
    for (const auto& item : part.value) {
      const std::string key = item.first.Scalar();
      const std::string path = "sweep." + part.key + "." + key;
      if (seen.count(key) != 0) {
        throw ConfigError(context.At(item.first), path, "duplicate key",
                          "'" + key + "' again (also in " + seen[key] + ")",
                          "each key swept once");
      }
      seen[key] = "sweep." + part.key;
      const YAML::Node& list = item.second;
      if (!list.IsSequence() || list.size() == 0) {
        throw ConfigError(context.At(list.IsNull() ? item.first : list), path,
                          "wrong type", Describe(list),
                          "a non-empty list of numbers");
      }
      std::vector<YAML::Node> values;
      for (size_t i = 0; i < list.size(); ++i) values.push_back(list[i]);
      if (part.key == "grid") {
        SweepAxis axis;
        axis.keys.push_back(key);
        axis.values.push_back(values);
        axis.paths.push_back(path);
        axis.key_nodes.push_back(item.first);
        axes.push_back(axis);
      } else {
        if (!zip.keys.empty() && values.size() != zip.size()) {
          throw ConfigError(context.At(list), path, "list length mismatch",
                            std::to_string(values.size()) + " values",
                            "as many values as " + zip.paths[0] + " (" +
                                std::to_string(zip.size()) + ")");
        }
        zip.keys.push_back(key);
        zip.values.push_back(values);
        zip.paths.push_back(path);
        zip.key_nodes.push_back(item.first);
      }
    }
  }
  if (!zip.keys.empty()) axes.push_back(zip);
  return axes;
}

// ---------------------------------------------------------------------------
// --set overrides.

struct Override {
  std::string path;
  YAML::Node value;
  Context context;  // source "--set key=value"
};

std::vector<Override> ParseOverrides(const std::vector<std::string>& texts) {
  std::vector<Override> overrides;
  for (const std::string& text : texts) {
    Override override;
    const std::string printable = PrintableText(text);
    override.context.source = "--set " + printable;
    override.context.has_lines = false;
    if (printable != text) {
      throw ConfigError({override.context.source, 0, 0}, "", "not a text value",
                        "bytes that are not UTF-8 text, or control "
                        "characters (shown as \\xHH)",
                        "UTF-8 text");
    }
    const size_t equals = text.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw ConfigError({override.context.source, 0, 0}, "",
                        "malformed override", QuoteString(text),
                        "key.path=value");
    }
    override.path = text.substr(0, equals);
    try {
      override.value = YAML::Load(text.substr(equals + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError({override.context.source, 0, 0}, override.path,
                        "YAML syntax error", e.msg, "a YAML scalar");
    }
    overrides.push_back(override);
  }
  return overrides;
}

// ---------------------------------------------------------------------------
// Cross checks on a finished case.

// Of `paths`, the key a broken rule between them is reported at: the one
// set last, a --set override before one that the case entry or the sweep
// sets (what sets this case apart), and that before one of the file's
// sections, the later in the file; the first path when none is set.
const std::string& KeyToBlame(const CaseBuild& build,
                              const std::vector<std::string>& paths) {
  const auto rank = [&](const std::string& path) {
    const ConfigLocation& where = build.origins.at(path);
    const bool by_case =
        std::any_of(build.swept.begin(), build.swept.end(),
                    [&](const SweptValue& v) { return v.key == path; });
    return std::make_tuple(where.source.rfind("--set ", 0) == 0, by_case,
                           where.line, where.column);
  };
  const std::string* blamed = nullptr;
  for (const std::string& path : paths) {
    if (build.origins.count(path) == 0) continue;
    if (blamed == nullptr || rank(path) > rank(*blamed)) blamed = &path;
  }
  return blamed != nullptr ? *blamed : paths.front();
}

const ConfigLocation& OriginOf(const CaseBuild& build,
                               const std::vector<std::string>& paths,
                               const ConfigLocation& fallback) {
  const auto it = build.origins.find(KeyToBlame(build, paths));
  return it != build.origins.end() ? it->second : fallback;
}

// One side of a rule low <= high between two keys: its key, its value as
// text, and what it allows given the other.
struct RuleSide {
  std::string key, value, allowed;
};

// A broken rule low <= high, reported at the key KeyToBlame picks with
// what that key allows.
[[noreturn]] void ThrowOrderError(const CaseBuild& build,
                                  const ConfigLocation& file,
                                  const std::string& in_case,
                                  const RuleSide& low, const RuleSide& high) {
  const bool at_low = KeyToBlame(build, {low.key, high.key}) == low.key;
  const RuleSide& blamed = at_low ? low : high;
  const RuleSide& other = at_low ? high : low;
  throw ConfigError(
      OriginOf(build, {blamed.key}, file), blamed.key,
      "value out of range" + in_case,
      blamed.value + (at_low ? " > " : " < ") + other.key + " = " + other.value,
      blamed.allowed);
}

void ValidateCase(const CaseBuild& build, const ConfigLocation& file,
                  bool many_cases) {
  const WalkingStepOptions& o = build.options;
  const std::string in_case =
      many_cases ? " in case '" + build.id + "'" : std::string();
  if (o.contact.mu_dynamic > o.contact.mu_static) {
    ThrowOrderError(build, file, in_case,
                    {"contact.mu_dynamic", FormatDouble(o.contact.mu_dynamic),
                     "0 <= mu_dynamic <= mu_static"},
                    {"contact.mu_static", FormatDouble(o.contact.mu_static),
                     "a number >= contact.mu_dynamic"});
  }
  if (o.contact.max_complementarity_penalty <
      o.contact.complementarity_penalty) {
    ThrowOrderError(build, file, in_case,
                    {"contact.complementarity_penalty",
                     FormatDouble(o.contact.complementarity_penalty),
                     "a number > 0 and <= contact.max_complementarity_penalty"},
                    {"contact.max_complementarity_penalty",
                     FormatDouble(o.contact.max_complementarity_penalty),
                     "a number >= contact.complementarity_penalty"});
  }
  if (o.solver.acceptable_tolerance < o.solver.tolerance) {
    ThrowOrderError(build, file, in_case,
                    {"solver.tolerance", FormatDouble(o.solver.tolerance),
                     "a number > 0 and <= solver.acceptable_tolerance"},
                    {"solver.acceptable_tolerance",
                     FormatDouble(o.solver.acceptable_tolerance),
                     "a number >= solver.tolerance"});
  }
  // More control points than nodes leave motions between the nodes that no
  // row and no cost term sees: the optimum is one of the nodes only.
  if (o.task.num_control_points > o.task.num_nodes) {
    ThrowOrderError(
        build, file, in_case,
        {"task.num_control_points", std::to_string(o.task.num_control_points),
         "an integer in [4, task.num_nodes]"},
        {"task.num_nodes", std::to_string(o.task.num_nodes),
         "an integer >= task.num_control_points"});
  }
  if (o.continuation.coarse_num_nodes > 0 &&
      o.continuation.coarse_num_nodes < 4) {
    throw ConfigError(OriginOf(build, {"continuation.coarse_num_nodes"}, file),
                      "continuation.coarse_num_nodes",
                      "value out of range" + in_case,
                      std::to_string(o.continuation.coarse_num_nodes),
                      "0 (off) or an integer in [4, 100000]");
  }
  if (o.continuation.coarse_num_nodes > 0 &&
      o.continuation.coarse_num_control_points >
          o.continuation.coarse_num_nodes) {
    ThrowOrderError(
        build, file, in_case,
        {"continuation.coarse_num_control_points",
         std::to_string(o.continuation.coarse_num_control_points),
         "an integer in [4, continuation.coarse_num_nodes]"},
        {"continuation.coarse_num_nodes",
         std::to_string(o.continuation.coarse_num_nodes),
         "0 (off) or an integer >= continuation.coarse_num_control_points"});
  }
  // Gauss-Newton needs a least-squares objective declared through its
  // residuals (Nlp::has_residuals()); the walking step's torque cost is
  // added as an ordinary objective term, so every case would stop with
  // invalid_input. Caught here, before any case runs.
  if (o.solver.hessian == HessianApproximation::kGaussNewton) {
    throw ConfigError(
        OriginOf(build, {"solver.hessian"}, file), "solver.hessian",
        "not available for the walking step" + in_case,
        "'gauss_newton' (the walking-step objective is not declared as "
        "least-squares residuals)",
        "exact | quasi_newton");
  }
  if (!IsBackendAvailable(o.solver.backend)) {
    throw ConfigError(OriginOf(build, {"solver.backend"}, file),
                      "solver.backend", "backend not available" + in_case,
                      "'" + FindOptionKey("solver.backend")->ValueText(o) +
                          "' (this walkopt was built without it)",
                      "sqp");
  }
  const std::vector<Link>& links = o.model.links();
  for (int i = 0; i < static_cast<int>(links.size()); ++i) {
    const Link& link = links[i];
    const std::string base = "model.links." + link.name + ".";
    const int mirror = link.mirror;
    if (mirror >= 0 && mirror < static_cast<int>(links.size()) &&
        links[mirror].mirror != i) {
      const int back = links[mirror].mirror;
      throw ConfigError(
          OriginOf(build, {base + "mirror"}, OriginOf(build, {"model"}, file)),
          base + "mirror", "invalid model" + in_case,
          "'" + link.name + "' mirrors '" + links[mirror].name +
              "', whose mirror is " +
              (back < 0 ? std::string("none") : "'" + links[back].name + "'"),
          "links that name each other as mirror");
    }
    if (link.mirror_reversed && (mirror < 0 || mirror == i)) {
      throw ConfigError(
          OriginOf(build, {base + "mirror_reversed", base + "mirror"},
                   OriginOf(build, {"model"}, file)),
          base + "mirror_reversed", "invalid model" + in_case,
          std::string("mirror_reversed: true on a link ") +
              (mirror < 0 ? "without a mirror" : "that is its own mirror"),
          "mirror_reversed: true only with another link as mirror");
    }
    if (link.parent < 0 && link.attach_to_parent_proximal) {
      // A root link's joint is P0 either way: the flag would do nothing.
      throw ConfigError(
          OriginOf(build, {base + "attach_to_parent_proximal", base + "parent"},
                   OriginOf(build, {"model"}, file)),
          base + "attach_to_parent_proximal", "invalid model" + in_case,
          "attach_to_parent_proximal: true on a root link (parent: root)",
          "attach_to_parent_proximal: true only on a link whose parent is a "
          "link (a root link's joint is P0 either way)",
          build.origins.count(base + "attach_to_parent_proximal") == 0
              ? "the preset sets it: add attach_to_parent_proximal: false "
                "beside parent: root"
              : "");
    }
    if (mirror >= 0 && mirror < static_cast<int>(links.size()) &&
        link.length != links[mirror].length) {
      // Unequal legs make the symmetry rows contradict the foot placement:
      // every solve would end locally infeasible. Named: the link whose
      // length the config sets.
      const Link* named = &link;
      const Link* other = &links[mirror];
      if (build.origins.count(base + "length") == 0) std::swap(named, other);
      const std::string key = "model.links." + named->name + ".length";
      throw ConfigError(
          OriginOf(build, {key}, OriginOf(build, {"model"}, file)), key,
          "invalid model" + in_case,
          FormatDouble(named->length) + ", its mirror '" + other->name + "' " +
              FormatDouble(other->length),
          "the length of its mirror link (a symmetric gait needs equal legs)");
    }
    // Named at the key whose line is shown: the one a case or --set set.
    const ConfigLocation model_origin = OriginOf(build, {"model"}, file);
    if (link.mass_position > link.length) {
      ThrowOrderError(build, model_origin, in_case,
                      {base + "mass_position", FormatDouble(link.mass_position),
                       "a number in [0, length] (m)"},
                      {base + "length", FormatDouble(link.length),
                       "a number >= mass_position (m)"});
    }
    if (link.joint_min > link.joint_max) {
      ThrowOrderError(build, model_origin, in_case,
                      {base + "joint_min", FormatDouble(link.joint_min),
                       "joint_min <= joint_max"},
                      {base + "joint_max", FormatDouble(link.joint_max),
                       "joint_max >= joint_min"});
    }
  }
  // Before IsValid, which refuses a zero mass too but states no floor.
  if (!(o.model.total_mass() >= kMinTotalMass)) {
    // f0 divides by M^2: below this it leaves double precision.
    throw ConfigError(
        OriginOf(build, {"model"}, file), "model", "invalid model" + in_case,
        "a total mass of " + FormatDouble(o.model.total_mass()) + " kg",
        "a total mass of at least " + FormatDouble(kMinTotalMass) + " kg");
  }
  std::string error;
  if (!o.model.IsValid(&error)) {
    throw ConfigError(OriginOf(build, {"model"}, file), "model",
                      "invalid model" + in_case, error,
                      "a model as described in docs/config.md");
  }
  // Every stage starts from the automatic guess's problem, so a case
  // without one could only end as invalid_input. Before IsValid, which
  // refuses it too but cannot say where.
  std::string key;
  if (!WalkingStepProblem::CanGuess(o, &error, &key)) {
    const bool model = key.rfind("model", 0) == 0;
    // The step is sl_guess, or min_speed times the period: only then is
    // the period to blame as well.
    std::vector<std::string> keys{key};
    if (model) keys.push_back("model");
    if (key == "task.min_speed") keys.push_back("task.period");
    const std::string& blamed = KeyToBlame(build, keys);
    throw ConfigError(
        OriginOf(build, {blamed}, OriginOf(build, {"model", "task"}, file)),
        blamed, "no automatic initial guess" + in_case, error,
        model ? "a biped model (docs/model.md)"
              : "a half step the legs reach (lower task.sl_guess, "
                "task.min_speed or task.period)");
  }
  if (!o.IsValid(&error)) {
    throw ConfigError(file, "", "invalid options" + in_case, error,
                      "options as described in docs/config.md");
  }
}

// ---------------------------------------------------------------------------
// The study.

std::string CaseIndexText(size_t index, size_t count) {
  size_t width = 3;
  for (size_t n = count > 0 ? count - 1 : 0; n >= 1000; n /= 10) ++width;
  std::string text = std::to_string(index);
  return std::string(width > text.size() ? width - text.size() : 0, '0') + text;
}

class StudyLoader {
 public:
  StudyLoader(const std::string& text, const std::string& source,
              const std::vector<std::string>& overrides)
      : text_(text), overrides_(ParseOverrides(overrides)) {
    context_.source = source;
    context_.text = &text_;
  }

  Study Load() {
    const YAML::Node root = Parse();
    long visited = 0;
    std::vector<YAML::Node> ancestors;
    CheckTree(context_, root, "", 0, &visited, &ancestors);
    const ConfigLocation file{context_.source, 0, 0};
    const std::vector<Entry> entries = Entries(
        context_, root, root, "",
        {"name", "description", "warm_start", "model", "task", "contact",
         "continuation", "solver", "output", "sweep", "cases"});
    Study study;
    study.source = context_.source;
    study.name = DefaultStudyName(context_.source);
    CaseBuild base;
    const Entry* cases = nullptr;
    const Entry* sweep = nullptr;
    for (const Entry& entry : entries) {
      if (entry.key == "name") {
        study.name = ReadName(entry.value, WhereOf(entry), "name", context_);
      } else if (entry.key == "description") {
        study.description = ReadString(context_, entry.value, WhereOf(entry),
                                       "description", "a string");
      } else if (entry.key == "warm_start") {
        study.warm_start =
            ReadBool(context_, entry.value, WhereOf(entry), "warm_start");
      } else if (entry.key == "model") {
        ReadModel(context_, entry, "", nullptr, &base);
      } else if (entry.key == "cases") {
        cases = &entry;
      } else if (entry.key == "sweep") {
        sweep = &entry;
      } else {
        ReadSection(context_, entry, "", true, &base, &study.output_dir);
      }
    }
    ApplyStudyOverrides(&study);
    std::vector<CaseBuild> items = ReadCases(cases, base);
    const std::vector<SweepAxis> axes = sweep != nullptr
                                            ? ReadSweep(context_, *sweep)
                                            : std::vector<SweepAxis>();
    CheckOverridesDoNotCollide(items, axes);
    std::vector<CaseBuild> builds = Expand(items, axes, cases != nullptr);
    for (CaseBuild& build : builds) ApplyOverrides(&build);
    AssignIds(&builds);
    for (CaseBuild& build : builds) {
      // A neighbour whose solution cannot start this case is no warm start.
      const int source = build.warm_start_source;
      if (!study.warm_start ||
          (source >= 0 &&
           !WarmStartFits(builds[source].options, build.options))) {
        build.warm_start_source = -1;
      }
    }
    for (const CaseBuild& build : builds) {
      ValidateCase(build, file, builds.size() > 1);
    }
    for (CaseBuild& build : builds) {
      study.cases.push_back(
          {build.id, build.options, build.swept, build.warm_start_source});
    }
    study.warnings = AsymmetryWarnings(study.cases);
    if (study.output_dir.empty()) study.output_dir = "results/" + study.name;
    return study;
  }

 private:
  // YAML 1.2 streams are Unicode text without C0 controls other than
  // tab, line feed and carriage return; yaml-cpp misreads a NUL byte.
  void CheckCharacters() const {
    int line = 1, column = 1;
    for (size_t i = 0; i < text_.size();) {
      const unsigned char c = static_cast<unsigned char>(text_[i]);
      const size_t length = Utf8Length(text_, i);
      char hex[8];
      std::snprintf(hex, sizeof(hex), "0x%02X", c);
      std::string found;
      if (length == 0) {
        found = std::string("byte ") + hex + ", which is not UTF-8";
      } else if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') ||
                 c == 0x7F) {
        found = c == 0 ? std::string("a NUL byte")
                       : std::string("control character ") + hex;
      }
      if (!found.empty()) {
        throw ConfigError({context_.source, line, column}, "",
                          "not a text file", found, "UTF-8 text (YAML 1.2)");
      }
      if (c == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
      i += length;
    }
  }

  // yaml-cpp reports a tab that indents a key as an error elsewhere on its
  // line ("illegal map value" at the colon): a syntax error on a line that
  // a tab indents is reported at that tab. Only on the error's line: a tab
  // may indent a comment, a block scalar's text or a flow continuation.
  void ThrowOnIndentingTab(int error_line) const {
    std::istringstream lines(text_);
    std::string line;
    for (int number = 1; number <= error_line && std::getline(lines, line);
         ++number) {
      if (number < error_line) continue;
      const size_t indent = line.find_first_not_of(" \t");
      const size_t tab = line.find('\t');
      const bool comment = indent != std::string::npos && line[indent] == '#';
      if (tab != std::string::npos && tab < indent && !comment) {
        throw ConfigError({context_.source, number, static_cast<int>(tab) + 1},
                          "", "YAML syntax error: a tab in the indentation", "",
                          "spaces to indent (YAML does not allow tabs)");
      }
    }
  }

  YAML::Node Parse() {
    CheckCharacters();
    std::vector<YAML::Node> documents;
    try {
      CheckDocumentCount();
      documents.push_back(YAML::Load(text_));
    } catch (const YAML::DeepRecursion& e) {
      // yaml-cpp's own limit, far beyond the loader's kMaxDepth.
      throw ConfigError({context_.source, e.mark.line + 1, e.mark.column + 1},
                        "", "nested too deeply",
                        "more than " + std::to_string(kMaxDepth) + " levels",
                        "the structure of docs/config.md");
    } catch (const YAML::Exception& e) {
      ConfigLocation where{context_.source, 0, 0};
      if (!e.mark.is_null()) {
        where.line = e.mark.line + 1;
        where.column = e.mark.column + 1;
      }
      ThrowOnIndentingTab(where.line);
      throw ConfigError(where, "", "YAML syntax error: " + e.msg, "",
                        "well-formed YAML (https://yaml.org/spec/1.2/)");
    }
    if (documents[0].IsNull()) {
      throw ConfigError({context_.source, 0, 0}, "", "empty file",
                        "no YAML content", "a study config (docs/config.md)");
    }
    if (!documents[0].IsMap()) {
      throw ConfigError(context_.At(documents[0]), "", "wrong type",
                        Describe(documents[0]),
                        "a map of study keys (docs/config.md)");
    }
    return documents[0];
  }

  // yaml-cpp 0.7's LoadAll loops forever on a stray ',' at block level (it
  // yields empty documents without consuming it), so documents are counted
  // with the event parser, a few at most, and a start that does not move is
  // reported as the syntax error it is.
  void CheckDocumentCount() const {
    struct Starts : YAML::EventHandler {
      std::vector<YAML::Mark> marks;
      void OnDocumentStart(const YAML::Mark& mark) override {
        marks.push_back(mark);
      }
      void OnDocumentEnd() override {}
      void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
      void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
      void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    const std::string&) override {}
      void OnSequenceStart(const YAML::Mark&, const std::string&,
                           YAML::anchor_t, YAML::EmitterStyle::value) override {
      }
      void OnSequenceEnd() override {}
      void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                      YAML::EmitterStyle::value) override {}
      void OnMapEnd() override {}
    } starts;
    std::istringstream in(text_);
    YAML::Parser parser(in);
    while (starts.marks.size() < 3 && parser.HandleNextDocument(starts)) {
    }
    const std::vector<YAML::Mark>& marks = starts.marks;
    for (size_t i = 1; i < marks.size(); ++i) {
      if (marks[i].pos == marks[i - 1].pos) {
        const size_t pos = static_cast<size_t>(std::max(0, marks[i].pos));
        const std::string character =
            pos < text_.size() ? text_.substr(pos, 1) : std::string("end");
        throw ConfigError(
            {context_.source, marks[i].line + 1, marks[i].column + 1}, "",
            "YAML syntax error: unexpected '" + character + "'", "",
            "well-formed YAML (https://yaml.org/spec/1.2/)");
      }
    }
    if (marks.size() > 1) {
      throw ConfigError(
          {context_.source, marks[1].line + 1, marks[1].column + 1}, "",
          "several YAML documents", "more than one document",
          "one document per config file");
    }
  }

  static std::string ReadName(const YAML::Node& value, const YAML::Node& where,
                              const std::string& path, const Context& context) {
    const char allowed[] =
        "1 to 64 of letters, digits, '_', '-', '.', other than '.' and '..'";
    const std::string name = ReadString(context, value, where, path, allowed);
    if (!IsValidCaseId(name)) {
      throw ConfigError(context.At(where), path, "value not allowed",
                        Describe(value), allowed);
    }
    return name;
  }

  std::vector<CaseBuild> ReadCases(const Entry* cases, const CaseBuild& base) {
    if (cases == nullptr) return {base};
    if (!cases->value.IsSequence() || cases->value.size() == 0) {
      throw ConfigError(context_.At(WhereOf(*cases)), "cases", "wrong type",
                        Describe(cases->value),
                        "a non-empty list of case overrides");
    }
    std::vector<CaseBuild> items;
    for (size_t i = 0; i < cases->value.size(); ++i) {
      const YAML::Node& item = cases->value[i];
      const std::string prefix = "cases[" + std::to_string(i) + "].";
      CaseBuild build = base;
      build.origins.clear();  // only the case's own keys count as "set by it"
      const std::vector<Entry> entries =
          Entries(context_, item, item, prefix.substr(0, prefix.size() - 1),
                  {"id", "model", "task", "contact", "continuation", "solver",
                   "output"});
      for (const Entry& entry : entries) {
        if (entry.key == "id") {
          build.id =
              ReadName(entry.value, WhereOf(entry), prefix + "id", context_);
          build.id_location = context_.At(WhereOf(entry));
          build.id_path = prefix + "id";
        } else if (entry.key == "model") {
          ReadModel(context_, entry, prefix, &base, &build);
        } else {
          std::string unused;
          ReadSection(context_, entry, prefix, false, &build, &unused);
        }
      }
      for (const OptionKey& key : OptionKeys()) {
        // A boolean is a swept value (1 or 0), but not the log switch.
        const bool modelling =
            key.type != OptionType::kEnum && key.path() != "solver.verbose";
        if (modelling && build.origins.count(key.path()) != 0) {
          build.swept.push_back({key.path(), NumericValue(key, build.options)});
        }
      }
      if (build.origins.count("model.gravity") != 0) {
        build.swept.push_back({"model.gravity", build.options.model.gravity()});
      }
      for (const Link& link : build.options.model.links()) {
        for (const std::string& field : LinkNumericFields()) {
          const std::string path = "model.links." + link.name + "." + field;
          if (build.origins.count(path) != 0) {
            build.swept.push_back(
                {path, LinkNumericField(const_cast<Link&>(link), field)});
          }
        }
      }
      items.push_back(build);
    }
    // Every key a case sets, of any type, is one that --set may not
    // override.
    case_origins_.clear();
    for (size_t i = 0; i < items.size(); ++i) {
      for (const auto& origin : items[i].origins) {
        case_origins_[origin.first] = "cases[" + std::to_string(i) + "]";
      }
    }
    // Keep the base's origins for cross checks of keys the case left alone.
    for (CaseBuild& item : items) {
      for (const auto& origin : base.origins) item.origins.insert(origin);
    }
    return items;
  }

  void CheckOverridesDoNotCollide(const std::vector<CaseBuild>& items,
                                  const std::vector<SweepAxis>& axes) {
    (void)items;
    for (const SweepAxis& axis : axes) {
      for (size_t k = 0; k < axis.keys.size(); ++k) {
        const auto it = case_origins_.find(axis.keys[k]);
        if (it != case_origins_.end()) {
          throw ConfigError(context_.At(axis.values[k][0]), axis.paths[k],
                            "key both swept and set by a case",
                            "'" + axis.keys[k] + "' also set in " + it->second,
                            "a key either in the sweep or in the cases list");
        }
      }
    }
    for (const Override& override : overrides_) {
      std::string setter;
      const auto it = case_origins_.find(override.path);
      if (it != case_origins_.end()) setter = it->second;
      for (const SweepAxis& axis : axes) {
        for (size_t k = 0; k < axis.keys.size(); ++k) {
          if (axis.keys[k] == override.path) setter = axis.paths[k];
        }
      }
      if (!setter.empty()) {
        throw ConfigError({override.context.source, 0, 0}, override.path,
                          "cannot override a key that varies between cases",
                          "'" + override.path + "' set by " + setter,
                          "a key that the cases list and the sweep leave "
                          "alone (edit the config instead)");
      }
    }
  }

  static constexpr size_t kNoCase = static_cast<size_t>(-1);

  // The k-th key of `axis` at its `point`-th value. An error about the key
  // itself, not the value, is reported where the key is written; a key
  // that one entry of the cases list lacks (its own preset has no such
  // link) is reported for that entry.
  double AssignSwept(const SweepAxis& axis, size_t k, size_t point,
                     size_t case_entry, CaseBuild* build) {
    const std::string value_path =
        axis.paths[k] + "[" + std::to_string(point) + "]";
    const YAML::Node& value = axis.values[k][point];
    try {
      return AssignPath(context_, axis.keys[k], value, value, value_path, true,
                        build);
    } catch (const ConfigError& error) {
      const std::string& problem = error.problem();
      const bool unknown = problem == "unknown key";
      if (!unknown && problem != "not a numeric key" &&
          problem != "a key only the config file sets") {
        throw;
      }
      const bool for_entry = unknown && case_entry != kNoCase;
      throw ConfigError(
          context_.At(axis.key_nodes[k]), axis.paths[k], problem,
          for_entry
              ? error.found() + " for cases[" + std::to_string(case_entry) + "]"
              : error.found(),
          for_entry ? "a numeric key of every case's model" : error.allowed(),
          error.hint());
    }
  }

  std::vector<CaseBuild> Expand(const std::vector<CaseBuild>& items,
                                const std::vector<SweepAxis>& axes,
                                bool explicit_cases) {
    size_t points = 1;
    for (const SweepAxis& axis : axes) {
      points *= axis.size();
      if (points * items.size() > kMaxCases) {
        throw ConfigError(context_.At(axis.values[0][0]), axis.paths[0],
                          "too many cases",
                          "more than " + std::to_string(kMaxCases),
                          "at most " + std::to_string(kMaxCases) +
                              " cases per study (shard larger studies into "
                              "several configs)");
      }
    }
    std::vector<CaseBuild> builds;
    for (size_t c = 0; c < items.size(); ++c) {
      const size_t first_of_item = builds.size();
      for (size_t p = 0; p < points; ++p) {
        CaseBuild build = items[c];
        std::vector<size_t> index(axes.size());
        size_t rest = p;
        for (size_t a = axes.size(); a-- > 0;) {
          index[a] = rest % axes[a].size();
          rest /= axes[a].size();
        }
        for (size_t a = 0; a < axes.size(); ++a) {
          for (size_t k = 0; k < axes[a].keys.size(); ++k) {
            const double number = AssignSwept(
                axes[a], k, index[a],
                explicit_cases && items.size() > 1 ? c : kNoCase, &build);
            build.swept.push_back({axes[a].keys[k], number});
          }
        }
        // Warm start: the previous point along the last axis, or the
        // previous entry of a cases list without a sweep.
        if (!axes.empty() && index.back() > 0) {
          build.warm_start_source = static_cast<int>(builds.size()) - 1;
        } else if (axes.empty() && explicit_cases && c > 0) {
          build.warm_start_source = static_cast<int>(first_of_item) - 1;
        }
        if (!build.id.empty() && !axes.empty()) {
          const std::string suffix = "-" + CaseIndexText(p, points);
          if (!IsValidCaseId(build.id + suffix)) {
            // The suffixed id names the case's folder and its config.yaml,
            // which must load again.
            throw ConfigError(
                build.id_location, build.id_path, "value not allowed",
                "'" + build.id + "', " + std::to_string(build.id.size()) +
                    " characters, with the sweep's suffix ('" + suffix +
                    "') over 64",
                "an id of at most " + std::to_string(64 - suffix.size()) +
                    " characters in a study with a sweep");
          }
          build.id += suffix;
        }
        builds.push_back(build);
      }
    }
    return builds;
  }

  void ApplyStudyOverrides(Study* study) {
    std::vector<Override> remaining;
    for (const Override& override : overrides_) {
      const YAML::Node& v = override.value;
      const std::string& path = override.path;
      if (path == "cases" || path == "sweep" || path.rfind("sweep.", 0) == 0) {
        throw ConfigError(override.context.At(v), path,
                          "a key only the config file sets", "'" + path + "'",
                          "a case's key (task.period, solver.backend, ...) "
                          "or the study's name, description, warm_start or "
                          "output.dir; cases and sweeps are written in the "
                          "config file");
      }
      if (override.path == "name") {
        study->name = ReadName(v, v, "name", override.context);
      } else if (override.path == "description") {
        study->description =
            ReadString(override.context, v, v, "description", "a string");
      } else if (override.path == "warm_start") {
        study->warm_start = ReadBool(override.context, v, v, "warm_start");
      } else if (override.path == "output.dir") {
        study->output_dir =
            ReadString(override.context, v, v, "output.dir", "a folder path");
      } else {
        remaining.push_back(override);
      }
    }
    overrides_ = remaining;
  }

  void ApplyOverrides(CaseBuild* build) {
    for (const Override& override : overrides_) {
      AssignPath(override.context, override.path, override.value,
                 override.value, override.path, false, build);
    }
  }

  void AssignIds(std::vector<CaseBuild>* builds) {
    std::map<std::string, size_t> seen;
    for (size_t i = 0; i < builds->size(); ++i) {
      CaseBuild& build = (*builds)[i];
      if (build.id.empty()) {
        build.id = "case-" + CaseIndexText(i, builds->size());
        build.id_location = {context_.source, 0, 0};
      }
      const auto inserted = seen.emplace(build.id, i);
      if (!inserted.second) {
        ThrowDuplicateId(*builds, inserted.first->second, i);
      }
    }
  }

  // Cases `first` and `second` have the same id. An unnamed case's id is
  // generated and has no place in the file: the error points at the
  // named one and says which case got the generated id.
  [[noreturn]] void ThrowDuplicateId(const std::vector<CaseBuild>& builds,
                                     size_t first, size_t second) const {
    const CaseBuild& a = builds[first];
    const CaseBuild& b = builds[second];
    const bool a_generated = a.id_location.line == 0;
    const bool b_generated = b.id_location.line == 0;
    const CaseBuild& named = b_generated ? a : b;
    std::string found = "'" + b.id + "' again";
    if (a_generated || b_generated) {
      found += " (the id given to cases[" +
               std::to_string(a_generated ? first : second) +
               "], which has none)";
    }
    throw ConfigError(
        named.id_location, named.id_path, "duplicate case id", found,
        a_generated || b_generated ? "a unique id per case; unnamed cases are "
                                     "numbered case-000, case-001, ... in order"
                                   : "a unique id per case");
  }

  const std::string& text_;
  Context context_;
  std::vector<Override> overrides_;
  std::map<std::string, std::string> case_origins_;
};

}  // namespace

Study LoadStudyFromString(const std::string& yaml_text,
                          const std::string& source,
                          const std::vector<std::string>& overrides) {
  return StudyLoader(yaml_text, source, overrides).Load();
}

Study LoadStudy(const std::string& path,
                const std::vector<std::string>& overrides) {
  const std::string text = ReadConfigFile(path);
  return LoadStudyFromString(text, path, overrides);
}

}  // namespace walkopt
