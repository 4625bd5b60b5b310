#include "walkopt/walking_step_options.h"

#include <cmath>
#include <limits>

#include "number_format.h"
#include "option_keys.h"
#include "walkopt/walking_step_problem.h"

namespace walkopt {
namespace {

// Accumulates the first failed check as "key: found X, allowed Y".
class Checker {
 public:
  void Check(const std::string& key, double value, bool ok,
             const std::string& allowed) {
    Check(key, FormatDouble(value), ok, allowed);
  }
  void Check(const std::string& key, const std::string& found, bool ok,
             const std::string& allowed) {
    if (ok || !message_.empty()) return;
    message_ = key + ": found " + found + ", allowed " + allowed;
  }
  bool Report(std::string* error) const {
    if (message_.empty()) return true;
    if (error != nullptr) *error = message_;
    return false;
  }

 private:
  std::string message_;
};

// Every key of the config table (option_keys.h) in the range the loader
// allows, so that options built in code meet the rules a config must.
void CheckKeyRanges(const WalkingStepOptions& options, Checker* check) {
  WalkingStepOptions copy = options;  // the table's accessors are mutable
  for (const OptionKey& key : OptionKeys()) {
    if (!key.numeric()) continue;
    const double value = key.type == OptionType::kInt
                             ? static_cast<double>(key.integer(copy))
                             : key.number(copy);
    const bool no_limit = key.infinity_is_no_limit &&
                          value == std::numeric_limits<double>::infinity();
    const bool ok =
        no_limit || (std::isfinite(value) && key.range.Contains(value));
    check->Check(key.path(), key.ValueText(options), ok, key.AllowedText());
  }
}

// The ranges the loader allows a model (option_keys.h).
void CheckModelRanges(const PlanarModel& model, Checker* check) {
  check->Check("model.gravity", model.gravity(),
               GravityRange().Contains(model.gravity()),
               "a number " + GravityRange().ToString());
  for (Link link : model.links()) {
    for (const std::string& field : LinkNumericFields()) {
      const double value = LinkNumericField(link, field);
      // A joint limit may be infinite: no limit on that side.
      const bool no_limit = field.rfind("joint_", 0) == 0 && std::isinf(value);
      check->Check("model.links." + link.name + "." + field, value,
                   no_limit || LinkFieldRange(field).Contains(value),
                   LinkFieldAllowed(field));
    }
  }
  check->Check("model total mass", model.total_mass(),
               model.total_mass() >= kMinTotalMass,
               "at least " + FormatDouble(kMinTotalMass) + " kg");
}

}  // namespace

NlpSolverOptions WalkingStepOptions::DefaultSolverOptions() {
  NlpSolverOptions options;
  options.restart_when_infeasible = false;
  return options;
}

bool WalkingStepOptions::IsValid(std::string* error) const {
  // The ranges first: they name the key and what it allows, which the
  // model's own check (a gravity >= 0, say) is wider than.
  Checker check;
  CheckModelRanges(model, &check);
  if (!check.Report(error)) return false;
  std::string model_error;
  if (!model.IsValid(&model_error)) {
    if (error != nullptr) *error = "model: " + model_error;
    return false;
  }
  CheckKeyRanges(*this, &check);
  // More control points than nodes leave motions between the nodes that no
  // row and no cost term sees.
  check.Check("task.num_control_points", task.num_control_points,
              task.num_control_points <= task.num_nodes,
              "an integer <= task.num_nodes");
  check.Check("contact.mu_dynamic", contact.mu_dynamic,
              contact.mu_dynamic <= contact.mu_static,
              "a value <= contact.mu_static");
  check.Check(
      "contact.max_complementarity_penalty",
      contact.max_complementarity_penalty,
      contact.max_complementarity_penalty >= contact.complementarity_penalty,
      "a value >= contact.complementarity_penalty");
  check.Check(
      "continuation.coarse_num_nodes", continuation.coarse_num_nodes,
      continuation.coarse_num_nodes == 0 || continuation.coarse_num_nodes >= 4,
      "0 (off) or an integer >= 4");
  check.Check("continuation.coarse_num_control_points",
              continuation.coarse_num_control_points,
              continuation.coarse_num_nodes == 0 ||
                  continuation.coarse_num_control_points <=
                      continuation.coarse_num_nodes,
              "an integer <= continuation.coarse_num_nodes");
  check.Check("solver.acceptable_tolerance", solver.acceptable_tolerance,
              solver.acceptable_tolerance >= solver.tolerance,
              "a value >= solver.tolerance");
  // As the loader refuses it: the torque cost is no declared least-squares
  // objective, so every stage would end as invalid input.
  check.Check("solver.hessian",
              FindOptionKey("solver.hessian")->ValueText(*this),
              solver.hessian != HessianApproximation::kGaussNewton,
              "exact | quasi_newton (the walking-step objective is not "
              "declared as least-squares residuals)");
  if (!check.Report(error)) return false;
  std::string solver_error;
  if (!solver.IsValid(&solver_error)) {
    if (error != nullptr) *error = "solver: " + solver_error;
    return false;
  }
  // Every solve starts from the automatic guess's problem, warm-started or
  // not (walking_step.h).
  std::string guess_error, guess_key;
  if (!WalkingStepProblem::CanGuess(*this, &guess_error, &guess_key)) {
    if (error != nullptr) *error = guess_key + ": " + guess_error;
    return false;
  }
  return true;
}

}  // namespace walkopt
