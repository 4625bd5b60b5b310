// walkopt: every input of one walking-step optimization (one study case).
//
// Each field is a config key of the same name under its section (docs/config.md
// documents units, defaults and ranges): `task.period`, `contact.mu_static`,
// `continuation.stages`, `solver.backend`, ...
#ifndef WALKOPT_WALKING_STEP_OPTIONS_H_
#define WALKOPT_WALKING_STEP_OPTIONS_H_

#include <string>

#include "walkopt/nlp_solver.h"
#include "walkopt/planar_model.h"

namespace walkopt {

// The step to take (seed section 3).
struct StepTask {
  double period = 0.5;     // T, s (> 0)
  double sl_guess = 0.4;   // half step of the initial guess, m (> 0)
  double min_speed = 0.5;  // v_min, m/s (>= 0); sl >= v_min T
  int num_nodes = 19;      // N time nodes on [0, T] (>= 4)
  // Per moving joint, 4 ... num_nodes: with more, motions between the nodes
  // are seen by no row and no cost term. Well below num_nodes (the seed:
  // about half) the torques between the nodes follow those at the nodes.
  int num_control_points = 9;
  // Swing-foot clearance eps(t) = clearance_height * 4 (t/T) (1 - t/T), m (>=
  // 0).
  double clearance_height = 0.0;
  bool joint_limits = true;  // impose the model's joint limits
  // The swing foot lands at rest: its velocity at T is 0, so the next step
  // starts from the state this one ends in. Without it (the seed) the
  // landing velocity is free and taken away in a jump that the formulation,
  // which has no impact map, does not charge (docs/formulation.md,
  // "Landing at rest").
  bool soft_landing = false;
};

// Contact model (seed eqs. 5-8).
struct ContactParameters {
  double mu_static = 0.8;            // mu_S (>= 0)
  double mu_dynamic = 0.6;           // mu_D (0 <= mu_D <= mu_S)
  double contact_sharpness = 1e5;    // a in f1(y) = exp(-a y^2), 1/m^2 (> 0)
  double sliding_sharpness = 100.0;  // b in f2(xd) = -tanh(b xd), s/m (> 0)
  double contact_threshold = 0.1;    // lambda_y above which t_c is read, N
  // pi of the elastic complementarity: rows (6), (7), (8) are relaxed to
  // |r| <= s with one slack s >= 0 and pi s is added to the cost (an exact
  // penalty: s = 0 at a solution once pi exceeds the sum of the rows'
  // multipliers; docs/formulation.md, "Elastic complementarity"). > 0.
  double complementarity_penalty = 1000.0;
  // Largest pi: a last stage that ends at a KKT point of the relaxed problem
  // with s > 0 (pi below the sum of the multipliers) is solved again from
  // that point with pi raised tenfold (capped at this value) until pi
  // reaches this value (Anitescu's elastic mode). Equal to
  // complementarity_penalty: no raise. >= complementarity_penalty.
  double max_complementarity_penalty = 1e5;
};

// Continuation on (a, b): `stages` solves from (a_start, b_start) to the
// configured (a, b), geometric in between, each warm-started from the last.
struct ContinuationOptions {
  int stages = 3;  // >= 1; 1 = no continuation
  double contact_sharpness_start = 1e3;
  double sliding_sharpness_start = 20.0;
  // Iteration limit of every stage but the last (which has
  // solver.max_iterations): the intermediate stages only bring the warm
  // start near the sharper problem. >= 1.
  int stage_max_iterations = 200;
  // Restarts of a failed last stage from its final point with the
  // multipliers reset (each kept in WalkingStepResult::stages). >= 0.
  int restarts = 2;
  // Grid sequencing: with coarse_num_nodes > 0 the whole continuation
  // (restarts and penalty raises included) runs first on a grid of
  // coarse_num_nodes nodes and coarse_num_control_points control points per
  // joint; its final point, resampled onto the next grid
  // (WalkingStepProblem::Resample), starts one more solve there at the final
  // (a, b) with fresh multipliers, restarted and its penalty raised like a
  // last stage, and so on up to the task's grid. The grid_levels grids are
  // geometric in nodes and control points from the coarse grid to the
  // task's; a level that rounds to no more nodes than the one before, or to
  // the task's, is left out. A warm start of the task's own size skips the
  // coarser grids, and so does a coarse grid of the task's nodes and
  // control points or of more nodes. 0 (off) or >= 4. The default is Table
  // 1's grid: from the automatic initial guess the continuation rarely
  // converges on grids of 50 nodes or more, from a solution on 19 nodes it
  // mostly does (docs/formulation.md, "Grid sequencing").
  int coarse_num_nodes = 19;
  int coarse_num_control_points = 9;  // 4 ... coarse_num_nodes
  int grid_levels = 2;  // >= 2, the coarse and task grids included
};

struct OutputOptions {
  int trajectory_samples = 201;  // points of the fine uniform grid (>= 2)
};

struct WalkingStepOptions {
  PlanarModel model = PlanarModel::SeedBiped();
  StepTask task;
  ContactParameters contact;
  ContinuationOptions continuation;
  // NlpSolverOptions' defaults, but without the SQP's restart of a locally
  // infeasible solve (solver.restart_when_infeasible): the continuation
  // restarts a failed stage itself (continuation.restarts), and the
  // walking step's measurements in docs/ were made so.
  static NlpSolverOptions DefaultSolverOptions();
  NlpSolverOptions solver = DefaultSolverOptions();
  OutputOptions output;

  // False, with "key: found X, allowed Y", unless every option lies in the
  // range docs/config.md gives for its key, the rules between keys hold
  // (control points <= nodes, mu_dynamic <= mu_static, ...) and the
  // automatic initial guess, from which every solve starts, exists
  // (WalkingStepProblem::CanGuess: a biped whose legs reach the half step):
  // options built in code meet exactly the rules a config file must.
  bool IsValid(std::string* error) const;
};

}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_OPTIONS_H_
