// The table of every scalar option key of a case (docs/config.md), shared by
// the loader (parse, range checks, did-you-mean), `--set`, sweeps, and the
// writer of resolved configs. Model keys (model.preset, model.links, ...)
// are structured and handled by the loader itself; their numeric leaves are
// addressed as "model.gravity" and "model.links.<link name>.<field>".
#ifndef WALKOPT_SRC_OPTION_KEYS_H_
#define WALKOPT_SRC_OPTION_KEYS_H_

#include <functional>
#include <string>
#include <vector>

#include "walkopt/walking_step_options.h"

namespace walkopt {

enum class OptionType { kDouble, kInt, kBool, kEnum };

// A closed or open interval; infinite ends mean "no bound".
struct OptionRange {
  double min = -1e308;
  double max = 1e308;
  bool min_inclusive = true;
  bool max_inclusive = true;

  bool Contains(double value) const;
  // "> 0", ">= 2", "in [0, 1]", "any".
  std::string ToString() const;
};

struct OptionKey {
  std::string section;  // "task"
  std::string name;     // "period"
  OptionType type = OptionType::kDouble;
  std::string unit;   // "s", "m", "" for dimensionless
  OptionRange range;  // numeric keys
  // A number key that also takes +inf (YAML's .inf) as "no limit".
  bool infinity_is_no_limit = false;
  std::vector<std::string> choices;  // enum keys
  std::string description;
  // A rule against other keys, which the range cannot state: ">=
  // task.num_control_points" (WalkingStepOptions::IsValid checks it).
  std::string rule;

  // Exactly one accessor pair is set, by type.
  std::function<double&(WalkingStepOptions&)> number;
  std::function<int&(WalkingStepOptions&)> integer;
  std::function<bool&(WalkingStepOptions&)> boolean;
  std::function<std::string(const WalkingStepOptions&)> get_choice;
  std::function<void(WalkingStepOptions&, const std::string&)> set_choice;

  std::string path() const { return section + "." + name; }
  bool numeric() const {
    return type == OptionType::kDouble || type == OptionType::kInt;
  }
  // "a number > 0 (s)", "an integer >= 2", "true or false", "sqp | ipopt".
  std::string AllowedText() const;
  // The value in `options`, as written in a config.
  std::string ValueText(const WalkingStepOptions& options) const;
};

// Every key, in the order of docs/config.md and of written configs.
const std::vector<OptionKey>& OptionKeys();
// The key with this dotted path, or null.
const OptionKey* FindOptionKey(const std::string& path);
// Section names of WalkingStepOptions in order: model, task, contact,
// continuation, solver, output.
const std::vector<std::string>& OptionSections();

// Numeric fields of a link addressable as model.links.<name>.<field>.
const std::vector<std::string>& LinkNumericFields();
double& LinkNumericField(Link& link, const std::string& field);

// The walking step's model, within PlanarModel's own rules: f0 and COT
// divide by powers of M and g, and beyond these ranges the dynamics'
// products leave double precision (a gravity or a mass of 1e300 made every
// cost 0 and f0 NaN). The loader and WalkingStepOptions::IsValid both
// apply them.
OptionRange GravityRange();                            // m/s^2
OptionRange LinkFieldRange(const std::string& field);  // of LinkNumericFields
// "a number in [0, 1e+06] (kg)", and so on.
std::string LinkFieldAllowed(const std::string& field);
// "kg", "m", "kg m^2", "rad".
std::string LinkFieldUnit(const std::string& field);
// The field of "model.links.<link>.<field>" when it is one of
// LinkNumericFields(), else "".
std::string LinkNumericFieldOf(const std::string& path);
// The unit of a key that a sweep or --set may address: a table key's,
// model.gravity's or a link field's ("model.links.left_shank.mass": kg);
// "" for dimensionless or unknown keys.
std::string KeyUnit(const std::string& path);
constexpr double kMinTotalMass = 1e-6;  // kg

// Edit distance, for "did you mean".
int EditDistance(const std::string& a, const std::string& b);
// The closest candidate within a small distance, or "".
std::string ClosestMatch(const std::string& word,
                         const std::vector<std::string>& candidates);

}  // namespace walkopt

#endif  // WALKOPT_SRC_OPTION_KEYS_H_
