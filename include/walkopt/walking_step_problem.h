// walkopt: the seed's walking-step NLP, transcribed onto AutoDiffNlp.
//
// Most users call SolveWalkingStep (walking_step.h), which builds this
// problem once per continuation stage. Use the class directly to hand the
// very same NLP object to several solvers (benchmarks), to check its
// derivatives, or to evaluate a decision vector:
//
//   walkopt::WalkingStepOptions options;
//   std::string error;
//   if (!options.IsValid(&error)) ...
//   walkopt::WalkingStepProblem problem(options,
//                                       options.contact.contact_sharpness,
//                                       options.contact.sliding_sharpness);
//   std::vector<double> x = problem.InitialGuess();
//   walkopt::SolverSummary summary;
//   walkopt::SolveNlp(&problem.nlp(), options.solver, {x, {}, {}}, &summary);
//   walkopt::TrajectorySample s = problem.Sample(summary.x, 0.25);
//
// Decision vector (docs/formulation.md): the B-spline control points of the
// biped's n joint angles q[3..3+n) (joint-major: joint j's K control points
// are contiguous), then lambda_x and lambda_y at nodes 1..N-1 in units of the
// body weight M g (lambda is 0 at node 0 by (3) and is not a variable
// there), then the half step sl in m, then the elastic slack s >= 0 of the
// complementarity rows (slack_index()). The three root coordinates (x0, y0,
// rot0) are held at 0: the stance foot is fixed and flat.
//
// The constructor requires options.IsValid() and CanGuess(options) (a
// biped model whose legs reach the guessed step, see InitialGuess); it
// throws std::invalid_argument otherwise.
#ifndef WALKOPT_WALKING_STEP_PROBLEM_H_
#define WALKOPT_WALKING_STEP_PROBLEM_H_

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "walkopt/autodiff_nlp.h"
#include "walkopt/cubic_bspline.h"
#include "walkopt/walking_step.h"
#include "walkopt/walking_step_options.h"

namespace walkopt {

class WalkingStepProblem {
 public:
  // a, b: the smoothing parameters of f1 and f2 for this problem (the
  // continuation builds one problem per (a, b)).
  WalkingStepProblem(const WalkingStepOptions& options, double a, double b);

  AutoDiffNlp& nlp() { return *nlp_; }
  const WalkingStepOptions& options() const { return options_; }
  int num_joints() const { return num_joints_; }
  int num_nodes() const { return options_.task.num_nodes; }
  double node_time(int h) const;

  // Indices into the decision vector (std::out_of_range for a joint,
  // control point or node that the problem does not have).
  int control_point_index(int joint, int k) const;
  // -1 at node 0, where lambda is fixed at 0.
  int lambda_x_index(int node) const;
  int lambda_y_index(int node) const;
  int sl_index() const { return sl_index_; }
  int slack_index() const { return slack_index_; }
  double sl_lower() const { return sl_lower_; }
  // The half step's lower bound sl_LB = max(v_min T, 1 mm).
  static double SlLower(const StepTask& task);
  // The size of the decision vector for `options`, without building the
  // problem: control points per joint, lambda at nodes 1 to N-1, sl and the
  // complementarity slack.
  static int NumVariables(const WalkingStepOptions& options);

  // Whether InitialGuess can be built for valid `options`: the model must be
  // a biped (four links with mirror_reversed: true from P0 to the tip) whose
  // legs reach the half step max(task.sl_guess, SlLower). Else false, with
  // the reason in *error (what the constructor would throw) and in *key,
  // each when given, the config key it is about: "model", "model.tip_link",
  // "model.links.<name>.mirror_reversed" (a mirrored link between P0 and
  // the tip without the flag), "task.sl_guess" or "task.min_speed"
  // (whichever sets the step).
  static bool CanGuess(const WalkingStepOptions& options, std::string* error,
                       std::string* key = nullptr);

  // The automatic initial guess (docs/formulation.md): symmetric start and
  // end postures by inverse kinematics for a step of options.task.sl_guess,
  // a smooth interpolation with swing-leg flexion, and a lambda profile that
  // loads the swing foot over the last quarter of the step; the elastic
  // slack at the complementarity residual. The NLP's starting point
  // (nlp().GetStartingPoint).
  std::vector<double> InitialGuess() const;

  // This problem's decision vector for the motion that `source`'s x
  // describes, on this problem's grid (grid sequencing, docs/formulation.md):
  // each joint's spline refitted to source's (least squares, end values and
  // rates weighted), lambda at this grid's nodes interpolated linearly
  // between source's, sl copied, and the elastic slack set to the
  // complementarity residual. Needs the same model: the number of joints and
  // the period are checked (std::invalid_argument otherwise).
  std::vector<double> Resample(const WalkingStepProblem& source,
                               const std::vector<double>& x);

  // The biped at time t in [0, T] for decision vector x: q, qd, qdd from the
  // splines, lambda interpolated linearly between nodes, tau from inverse
  // dynamics with that lambda. A t outside [0, T] is clamped to it (and so
  // is the sample's t). This and
  // the functions below throw std::invalid_argument when x does not have
  // nlp().num_variables() entries (or t is NaN).
  TrajectorySample Sample(const std::vector<double>& x, double t) const;

  // f0 and COT of decision vector x (trapezoidal rule over the nodes, the
  // quadrature the cost is optimized with).
  double TorqueCost(const std::vector<double>& x) const;
  double CostOfTransport(const std::vector<double>& x) const;

  // The family of constraint row i ("normal_force", "symmetry_posture", ...;
  // docs/formulation.md); std::out_of_range for a row it does not have.
  // The same names as nlp().constraint_family(i).
  std::string row_family(int i) const;

  // The worst violation of each constraint family (and "bounds") at x.
  std::vector<ConstraintFamilyViolation> Violations(
      std::vector<double> x) const;

  // max |r| over the complementarity rows (6), (7), (8) at x, unrelaxed.
  double ComplementarityResidual(std::vector<double> x) const;

 private:
  void CheckSize(const std::vector<double>& x, const char* function) const;
  void AddVariables();
  void AddNodeBlocks();
  void AddBoundaryBlocks();
  void AddJointLimitBlocks();
  std::vector<int> NodeInputs(int node) const;
  // lambda_x and lambda_y at time t, piecewise linear between the nodes (0
  // at node 0), times `scale`: 1 for the variables' units of M g, M g for N.
  std::array<double, 2> Lambda(const std::vector<double>& x, double t,
                               double scale) const;
  void NameRows(const std::vector<std::string>& families);

  WalkingStepOptions options_;
  double contact_sharpness_;
  double sliding_sharpness_;
  CubicBSpline spline_;
  int num_joints_;
  int num_control_points_;
  int lambda_offset_ = 0;
  int sl_index_ = 0;
  int slack_index_ = 0;
  double sl_lower_ = 0.0;  // max(v_min T, 1 mm)
  std::unique_ptr<AutoDiffNlp> nlp_;
};

}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_PROBLEM_H_
