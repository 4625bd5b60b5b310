#include "walkopt/walking_step.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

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
  SolveNlp(&problem->nlp(), solver, start, &stage.summary);
  for (int r = 0;
       last && r < options.continuation.restarts &&
       !IsSuccess(stage.summary.termination_type) && !stage.summary.x.empty();
       ++r) {
    result->stages.push_back(stage);
    stage.summary = SolverSummary();
    SolveNlp(&problem->nlp(), solver,
             WarmStart{result->stages.back().summary.x, {}, {}},
             &stage.summary);
  }
  result->stages.push_back(stage);
}

}  // namespace

bool SolveWalkingStep(const WalkingStepOptions& options,
                      const WarmStart* warm_start, WalkingStepResult* result) {
  const auto begin = std::chrono::steady_clock::now();
  *result = WalkingStepResult();
  std::string error;
  if (!options.IsValid(&error)) {
    Fail(TerminationType::kInvalidInput, error, result);
    return false;
  }
  result->total_mass = options.model.total_mass();
  const int stages = options.continuation.stages;
  try {
    WarmStart start;
    std::unique_ptr<WalkingStepProblem> problem;
    for (int k = 0; k < stages; ++k) {
      const double a = Geometric(options.continuation.contact_sharpness_start,
                                 options.contact.contact_sharpness, k, stages);
      const double b = Geometric(options.continuation.sliding_sharpness_start,
                                 options.contact.sliding_sharpness, k, stages);
      problem = std::make_unique<WalkingStepProblem>(options, a, b);
      if (k == 0) {
        result->sl_lower = problem->sl_lower();
        if (warm_start != nullptr && static_cast<int>(warm_start->x.size()) ==
                                         problem->nlp().num_variables()) {
          start = *warm_start;
        }
      }
      ContinuationStage stage;
      stage.contact_sharpness = a;
      stage.sliding_sharpness = b;
      SolveStage(problem.get(), options, k + 1 == stages, start, stage, result);
      const SolverSummary& summary = result->stages.back().summary;
      if (summary.x.empty()) break;  // nothing to continue from
      start.x = summary.x;
      start.constraint_multipliers = summary.constraint_multipliers;
      start.bound_multipliers = summary.bound_multipliers;
    }
    const SolverSummary& last = result->stages.back().summary;
    result->termination_type = last.termination_type;
    const int solves = static_cast<int>(result->stages.size());
    result->message =
        "stage " + std::to_string(std::min(solves, stages)) + "/" +
        std::to_string(stages) +
        (solves > stages ? " (restart " + std::to_string(solves - stages) + ")"
                         : "") +
        ": " + last.message;
    if (!last.x.empty()) EvaluateResult(problem.get(), last.x, result);
    if (result->converged() &&
        result->max_violation > options.solver.constraint_tolerance) {
      // A KKT point of the elastic problem whose slack did not vanish: a
      // stationary point of the penalty, not a solution of the step.
      Fail(TerminationType::kLocallyInfeasible,
           "the elastic complementarity slack did not vanish (max violation " +
               std::to_string(result->max_violation) +
               "); raise contact.complementarity_penalty",
           result);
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
