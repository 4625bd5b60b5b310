#include "walkopt/walking_step.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "number_format.h"
#include "walkopt/walking_step_problem.h"

namespace walkopt {
namespace {

// Stage k of `stages` on the geometric path from `start` to `end`.
double Geometric(double start, double end, int k, int stages) {
  if (stages == 1) return end;
  return start * std::pow(end / start, static_cast<double>(k) / (stages - 1));
}

void Fail(TerminationType type, const std::string& message,
          WalkingStepResult* result) {
  result->termination_type = type;
  result->message = message;
}

// Every result figure of the final stage's solution x.
void EvaluateResult(WalkingStepProblem* problem, const std::vector<double>& x,
                    WalkingStepResult* result) {
  const WalkingStepOptions& options = problem->options();
  const double T = options.task.period;
  result->x = x;
  result->sl = x[problem->sl_index()];
  result->speed = result->sl / T;
  result->f0 = problem->TorqueCost(x);
  result->cot = problem->CostOfTransport(x);
  result->violations = problem->Violations(x);
  result->max_violation = 0.0;
  for (const ConstraintFamilyViolation& v : result->violations) {
    // A family not evaluated makes the whole unknown, not 0 (std::max
    // would drop its NaN).
    if (std::isnan(v.max_violation)) {
      result->max_violation = v.max_violation;
      break;
    }
    result->max_violation = std::max(result->max_violation, v.max_violation);
  }
  result->contact_time = std::numeric_limits<double>::quiet_NaN();
  result->contact_time_percent = std::numeric_limits<double>::quiet_NaN();
  result->nodes.clear();
  for (int h = 0; h < problem->num_nodes(); ++h) {
    result->nodes.push_back(problem->Sample(x, problem->node_time(h)));
    if (std::isnan(result->contact_time) &&
        result->nodes.back().lambda_y > options.contact.contact_threshold) {
      result->contact_time = problem->node_time(h);
      result->contact_time_percent = 100.0 * result->contact_time / T;
    }
  }
  const int samples = options.output.trajectory_samples;
  result->trajectory.clear();
  for (int s = 0; s < samples; ++s) {
    const double t = s == samples - 1 ? T : T * s / (samples - 1);
    result->trajectory.push_back(problem->Sample(x, t));
  }
}

// Stage `stage` of the continuation, appended to result->stages. Every stage
// but the last is capped at continuation.stage_max_iterations; a failed last
// stage is restarted from its final point with fresh multipliers, each
// restart appended too: on these degenerate rows a failure is typically the
// multipliers of redundant rows drifting large, which inflates the
// constraint curvature in the Hessian and shortens every step.
void SolveStage(WalkingStepProblem* problem, const WalkingStepOptions& options,
                bool last, const WarmStart& start, ContinuationStage stage,
                WalkingStepResult* result) {
  NlpSolverOptions solver = options.solver;
  if (!last) {
    solver.max_iterations = std::min(solver.max_iterations,
                                     options.continuation.stage_max_iterations);
  }
  stage.complementarity_penalty = options.contact.complementarity_penalty;
  SolveNlp(&problem->nlp(), solver, start, &stage.summary);
  for (int r = 0;
       last && r < options.continuation.restarts &&
       !IsSuccess(stage.summary.termination_type) && !stage.summary.x.empty();
       ++r) {
    result->stages.push_back(stage);
    stage.summary = SolverSummary();
    stage.restart = r + 1;
    SolveNlp(&problem->nlp(), solver,
             WarmStart{result->stages.back().summary.x, {}, {}},
             &stage.summary);
  }
  result->stages.push_back(stage);
}

// The last solve's outcome, and every result figure of its point.
void Conclude(WalkingStepProblem* problem, double initial_penalty, int stage,
              int stages, WalkingStepResult* result) {
  const ContinuationStage& solve = result->stages.back();
  result->termination_type = solve.summary.termination_type;
  std::string detail =
      solve.restart > 0 ? "restart " + std::to_string(solve.restart) : "";
  if (solve.complementarity_penalty != initial_penalty) {
    detail += std::string(detail.empty() ? "" : ", ") +
              "complementarity penalty " +
              FormatDouble(solve.complementarity_penalty);
  }
  result->message = "stage " + std::to_string(stage) + "/" +
                    std::to_string(stages) +
                    (detail.empty() ? "" : " (" + detail + ")") + ": " +
                    solve.summary.message;
  if (!solve.summary.x.empty()) {
    EvaluateResult(problem, solve.summary.x, result);
  }
}

// A KKT point of the elastic problem whose slack did not vanish: a
// stationary point of the penalty pi s, not a solution of the step.
bool SlackRemains(const WalkingStepOptions& options,
                  const WalkingStepResult& result) {
  return result.converged() &&
         result.max_violation > options.solver.constraint_tolerance;
}

// A stage on options' grid at (a, b).
ContinuationStage NewStage(const WalkingStepOptions& options, double a,
                           double b) {
  ContinuationStage stage;
  stage.contact_sharpness = a;
  stage.sliding_sharpness = b;
  stage.num_nodes = options.task.num_nodes;
  stage.num_control_points = options.task.num_control_points;
  return stage;
}

// Whether `start` has the size of options' decision vector.
bool Fits(const WarmStart* start, const WalkingStepOptions& options) {
  return start != nullptr && static_cast<int>(start->x.size()) ==
                                 WalkingStepProblem::NumVariables(options);
}

// The warm start for `problem`, whose size it fits: its multipliers only
// where they fit too. A problem of the same size may have other rows
// (task.joint_limits), and multipliers of another count are refused.
WarmStart Fitted(const WarmStart& start, WalkingStepProblem& problem) {
  const Nlp& nlp = problem.nlp();
  const auto fits = [](const std::vector<double>& v, int size) {
    return v.empty() || v.size() == static_cast<size_t>(size);
  };
  if (fits(start.constraint_multipliers, nlp.num_constraints()) &&
      fits(start.bound_multipliers, nlp.num_variables())) {
    return start;
  }
  return WarmStart{start.x, {}, {}};
}

WarmStart StartFrom(const SolverSummary& summary) {
  return WarmStart{summary.x, summary.constraint_multipliers,
                   summary.bound_multipliers};
}

// Anitescu's elastic mode: while the last stage ends at a KKT point of the
// relaxed problem whose slack did not vanish, that point is solved again with
// pi raised tenfold, until it reaches contact.max_complementarity_penalty.
// Each raise's solves are appended to result->stages; the last one is the
// answer.
void RaisePenalty(const WalkingStepOptions& options, double a, double b,
                  int stage, int stages, WalkingStepResult* result) {
  const double max_penalty = options.contact.max_complementarity_penalty;
  WalkingStepOptions raised = options;
  double& penalty = raised.contact.complementarity_penalty;
  while (SlackRemains(options, *result) && penalty < max_penalty) {
    penalty = std::min(10.0 * penalty, max_penalty);
    WalkingStepProblem problem(raised, a, b);
    SolveStage(&problem, raised, true, StartFrom(result->stages.back().summary),
               NewStage(options, a, b), result);
    Conclude(&problem, options.contact.complementarity_penalty, stage, stages,
             result);
  }
  if (SlackRemains(options, *result)) {
    Fail(TerminationType::kLocallyInfeasible,
         "the elastic complementarity slack did not vanish (max violation " +
             FormatPrintf("%.2e", result->max_violation) +
             " at complementarity penalty " + FormatDouble(penalty) +
             "); raise contact.max_complementarity_penalty",
         result);
  }
}

// The continuation on options' grid, from warm_start where it fits and the
// automatic initial guess otherwise; its solves appended to result->stages
// and the last one concluded.
void Continue(const WalkingStepOptions& options, const WarmStart* warm_start,
              WalkingStepResult* result) {
  const int stages = options.continuation.stages;
  WarmStart start;
  std::unique_ptr<WalkingStepProblem> problem;
  double a = 0.0, b = 0.0;
  int stage = 0;
  while (stage < stages) {
    a = Geometric(options.continuation.contact_sharpness_start,
                  options.contact.contact_sharpness, stage, stages);
    b = Geometric(options.continuation.sliding_sharpness_start,
                  options.contact.sliding_sharpness, stage, stages);
    problem = std::make_unique<WalkingStepProblem>(options, a, b);
    if (stage == 0) {
      result->sl_lower = problem->sl_lower();
      if (Fits(warm_start, options)) {
        start = Fitted(*warm_start, *problem);
        result->warm_started = true;
      }
    }
    ++stage;
    SolveStage(problem.get(), options, stage == stages, start,
               NewStage(options, a, b), result);
    const SolverSummary& summary = result->stages.back().summary;
    if (summary.x.empty()) break;  // nothing to continue from
    start = StartFrom(summary);
  }
  Conclude(problem.get(), options.contact.complementarity_penalty, stage,
           stages, result);
  if (stage == stages) RaisePenalty(options, a, b, stage, stages, result);
}

// Grid k of grid sequencing's continuation.grid_levels, geometric from the
// coarse grid (k = 0) to the task's (k = levels - 1), sequencing off.
WalkingStepOptions OnGrid(const WalkingStepOptions& options, int k) {
  const ContinuationOptions& c = options.continuation;
  WalkingStepOptions grid = options;
  grid.continuation.coarse_num_nodes = 0;
  if (k == c.grid_levels - 1) return grid;
  grid.task.num_nodes = static_cast<int>(std::lround(
      Geometric(c.coarse_num_nodes, options.task.num_nodes, k, c.grid_levels)));
  // Both ends have no more control points than nodes; rounding must not
  // give a level between them more.
  grid.task.num_control_points =
      std::min(grid.task.num_nodes,
               static_cast<int>(std::lround(Geometric(
                   c.coarse_num_control_points, options.task.num_control_points,
                   k, c.grid_levels))));
  return grid;
}

// The levels strictly between the coarse grid and the task's, each with
// more nodes than the one before: rounding makes neighbouring levels of a
// fine sequence equal, and a grid is solved once.
std::vector<WalkingStepOptions> GridsBetween(
    const WalkingStepOptions& options) {
  std::vector<WalkingStepOptions> grids;
  int nodes = OnGrid(options, 0).task.num_nodes;
  for (int k = 1; k < options.continuation.grid_levels - 1; ++k) {
    WalkingStepOptions grid = OnGrid(options, k);
    if (grid.task.num_nodes <= nodes ||
        grid.task.num_nodes >= options.task.num_nodes) {
      continue;
    }
    nodes = grid.task.num_nodes;
    grids.push_back(std::move(grid));
  }
  return grids;
}

// Stage `stage` of grid sequencing: a last stage on `problem`'s grid from the
// final point of the solves on `source`'s grid, resampled.
void Refine(const WalkingStepProblem& source, WalkingStepProblem* problem,
            int stage, int stages, WalkingStepResult* result) {
  const WalkingStepOptions& options = problem->options();
  const double a = options.contact.contact_sharpness;
  const double b = options.contact.sliding_sharpness;
  WarmStart start;
  const std::vector<double>& source_x = result->stages.back().summary.x;
  if (!source_x.empty()) start.x = problem->Resample(source, source_x);
  SolveStage(problem, options, true, start, NewStage(options, a, b), result);
  Conclude(problem, options.contact.complementarity_penalty, stage, stages,
           result);
  RaisePenalty(options, a, b, stage, stages, result);
}

// Whether grid sequencing starts on a grid of its own: a coarse grid equal
// to the task's or with at least its nodes leaves the plain continuation.
bool HasCoarseGrid(const WalkingStepOptions& options) {
  if (options.continuation.coarse_num_nodes == 0) return false;
  const WalkingStepOptions task_grid =
      OnGrid(options, options.continuation.grid_levels - 1);
  const WalkingStepOptions coarse = OnGrid(options, 0);
  return coarse.task.num_nodes < task_grid.task.num_nodes ||
         (coarse.task.num_nodes == task_grid.task.num_nodes &&
          coarse.task.num_control_points != task_grid.task.num_control_points);
}

// Grid sequencing (continuation.coarse_num_nodes): the continuation on the
// coarse grid, then one last stage on each finer grid from the one before.
// A warm start of the task's size, or no coarse grid of its own, leaves the
// plain continuation.
void ContinueFromCoarseGrid(const WalkingStepOptions& options,
                            const WarmStart* warm_start,
                            WalkingStepResult* result) {
  const int levels = options.continuation.grid_levels;
  const double a = options.contact.contact_sharpness;
  const double b = options.contact.sliding_sharpness;
  const WalkingStepOptions task_grid = OnGrid(options, levels - 1);
  const WalkingStepOptions coarse = OnGrid(options, 0);
  if (Fits(warm_start, task_grid) || !HasCoarseGrid(options)) {
    Continue(task_grid, warm_start, result);
    return;
  }
  Continue(coarse, warm_start, result);
  auto source = std::make_unique<WalkingStepProblem>(coarse, a, b);
  const std::vector<WalkingStepOptions> between = GridsBetween(options);
  const int stages =
      options.continuation.stages + static_cast<int>(between.size()) + 1;
  int stage = options.continuation.stages;
  for (const WalkingStepOptions& grid : between) {
    auto finer = std::make_unique<WalkingStepProblem>(grid, a, b);
    Refine(*source, finer.get(), ++stage, stages, result);
    source = std::move(finer);
  }
  WalkingStepProblem problem(task_grid, a, b);
  Refine(*source, &problem, stages, stages, result);
}

}  // namespace

bool WarmStartFits(const WalkingStepOptions& from,
                   const WalkingStepOptions& to) {
  // Sizes of invalid options mean nothing (a negative node count, say).
  if (!from.IsValid(nullptr) || !to.IsValid(nullptr)) return false;
  // The decision vector is laid out joint by joint: a model with other
  // links reads another model's solution as nonsense, even of its size.
  const std::vector<Link>& a = from.model.links();
  const std::vector<Link>& b = to.model.links();
  const bool same_joints =
      std::equal(a.begin(), a.end(), b.begin(), b.end(),
                 [](const Link& x, const Link& y) { return x.name == y.name; });
  const int n = WalkingStepProblem::NumVariables(from);
  return same_joints &&
         (n == WalkingStepProblem::NumVariables(to) ||
          (HasCoarseGrid(to) &&
           n == WalkingStepProblem::NumVariables(OnGrid(to, 0))));
}

bool SolveWalkingStep(const WalkingStepOptions& options,
                      const WarmStart* warm_start, WalkingStepResult* result) {
  if (result == nullptr) return false;
  const auto begin = std::chrono::steady_clock::now();
  *result = WalkingStepResult();
  std::string error;
  if (!options.IsValid(&error)) {
    Fail(TerminationType::kInvalidInput, error, result);
    return false;
  }
  result->total_mass = options.model.total_mass();
  try {
    if (options.continuation.coarse_num_nodes > 0) {
      ContinueFromCoarseGrid(options, warm_start, result);
    } else {
      Continue(options, warm_start, result);
    }
  } catch (const std::invalid_argument& e) {
    Fail(TerminationType::kInvalidInput, e.what(), result);
  }
  result->solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin)
          .count();
  return result->converged();
}

}  // namespace walkopt
