// `walkopt keys [PREFIX]`: the config keys, their defaults, what each
// allows and what it means, from the table the loader checks against, so
// that the listing cannot drift from what a config may say.
#include <cctype>
#include <iostream>
#include <string>
#include <vector>

#include "cli/cli.h"
#include "number_format.h"
#include "option_keys.h"
#include "walkopt/walking_step_options.h"

namespace walkopt {
namespace cli {
namespace {

// The study's own keys, which are no options of a case: what
// docs/config.md, "Study keys", says of each.
struct StudyKey {
  const char* path;
  const char* text;
};
constexpr StudyKey kStudyKeys[] = {
    {"name",
     "study name, 1 to 64 of [A-Za-z0-9_.-] (default: the file name without "
     "extension): names the results folder and the summaries"},
    {"description",
     "free text (default: empty), copied into every case's resolved config"},
    {"warm_start",
     "true or false (default: false): warm-start each case from its solved "
     "neighbour"},
    {"output.dir",
     "results folder (default: results/<name>); walkopt run --out overrides "
     "it"},
    {"cases", "a list of case entries (default: one case, the base config)"},
    {"sweep",
     "sweep.grid (cartesian product) or sweep.zip (lists taken together): "
     "numeric key -> list of numbers"},
};

// The model's structured keys, which a config sets but --set does not:
// what docs/config.md, "model", says of each.
constexpr StudyKey kModelKeys[] = {
    {"model.preset",
     "seed_biped or five_link_biped (default: seed_biped): a built-in model "
     "(docs/model.md)"},
    {"model.name",
     "a label in the results (default: the preset's name, custom for a "
     "definition)"},
    {"model.tip_link",
     "the link whose distal end is the swing foot (default: the preset's "
     "swing shank; required when model.links defines the model)"},
    {"model.links",
     "a list of links: with a preset, overrides of the named links; without "
     "one, the full definition, stance ankle first (fields: docs/config.md)"},
};

// "  name: what it is", for the study keys under `prefix` ("" for all).
int PrintStudyKeys(const std::string& prefix) {
  int printed = 0;
  for (const StudyKey& key : kStudyKeys) {
    const std::string path = key.path;
    // "output" lists output.dir; "sweep.grid" finds sweep.
    const bool related = prefix.empty() || path == prefix ||
                         path.rfind(prefix + ".", 0) == 0 ||
                         prefix.rfind(path + ".", 0) == 0;
    if (!related) continue;
    if (printed++ == 0) std::cout << "Study keys (docs/config.md):\n";
    std::cout << "  " << path << ": " << key.text << "\n";
  }
  return printed;
}

bool Matches(const OptionKey& key, const std::string& prefix) {
  const std::string path = key.path();
  return prefix.empty() || path == prefix || key.section == prefix;
}

// "did you mean" over sections and keys alike, the model's included: a
// link field's path keeps its link ("model.links.left_shank.mas").
std::string UnknownPrefixMessage(const std::string& prefix) {
  std::vector<std::string> candidates = OptionSections();
  for (const OptionKey& key : OptionKeys()) candidates.push_back(key.path());
  for (const StudyKey& key : kStudyKeys) candidates.push_back(key.path);
  for (const StudyKey& key : kModelKeys) candidates.push_back(key.path);
  candidates.push_back("model.gravity");
  const std::string links = "model.links.";
  const size_t dot = prefix.rfind('.');
  if (prefix.rfind(links, 0) == 0 && dot > links.size()) {
    for (const std::string& field : LinkNumericFields())
      candidates.push_back(prefix.substr(0, dot + 1) + field);
  }
  std::string message = "unknown key or section '" + prefix +
                        "'; allowed: a section (task, contact, "
                        "continuation, solver, output, model) or a key of "
                        "docs/config.md";
  // "mu_static" for contact.mu_static, "SOLVER" for solver.
  std::string closest;
  for (const OptionKey& key : OptionKeys()) {
    if (key.name == prefix) closest = key.path();
  }
  std::string lower = prefix;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(ch));
  if (closest.empty()) closest = ClosestMatch(lower, candidates);
  if (!closest.empty()) message += " (did you mean '" + closest + "'?)";
  return message;
}

void PrintKey(const OptionKey& key, const WalkingStepOptions& defaults) {
  std::cout << key.path() << " = " << key.ValueText(defaults) << "\n"
            << "    " << key.description << "\n"
            << "    allowed: " << key.AllowedText()
            << (key.rule.empty() ? "" : ", and " + key.rule) << "\n";
}

// model.gravity and model.links.<link>.<field>: the numeric model keys
// that --set and sweeps address. False for other words.
bool PrintModelKey(const std::string& prefix) {
  if (prefix == "model.gravity") {
    std::cout << "model.gravity = "
              << FormatDouble(WalkingStepOptions().model.gravity())
              << "\n    gravity, acting along -y\n    allowed: a number "
              << GravityRange().ToString() << " (" << KeyUnit(prefix) << ")\n";
    return true;
  }
  const std::string field = LinkNumericFieldOf(prefix);
  if (field.empty()) return false;
  std::cout << prefix << "\n    the link's " << field
            << " (default: the preset's; docs/config.md, \"model\")\n"
            << "    allowed: " << LinkFieldAllowed(field) << "\n";
  return true;
}

}  // namespace

// The model's structured keys under `prefix`, and what --set takes.
bool PrintModelKeys(const std::string& prefix) {
  bool printed = false;
  for (const StudyKey& key : kModelKeys) {
    if (prefix != "model" && prefix != key.path) continue;
    if (!printed) std::cout << "Model keys (docs/config.md, \"model\"):\n";
    std::cout << "  " << key.path << ": " << key.text << "\n";
    printed = true;
  }
  if (printed) {
    std::cout << "--set and sweeps take model.gravity and "
                 "model.links.<link>.<field> (`walkopt keys "
                 "model.links.<link>.<field>`).\n";
  }
  return printed;
}

int KeysCommand(const std::string& prefix) {
  if (PrintModelKey(prefix) || PrintModelKeys(prefix)) return kExitSuccess;
  int printed = PrintStudyKeys(prefix);
  if (printed > 0 && prefix.empty()) std::cout << "\n";
  const WalkingStepOptions defaults;
  for (const OptionKey& key : OptionKeys()) {
    if (!Matches(key, prefix)) continue;
    PrintKey(key, defaults);
    ++printed;
  }
  if (printed == 0) {
    PrintError(UnknownPrefixMessage(prefix));
    return kExitUsage;
  }
  if (prefix.empty()) {
    std::cout << "\nmodel.* (preset, gravity, links) is structured: "
                 "`walkopt keys model`.\n";
  }
  return kExitSuccess;
}

}  // namespace cli
}  // namespace walkopt
