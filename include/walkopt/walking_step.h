// walkopt: one walking step with the contact time predicted (the seed's NLP).
//
//   walkopt::WalkingStepOptions options;       // configs/table1.yaml, case B
//   options.task.period = 0.5;
//   options.task.sl_guess = 0.4;
//   walkopt::WalkingStepResult result;
//   walkopt::SolveWalkingStep(options, nullptr, &result);
//   std::cout << result.sl << " m, t_c = " << result.contact_time_percent
//             << " % of T\n";   // NaN: no contact predicted (as for B)
//
// SolveWalkingStep builds the transcription (docs/formulation.md), the
// automatic initial guess, runs the continuation on the smoothing parameters
// and evaluates every result figure. It never throws for a failed
// optimization: the outcome is in result.termination_type and message.
#ifndef WALKOPT_WALKING_STEP_H_
#define WALKOPT_WALKING_STEP_H_

#include <limits>
#include <string>
#include <vector>

#include "walkopt/solver_summary.h"
#include "walkopt/walking_step_options.h"

namespace walkopt {

// The state of the biped at one time; vectors have model.num_coordinates()
// entries, ordered as q (planar_model.h). SI units: m, rad, s, N, N m.
struct TrajectorySample {
  double t = 0.0;
  std::vector<double> q, qd, qdd, tau;
  double lambda_x = 0.0, lambda_y = 0.0;  // swing-foot GRF, N
  double foot_x = 0.0, foot_y = 0.0;      // swing ankle (tip) position, m
  double foot_xd = 0.0, foot_yd = 0.0;    // and velocity, m/s
  double clearance = 0.0;                 // eps(t), m
  double com_x = 0.0, com_y = 0.0;        // centre of mass, m
  double kinetic_energy = 0.0;            // J (forward_dynamics.h)
};

// The worst violation of one constraint family over all nodes.
struct ConstraintFamilyViolation {
  std::string family;  // "dynamics", "friction_cone", ...
  double max_violation = 0.0;
};

// One solve of the continuation on (a, b).
struct ContinuationStage {
  double contact_sharpness = 0.0;        // a
  double sliding_sharpness = 0.0;        // b
  double complementarity_penalty = 0.0;  // pi
  // 0: the stage's first solve at this pi; k: its k-th restart.
  int restart = 0;
  // The grid solved on: the task's, or for grid sequencing the coarse grid
  // (continuation.coarse_num_nodes, coarse_num_control_points) or one between.
  int num_nodes = 0;
  int num_control_points = 0;
  SolverSummary summary;
};

struct WalkingStepResult {
  TerminationType termination_type = TerminationType::kInvalidInput;
  std::string message;

  // The figures stay NaN where no solve evaluated them (invalid input, a
  // problem that cannot be evaluated at its start), so that no file shows
  // a made-up 0.
  static constexpr double kNotEvaluated =
      std::numeric_limits<double>::quiet_NaN();
  double total_mass = 0.0;          // kg
  double sl = kNotEvaluated;        // optimal half step, m
  double sl_lower = kNotEvaluated;  // max(v_min T, 1 mm), m
  double speed = kNotEvaluated;     // sl / T, m/s
  // First node with lambda_y > contact.contact_threshold; NaN without one.
  double contact_time = kNotEvaluated;          // s
  double contact_time_percent = kNotEvaluated;  // % of T
  double f0 = kNotEvaluated;   // normalized torque cost (dimensionless)
  double cot = kNotEvaluated;  // cost of transport (dimensionless)
  double max_violation = kNotEvaluated;  // over every constraint family
  std::vector<ConstraintFamilyViolation> violations;

  // One entry per solve: each continuation stage, then any restart of the
  // last stage (continuation.restarts), then any solve of the last stage at
  // a raised complementarity penalty (contact.max_complementarity_penalty)
  // with its restarts; with grid sequencing all of these on the coarse grid
  // and then the same for the one stage on each finer grid. The last entry
  // is the answer.
  std::vector<ContinuationStage> stages;
  std::vector<TrajectorySample> nodes;       // at the N optimization nodes
  std::vector<TrajectorySample> trajectory;  // on the fine uniform grid
  // The final decision vector, for warm starts; the multipliers that go
  // with it are stages.back().summary's (WarmStart's other fields).
  std::vector<double> x;
  // Whether the first solve started from the warm start given: false when
  // there was none or it did not fit (its size is neither the task grid's
  // nor, with grid sequencing, the coarse grid's), and the automatic
  // initial guess was used.
  bool warm_started = false;
  double solve_seconds = 0.0;

  bool converged() const { return IsSuccess(termination_type); }
};

// Solves one step. `warm_start` (may be null) must come from a problem of
// the same size (nodes, control points, model); otherwise it is ignored and
// the automatic initial guess is used (result->warm_started). Its
// multipliers are used only where their counts fit too: a problem of the
// same size may have other rows (task.joint_limits), and then x alone
// starts the solve. Returns result->converged(); a null result returns
// false and solves nothing.
bool SolveWalkingStep(const WalkingStepOptions& options,
                      const WarmStart* warm_start, WalkingStepResult* result);

// Whether the solution of a step solved with `from` can warm-start
// SolveWalkingStep(to, ...): the models have the same links, and it has the
// size of to's problem, or, under grid sequencing, of to's coarse grid; false
// when either is invalid (WalkingStepOptions::IsValid). A study
// chains a case to its neighbour only where it does (docs/config.md, "Warm
// starts").
bool WarmStartFits(const WalkingStepOptions& from,
                   const WalkingStepOptions& to);

}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_H_
