#include "walkopt/walking_step_options.h"

#include <cmath>
#include <sstream>

namespace walkopt {
namespace {

// Accumulates the first failed check as "key: found X, allowed Y".
class Checker {
 public:
  void Positive(const char* key, double value) {
    Check(key, value, std::isfinite(value) && value > 0.0,
          "a finite number > 0");
  }
  void NonNegative(const char* key, double value) {
    Check(key, value, std::isfinite(value) && value >= 0.0,
          "a finite number >= 0");
  }
  void AtLeast(const char* key, int value, int minimum) {
    std::ostringstream allowed;
    allowed << "an integer >= " << minimum;
    Check(key, value, value >= minimum, allowed.str());
  }
  void Check(const char* key, double value, bool ok,
             const std::string& allowed) {
    if (ok || !message_.empty()) return;
    std::ostringstream out;
    out << key << ": found " << value << ", allowed " << allowed;
    message_ = out.str();
  }
  bool Report(std::string* error) const {
    if (message_.empty()) return true;
    if (error != nullptr) *error = message_;
    return false;
  }
  bool failed() const { return !message_.empty(); }

 private:
  std::string message_;
};

}  // namespace

bool WalkingStepOptions::IsValid(std::string* error) const {
  std::string model_error;
  if (!model.IsValid(&model_error)) {
    if (error != nullptr) *error = "model: " + model_error;
    return false;
  }
  Checker check;
  // f0 and COT divide by powers of M g.
  check.Positive("model.gravity", model.gravity());
  check.Positive("task.period", task.period);
  check.Positive("task.sl_guess", task.sl_guess);
  check.NonNegative("task.min_speed", task.min_speed);
  check.AtLeast("task.num_nodes", task.num_nodes, 4);
  check.AtLeast("task.num_control_points", task.num_control_points, 4);
  // More control points than nodes leave motions between the nodes that no
  // row and no cost term sees.
  check.Check("task.num_control_points", task.num_control_points,
              task.num_control_points <= task.num_nodes,
              "an integer <= task.num_nodes");
  check.NonNegative("task.clearance_height", task.clearance_height);
  check.NonNegative("contact.mu_static", contact.mu_static);
  check.NonNegative("contact.mu_dynamic", contact.mu_dynamic);
  check.Check("contact.mu_dynamic", contact.mu_dynamic,
              contact.mu_dynamic <= contact.mu_static,
              "a value <= contact.mu_static");
  check.Positive("contact.contact_sharpness", contact.contact_sharpness);
  check.Positive("contact.sliding_sharpness", contact.sliding_sharpness);
  check.NonNegative("contact.contact_threshold", contact.contact_threshold);
  check.Positive("contact.complementarity_penalty",
                 contact.complementarity_penalty);
  check.Check("contact.max_complementarity_penalty",
              contact.max_complementarity_penalty,
              std::isfinite(contact.max_complementarity_penalty) &&
                  contact.max_complementarity_penalty >=
                      contact.complementarity_penalty,
              "a finite value >= contact.complementarity_penalty");
  check.AtLeast("continuation.stages", continuation.stages, 1);
  check.Positive("continuation.contact_sharpness_start",
                 continuation.contact_sharpness_start);
  check.Positive("continuation.sliding_sharpness_start",
                 continuation.sliding_sharpness_start);
  check.AtLeast("continuation.stage_max_iterations",
                continuation.stage_max_iterations, 1);
  check.AtLeast("continuation.restarts", continuation.restarts, 0);
  check.Check(
      "continuation.coarse_num_nodes", continuation.coarse_num_nodes,
      continuation.coarse_num_nodes == 0 || continuation.coarse_num_nodes >= 4,
      "0 (off) or an integer >= 4");
  check.AtLeast("continuation.coarse_num_control_points",
                continuation.coarse_num_control_points, 4);
  check.Check("continuation.coarse_num_control_points",
              continuation.coarse_num_control_points,
              continuation.coarse_num_nodes == 0 ||
                  continuation.coarse_num_control_points <=
                      continuation.coarse_num_nodes,
              "an integer <= continuation.coarse_num_nodes");
  check.AtLeast("continuation.grid_levels", continuation.grid_levels, 2);
  check.AtLeast("output.trajectory_samples", output.trajectory_samples, 2);
  if (!check.Report(error)) return false;
  std::string solver_error;
  if (!solver.IsValid(&solver_error)) {
    if (error != nullptr) *error = "solver: " + solver_error;
    return false;
  }
  return true;
}

}  // namespace walkopt
