// walkopt: what a solve of an Nlp reports, whichever backend ran it.
//
// Both SqpSolver (walkopt's own) and IpoptSolver fill the same Summary, so
// studies, reports and benchmarks compare backends field by field:
//
//   walkopt::SqpSolver solver(options);
//   walkopt::SolverSummary summary;
//   solver.Solve(&nlp, walkopt::WarmStart{}, &summary);  // nlp's start
//   std::cout << summary.FullReport();
//   if (summary.termination_type != walkopt::TerminationType::kConverged) ...
#ifndef WALKOPT_SOLVER_SUMMARY_H_
#define WALKOPT_SOLVER_SUMMARY_H_

#include <string>
#include <vector>

namespace walkopt {

// Why a solve stopped. Converged and acceptable are successes; everything
// else is a reported failure with its reason in SolverSummary::message.
enum class TerminationType {
  kConverged,          // KKT conditions hold to the requested tolerance
  kAcceptable,         // held to the looser "acceptable" tolerance
  kLocallyInfeasible,  // a stationary point of the constraint violation
  kIterationLimit,
  kTimeLimit,
  kEvaluationError,   // f, c or derivatives not finite where they must be
  kNumericalFailure,  // linear algebra or line search broke down
  kInvalidInput,      // inconsistent bounds, bad options, bad sizes
  kDiverging,         // iterates or objective unbounded
};

// Lower-case names ("converged", "locally_infeasible", ...), used in every
// output file and config.
const char* TerminationTypeToString(TerminationType type);
// Returns false, leaving *type alone, when the name is unknown.
bool StringToTerminationType(const std::string& name, TerminationType* type);
// True for kConverged and kAcceptable.
bool IsSuccess(TerminationType type);

// One line of the per-iteration log.
struct IterationSummary {
  int iteration = 0;
  double objective = 0.0;
  double primal_infeasibility = 0.0;  // max constraint violation (unscaled)
  double dual_infeasibility = 0.0;    // scaled stationarity error
  double complementarity = 0.0;
  double step_norm = 0.0;       // max-norm of the primal step
  double step_length = 0.0;     // line-search step accepted (alpha)
  double regularization = 0.0;  // Hessian shift of the inertia fix
  double penalty = 0.0;         // merit-function penalty parameter
  int line_search_trials = 0;
  // KKT factorizations of the step that led here: its QP's and its line
  // search's (second-order corrections); -1 when the backend does not
  // report them (IPOPT). Over a solve that ends at a recorded iterate they
  // add up to SolverSummary::num_factorizations.
  int factorizations = 0;
  std::string note;  // e.g. "soc", "elastic", "restore"
};

struct SolverSummary {
  std::string backend;  // "sqp" or "ipopt"

  TerminationType termination_type = TerminationType::kInvalidInput;
  std::string message;

  // At the returned point. When the starting point itself could not be
  // evaluated (kEvaluationError before the first iteration), x is the
  // starting point within its bounds, the multipliers are zero, the
  // objective and the stationarity and complementarity are NaN and the
  // violation is +inf; so with IPOPT's returned point when walkopt cannot
  // evaluate it (kEvaluationError, whatever IPOPT reported).
  double objective = 0.0;
  double max_constraint_violation = 0.0;  // unscaled, bounds included
  double stationarity = 0.0;              // scaled dual infeasibility
  double complementarity = 0.0;           // scaled
  double unscaled_stationarity = 0.0;
  double unscaled_complementarity = 0.0;

  std::vector<double> x;                       // primal solution
  std::vector<double> constraint_multipliers;  // y, one per constraint
  std::vector<double> bound_multipliers;       // z = z_lower - z_upper, per x

  int num_iterations = 0;
  int num_objective_evaluations = 0;
  int num_gradient_evaluations = 0;
  int num_constraint_evaluations = 0;
  int num_jacobian_evaluations = 0;
  int num_hessian_evaluations = 0;  // Gauss-Newton: builds of J_r' J_r + ...
  // KKT factorizations. -1 means "not reported by the backend": IPOPT 3.11
  // does not count its factorizations (inertia-correction retries
  // included), so IpoptSolver sets -1, and the reports print "n/a". Check
  // for a negative value before summing or comparing counts across
  // backends.
  int num_factorizations = 0;

  // Wall time, split by phase; total = evaluation + linear_solver + other.
  double evaluation_seconds = 0.0;
  double linear_solver_seconds = 0.0;  // KKT factorization and solves
  double other_seconds = 0.0;
  double total_seconds = 0.0;

  std::vector<IterationSummary> iterations;

  // One line: status, objective, violation, iterations, factorizations
  // ("factorizations n/a" when not reported), time; for kInvalidInput,
  // where nothing was evaluated, the status and the message.
  std::string BriefReport() const;
  // Several lines: every field above but the vectors, IPOPT-like; counts
  // that were not reported (negative) print as "n/a".
  std::string FullReport() const;
};

}  // namespace walkopt

#endif  // WALKOPT_SOLVER_SUMMARY_H_
