// `walkopt keys [PREFIX]`: the config keys, their defaults, what each
// allows and what it means, from the table the loader checks against, so
// that the listing cannot drift from what a config may say.
#include <iostream>
#include <string>
#include <vector>

#include "cli/cli.h"
#include "option_keys.h"
#include "walkopt/walking_step_options.h"

namespace walkopt {
namespace cli {
namespace {

bool Matches(const OptionKey& key, const std::string& prefix) {
  const std::string path = key.path();
  return prefix.empty() || path == prefix || key.section == prefix;
}

// "did you mean" over sections and keys alike.
std::string UnknownPrefixMessage(const std::string& prefix) {
  std::vector<std::string> candidates = OptionSections();
  for (const OptionKey& key : OptionKeys()) candidates.push_back(key.path());
  std::string message = "unknown key or section '" + prefix +
                        "'; allowed: a section (task, contact, "
                        "continuation, solver, output) or a key of "
                        "docs/config.md";
  const std::string closest = ClosestMatch(prefix, candidates);
  if (!closest.empty()) message += " (did you mean '" + closest + "'?)";
  return message;
}

void PrintKey(const OptionKey& key, const WalkingStepOptions& defaults) {
  std::cout << key.path() << " = " << key.ValueText(defaults) << "\n"
            << "    " << key.description << "\n"
            << "    allowed: " << key.AllowedText() << "\n";
}

}  // namespace

int KeysCommand(const std::string& prefix) {
  if (prefix == "model") {
    std::cout << "model.preset, model.name, model.gravity, model.tip_link "
                 "and model.links are structured keys: docs/config.md, "
                 "\"model\". --set takes model.gravity and "
                 "model.links.<link>.<field>.\n";
    return kExitSuccess;
  }
  const WalkingStepOptions defaults;
  int printed = 0;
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
