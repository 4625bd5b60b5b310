// walkopt: one entry point for every NLP backend.
//
// A study picks its backend with the config key `solver.backend: sqp | ipopt`;
// code does the same with NlpSolverOptions:
//
//   walkopt::NlpSolverOptions options;        // backend sqp by default
//   options.backend = walkopt::SolverBackend::kIpopt;
//   walkopt::SolverSummary summary;
//   walkopt::SolveNlp(&nlp, options, walkopt::WarmStart{}, &summary);
//
// The common options below are mapped onto each backend's own Options
// (SqpSolver::Options, IpoptSolver::Options) with equivalent meaning, so that
// a comparison runs both on the same footing.
#ifndef WALKOPT_NLP_SOLVER_H_
#define WALKOPT_NLP_SOLVER_H_

#include <iosfwd>
#include <string>
#include <vector>

#include "walkopt/nlp.h"
#include "walkopt/solver_summary.h"

namespace walkopt {

enum class SolverBackend { kSqp, kIpopt };
const char* SolverBackendToString(SolverBackend backend);  // "sqp", "ipopt"
bool StringToSolverBackend(const std::string& name, SolverBackend* backend);
// False when walkopt was built without the backend (IPOPT is optional).
bool IsBackendAvailable(SolverBackend backend);

enum class HessianApproximation {
  kExact,  // the NLP's Hessian of the Lagrangian (default when it has one)
  kQuasiNewton,  // damped BFGS (SQP) / limited-memory BFGS (IPOPT)
  // sigma J_r' J_r for a least-squares objective f = 1/2 ||r||^2 (the NLP
  // must declare its residuals, Nlp::has_residuals()), plus the constraints'
  // part of the NLP's Hessian when it has one. Both backends use the same
  // matrix. Best when the residuals are small at the solution; an NLP
  // without residuals is kInvalidInput.
  kGaussNewton,
};
const char* HessianApproximationToString(
    HessianApproximation h);  // "exact", "quasi_newton", "gauss_newton"
bool StringToHessianApproximation(const std::string& name,
                                  HessianApproximation* h);

// The options every backend has, with the same meaning in each (the backend
// Options structs derive from it, so that a comparison runs both backends on
// the same footing).
struct CommonSolverOptions {
  HessianApproximation hessian = HessianApproximation::kExact;
  // Convergence: scaled KKT error and unscaled constraint violation.
  double tolerance = 1e-8;
  double constraint_tolerance = 1e-8;
  // "acceptable" termination: looser tolerances held for a few iterations.
  double acceptable_tolerance = 1e-6;
  int max_iterations = 3000;
  // Wall-time limit, s: > 0, or +inf for no limit.
  double max_seconds = 3600.0;
  // The per-iteration log goes to `log` when it is set (a case's
  // solver.log), and also to stdout when `verbose`. Off by default.
  bool verbose = false;
  std::ostream* log = nullptr;  // not owned
};

// The options SolveNlp passes on. A backend's other options are set on its
// own Options (SqpSolver::Options, IpoptSolver::Options), which derive from
// CommonSolverOptions: `SqpSolver::Options o;
// static_cast<CommonSolverOptions&>(o) = common;` takes these over, then
// `SqpSolver(o).Solve(...)`.
struct NlpSolverOptions : CommonSolverOptions {
  SolverBackend backend = SolverBackend::kSqp;
  // SQP backend only (IPOPT ignores it): its inexact QPs far from a
  // solution, SqpSolver::Options::qp_tolerance_forcing. 0: off.
  double qp_tolerance_forcing = 0.0;
  // SQP backend only: SqpSolver::Options::qp_shortcut_stall_repairs.
  int qp_shortcut_stall_repairs = 4;
  // SQP backend only: SqpSolver::Options::qp_shortcut_block_solves and
  // qp_shortcut_block_min_variables.
  int qp_shortcut_block_solves = 4;
  int qp_shortcut_block_min_variables = 300;
  // SQP backend only: SqpSolver::Options::hessian_regularization_decreases.
  int hessian_regularization_decreases = 8;
  // SQP backend only: SqpSolver::Options::restart_when_infeasible.
  bool restart_when_infeasible = true;
  // IPOPT backend only: IpoptSolver::Options::bound_relax_factor (IPOPT's
  // default). 0 keeps the bounds exact, as the SQP does: the two backends'
  // optima then agree more closely (docs/performance.md, "The same
  // optimum"). >= 0.
  double ipopt_bound_relax_factor = 1e-8;

  bool IsValid(std::string* error) const;
};

// Starting point and multipliers; empty vectors mean "the NLP's own starting
// point" and "zero multipliers".
struct WarmStart {
  std::vector<double> x;
  std::vector<double> constraint_multipliers;
  std::vector<double> bound_multipliers;
};

// Solves `nlp` with the chosen backend. Never throws for a failed
// optimization: the outcome and its reason are in `summary`. Returns
// IsSuccess(summary->termination_type).
bool SolveNlp(Nlp* nlp, const NlpSolverOptions& options, const WarmStart& start,
              SolverSummary* summary);

}  // namespace walkopt

#endif  // WALKOPT_NLP_SOLVER_H_
