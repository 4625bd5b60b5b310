#include "option_keys.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "number_format.h"

namespace walkopt {
namespace {

constexpr double kHuge = std::numeric_limits<double>::max();

OptionRange Above(double min) { return {min, kHuge, false, true}; }
OptionRange AtLeast(double min) { return {min, kHuge, true, true}; }
OptionRange Between(double min, double max) { return {min, max, true, true}; }

OptionKey Number(std::string section, std::string name, std::string unit,
                 OptionRange range, std::string description,
                 std::function<double&(WalkingStepOptions&)> field) {
  OptionKey key;
  key.section = std::move(section);
  key.name = std::move(name);
  key.type = OptionType::kDouble;
  key.unit = std::move(unit);
  key.range = range;
  key.description = std::move(description);
  key.number = std::move(field);
  return key;
}

OptionKey Integer(std::string section, std::string name, OptionRange range,
                  std::string description,
                  std::function<int&(WalkingStepOptions&)> field) {
  OptionKey key;
  key.section = std::move(section);
  key.name = std::move(name);
  key.type = OptionType::kInt;
  key.range = range;
  key.description = std::move(description);
  key.integer = std::move(field);
  return key;
}

OptionKey Boolean(std::string section, std::string name,
                  std::string description,
                  std::function<bool&(WalkingStepOptions&)> field) {
  OptionKey key;
  key.section = std::move(section);
  key.name = std::move(name);
  key.type = OptionType::kBool;
  key.description = std::move(description);
  key.boolean = std::move(field);
  return key;
}

template <typename Enum>
OptionKey Choice(std::string section, std::string name,
                 std::vector<std::pair<std::string, Enum>> table,
                 std::string description,
                 std::function<Enum&(WalkingStepOptions&)> field) {
  OptionKey key;
  key.section = std::move(section);
  key.name = std::move(name);
  key.type = OptionType::kEnum;
  key.description = std::move(description);
  for (const auto& entry : table) key.choices.push_back(entry.first);
  key.get_choice = [table, field](const WalkingStepOptions& options) {
    const Enum value = field(const_cast<WalkingStepOptions&>(options));
    for (const auto& entry : table) {
      if (entry.second == value) return entry.first;
    }
    return std::string();
  };
  key.set_choice = [table, field](WalkingStepOptions& options,
                                  const std::string& text) {
    for (const auto& entry : table) {
      if (entry.first == text) field(options) = entry.second;
    }
  };
  return key;
}

std::vector<OptionKey> MakeOptionKeys() {
  using O = WalkingStepOptions;
  std::vector<OptionKey> keys;
  // task
  keys.push_back(Number("task", "period", "s", AtLeast(1e-3), "step period T",
                        [](O& o) -> double& { return o.task.period; }));
  keys.push_back(Number("task", "sl_guess", "m", Above(0),
                        "half step length of the initial guess (sl_IG)",
                        [](O& o) -> double& { return o.task.sl_guess; }));
  keys.push_back(Number("task", "min_speed", "m/s", AtLeast(0),
                        "minimum mean speed v_min; sl >= v_min T",
                        [](O& o) -> double& { return o.task.min_speed; }));
  // At least as many as the control points, which are at least 4.
  keys.push_back(Integer("task", "num_nodes", Between(4, 100000),
                         "time nodes N on [0, T]",
                         [](O& o) -> int& { return o.task.num_nodes; }));
  keys.push_back(
      Integer("task", "num_control_points", Between(4, 10000),
              "B-spline control points per moving joint",
              [](O& o) -> int& { return o.task.num_control_points; }));
  keys.push_back(
      Number("task", "clearance_height", "m", Between(0, 100),
             "swing-foot clearance peak h, eps(t) = 4 h (t/T)(1 - t/T)",
             [](O& o) -> double& { return o.task.clearance_height; }));
  keys.push_back(Boolean("task", "joint_limits",
                         "impose the model's joint limits",
                         [](O& o) -> bool& { return o.task.joint_limits; }));
  keys.push_back(
      Boolean("task", "soft_landing",
              "the swing foot lands at rest: its velocity at T is 0 (no jump)",
              [](O& o) -> bool& { return o.task.soft_landing; }));
  // contact
  keys.push_back(Number("contact", "mu_static", "", AtLeast(0),
                        "static friction coefficient mu_S",
                        [](O& o) -> double& { return o.contact.mu_static; }));
  keys.push_back(Number("contact", "mu_dynamic", "", AtLeast(0),
                        "dynamic friction coefficient mu_D (<= mu_static)",
                        [](O& o) -> double& { return o.contact.mu_dynamic; }));
  keys.push_back(Number("contact", "contact_sharpness", "1/m^2", Above(0),
                        "a in f1(y) = exp(-a y^2)", [](O& o) -> double& {
                          return o.contact.contact_sharpness;
                        }));
  keys.push_back(Number("contact", "sliding_sharpness", "s/m", Above(0),
                        "b in f2(xd) = -tanh(b xd)", [](O& o) -> double& {
                          return o.contact.sliding_sharpness;
                        }));
  keys.push_back(
      Number("contact", "contact_threshold", "N", AtLeast(0),
             "lambda_y above which the contact time t_c is read",
             [](O& o) -> double& { return o.contact.contact_threshold; }));
  keys.push_back(Number(
      "contact", "complementarity_penalty", "", Above(0),
      "pi: cost of the elastic slack of the complementarity rows (6)-(8)",
      [](O& o) -> double& { return o.contact.complementarity_penalty; }));
  keys.push_back(Number(
      "contact", "max_complementarity_penalty", "", Above(0),
      "largest pi: a solve whose slack does not vanish is repeated with pi "
      "raised tenfold up to this value",
      [](O& o) -> double& { return o.contact.max_complementarity_penalty; }));
  // continuation
  keys.push_back(Integer("continuation", "stages", Between(1, 100),
                         "solves from the start (a, b) to the final (a, b)",
                         [](O& o) -> int& { return o.continuation.stages; }));
  keys.push_back(Number("continuation", "contact_sharpness_start", "1/m^2",
                        Above(0), "a of the first stage", [](O& o) -> double& {
                          return o.continuation.contact_sharpness_start;
                        }));
  keys.push_back(Number("continuation", "sliding_sharpness_start", "s/m",
                        Above(0), "b of the first stage", [](O& o) -> double& {
                          return o.continuation.sliding_sharpness_start;
                        }));
  keys.push_back(Integer(
      "continuation", "stage_max_iterations", Between(1, 1000000),
      "iteration limit of every stage but the last",
      [](O& o) -> int& { return o.continuation.stage_max_iterations; }));
  keys.push_back(
      Integer("continuation", "restarts", Between(0, 100),
              "restarts of a failed last stage with the multipliers reset",
              [](O& o) -> int& { return o.continuation.restarts; }));
  keys.push_back(Integer(
      "continuation", "coarse_num_nodes", Between(0, 100000),
      "grid sequencing: nodes of the grid the continuation runs on first "
      "(not for a task grid of fewer nodes, or of these and its control "
      "points); 0 = off",
      [](O& o) -> int& { return o.continuation.coarse_num_nodes; }));
  keys.push_back(Integer(
      "continuation", "coarse_num_control_points", Between(4, 10000),
      "grid sequencing: control points per joint of the coarse grid",
      [](O& o) -> int& { return o.continuation.coarse_num_control_points; }));
  keys.push_back(Integer(
      "continuation", "grid_levels", Between(2, 20),
      "grid sequencing: grids from the coarse one to the task's, geometric",
      [](O& o) -> int& { return o.continuation.grid_levels; }));
  // solver
  keys.push_back(Choice<SolverBackend>(
      "solver", "backend",
      {{"sqp", SolverBackend::kSqp}, {"ipopt", SolverBackend::kIpopt}},
      "NLP solver", [](O& o) -> SolverBackend& { return o.solver.backend; }));
  keys.push_back(Choice<HessianApproximation>(
      "solver", "hessian",
      {{"exact", HessianApproximation::kExact},
       {"quasi_newton", HessianApproximation::kQuasiNewton},
       {"gauss_newton", HessianApproximation::kGaussNewton}},
      "Hessian of the Lagrangian",
      [](O& o) -> HessianApproximation& { return o.solver.hessian; }));
  keys.push_back(Number("solver", "tolerance", "", Above(0),
                        "scaled KKT tolerance",
                        [](O& o) -> double& { return o.solver.tolerance; }));
  keys.push_back(
      Number("solver", "constraint_tolerance", "", Above(0),
             "unscaled constraint violation tolerance",
             [](O& o) -> double& { return o.solver.constraint_tolerance; }));
  keys.push_back(
      Number("solver", "acceptable_tolerance", "", Above(0),
             "looser tolerance of an 'acceptable' termination (>= tolerance)",
             [](O& o) -> double& { return o.solver.acceptable_tolerance; }));
  keys.push_back(Integer("solver", "max_iterations", Between(1, 100000000),
                         "iteration limit of each continuation stage",
                         [](O& o) -> int& { return o.solver.max_iterations; }));
  keys.push_back(Number("solver", "max_seconds", "s", Above(0),
                        "wall-time limit of each continuation stage",
                        [](O& o) -> double& { return o.solver.max_seconds; }));
  keys.back().infinity_is_no_limit = true;
  keys.push_back(Number(
      "solver", "qp_tolerance_forcing", "", AtLeast(0),
      "SQP only: far from a solution, QPs to this times the KKT error (0: "
      "exact)",
      [](O& o) -> double& { return o.solver.qp_tolerance_forcing; }));
  keys.push_back(
      Integer("solver", "qp_shortcut_stall_repairs", Between(0, 1000),
              "SQP only: the QP shortcut gives up after this many repairs that "
              "cycle (0: never)",
              [](O& o) -> int& { return o.solver.qp_shortcut_stall_repairs; }));
  keys.push_back(
      Integer("solver", "qp_shortcut_block_solves", Between(0, 100),
              "SQP only: when the shortcut's repairs cycle, solve the rows "
              "they changed as one block up to this many times (0: off)",
              [](O& o) -> int& { return o.solver.qp_shortcut_block_solves; }));
  keys.push_back(Integer(
      "solver", "qp_shortcut_block_min_variables", Between(0, 100000000),
      "SQP only: the block solves only on problems of at least this many "
      "variables",
      [](O& o) -> int& { return o.solver.qp_shortcut_block_min_variables; }));
  keys.push_back(Number(
      "solver", "ipopt_bound_relax_factor", "", Between(0, 1e-4),
      "IPOPT only: its relaxation of every bound, relative (0: exact bounds)",
      [](O& o) -> double& { return o.solver.ipopt_bound_relax_factor; }));
  keys.push_back(Integer(
      "solver", "hessian_regularization_decreases", Between(0, 100),
      "SQP only: the inertia correction's delta_w is lowered by quarters up "
      "to this many times while the inertia stays right (0: IPOPT's rule)",
      [](O& o) -> int& { return o.solver.hessian_regularization_decreases; }));
  keys.push_back(Boolean(
      "solver", "restart_when_infeasible",
      "SQP only: a stage that ends locally infeasible starts once more from "
      "its starting point at the maximal penalty",
      [](O& o) -> bool& { return o.solver.restart_when_infeasible; }));
  keys.push_back(Boolean("solver", "verbose",
                         "also print the per-iteration log on stdout",
                         [](O& o) -> bool& { return o.solver.verbose; }));
  // output
  keys.push_back(
      Integer("output", "trajectory_samples", Between(2, 1000000),
              "points of the fine uniform grid of trajectory.csv",
              [](O& o) -> int& { return o.output.trajectory_samples; }));
  return keys;
}

}  // namespace

bool OptionRange::Contains(double value) const {
  if (min_inclusive ? value < min : value <= min) return false;
  if (max_inclusive ? value > max : value >= max) return false;
  return true;
}

std::string OptionRange::ToString() const {
  const bool has_min = min > -kHuge;
  const bool has_max = max < kHuge;
  if (has_min && has_max) {
    return std::string("in ") + (min_inclusive ? "[" : "(") +
           FormatDouble(min) + ", " + FormatDouble(max) +
           (max_inclusive ? "]" : ")");
  }
  if (has_min) return (min_inclusive ? ">= " : "> ") + FormatDouble(min);
  if (has_max) return (max_inclusive ? "<= " : "< ") + FormatDouble(max);
  return "any";
}

std::string OptionKey::AllowedText() const {
  switch (type) {
    case OptionType::kDouble: {
      std::string text = "a number " + range.ToString();
      if (!unit.empty()) text += " (" + unit + ")";
      if (infinity_is_no_limit) text += " or .inf (no limit)";
      return text;
    }
    case OptionType::kInt:
      return "an integer " + range.ToString();
    case OptionType::kBool:
      return "true or false";
    case OptionType::kEnum: {
      std::string text;
      for (const std::string& choice : choices) {
        text += (text.empty() ? "" : " | ") + choice;
      }
      return text;
    }
  }
  return "";
}

std::string OptionKey::ValueText(const WalkingStepOptions& options) const {
  WalkingStepOptions& o = const_cast<WalkingStepOptions&>(options);
  switch (type) {
    case OptionType::kDouble:
      // YAML's spelling: a plain inf would be a string to other readers.
      if (std::isinf(number(o))) return number(o) > 0 ? ".inf" : "-.inf";
      return FormatDouble(number(o));
    case OptionType::kInt:
      return std::to_string(integer(o));
    case OptionType::kBool:
      return boolean(o) ? "true" : "false";
    case OptionType::kEnum:
      return get_choice(options);
  }
  return "";
}

namespace {

// The rules between keys, in WalkingStepOptions::IsValid's words.
void AddRules(std::vector<OptionKey>* keys) {
  const std::pair<const char*, const char*> rules[] = {
      {"task.num_nodes", ">= task.num_control_points"},
      {"task.num_control_points", "<= task.num_nodes"},
      {"contact.mu_dynamic", "<= contact.mu_static"},
      {"contact.max_complementarity_penalty",
       ">= contact.complementarity_penalty"},
      {"continuation.coarse_num_nodes", "0 (off) or >= 4"},
      {"continuation.coarse_num_control_points",
       "<= continuation.coarse_num_nodes"},
      {"solver.acceptable_tolerance", ">= solver.tolerance"},
  };
  for (OptionKey& key : *keys) {
    for (const auto& rule : rules) {
      if (key.path() == rule.first) key.rule = rule.second;
    }
  }
}

}  // namespace

const std::vector<OptionKey>& OptionKeys() {
  static const std::vector<OptionKey>* keys = [] {
    auto* made = new std::vector<OptionKey>(MakeOptionKeys());
    AddRules(made);
    return made;
  }();
  return *keys;
}

const OptionKey* FindOptionKey(const std::string& path) {
  for (const OptionKey& key : OptionKeys()) {
    if (key.path() == path) return &key;
  }
  return nullptr;
}

const std::vector<std::string>& OptionSections() {
  static const std::vector<std::string>* sections =
      new std::vector<std::string>{"model",        "task",   "contact",
                                   "continuation", "solver", "output"};
  return *sections;
}

const std::vector<std::string>& LinkNumericFields() {
  static const std::vector<std::string>* fields = new std::vector<std::string>{
      "length", "mass", "mass_position", "inertia", "joint_min", "joint_max"};
  return *fields;
}

double& LinkNumericField(Link& link, const std::string& field) {
  if (field == "length") return link.length;
  if (field == "mass") return link.mass;
  if (field == "mass_position") return link.mass_position;
  if (field == "inertia") return link.inertia;
  if (field == "joint_min") return link.joint_min;
  return link.joint_max;
}

OptionRange GravityRange() { return Between(1e-2, 1e3); }

OptionRange LinkFieldRange(const std::string& field) {
  // Finite limits beyond this are no limits a joint meets, and make the
  // KKT matrix's entries overflow (1e300 did); .inf says "no limit".
  if (field == "joint_min" || field == "joint_max") return Between(-1e4, 1e4);
  if (field == "mass" || field == "inertia") return Between(0, 1e6);
  return Between(0, 100);  // length, mass_position
}

std::string LinkFieldUnit(const std::string& field) {
  if (field == "joint_min" || field == "joint_max") return "rad";
  if (field == "inertia") return "kg m^2";
  return field == "mass" ? "kg" : "m";
}

std::string LinkFieldAllowed(const std::string& field) {
  if (field == "joint_min" || field == "joint_max") {
    return "a number " + LinkFieldRange(field).ToString() +
           " or .inf/-.inf (rad)";
  }
  return "a number " + LinkFieldRange(field).ToString() + " (" +
         LinkFieldUnit(field) + ")";
}

std::string LinkNumericFieldOf(const std::string& path) {
  const std::string links = "model.links.";
  const size_t dot = path.rfind('.');
  if (path.rfind(links, 0) != 0 || dot <= links.size()) return "";
  const std::string field = path.substr(dot + 1);
  const std::vector<std::string>& fields = LinkNumericFields();
  return std::find(fields.begin(), fields.end(), field) != fields.end() ? field
                                                                        : "";
}

std::string KeyUnit(const std::string& path) {
  if (const OptionKey* key = FindOptionKey(path)) return key->unit;
  if (path == "model.gravity") return "m/s^2";
  const std::string field = LinkNumericFieldOf(path);
  return field.empty() ? "" : LinkFieldUnit(field);
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> previous(b.size() + 1), current(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) previous[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int substitution = previous[j - 1] + (a[i - 1] != b[j - 1]);
      current[j] =
          std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

std::string ClosestMatch(const std::string& word,
                         const std::vector<std::string>& candidates) {
  std::string best;
  int best_distance = std::max<int>(2, static_cast<int>(word.size()) / 3) + 1;
  for (const std::string& candidate : candidates) {
    const int distance = EditDistance(word, candidate);
    // A candidate only as near as rewriting every character of the longer
    // word is no likeness ("xx" and "rs"), however short the two are.
    const bool alike =
        distance < static_cast<int>(std::max(word.size(), candidate.size()));
    if (alike && distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

}  // namespace walkopt
