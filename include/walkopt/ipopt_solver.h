// walkopt: IPOPT on a walkopt::Nlp, reporting the same SolverSummary as
// SqpSolver, so that any study can be rerun on IPOPT and compared field by
// field.
//
//   walkopt::IpoptSolver::Options options;
//   options.hessian = walkopt::HessianApproximation::kQuasiNewton;
//   walkopt::IpoptSolver solver(options);
//   walkopt::SolverSummary summary;
//   solver.Solve(&nlp, walkopt::WarmStart(), &summary);
//   std::cout << summary.FullReport();
//
// Most code does not use this class directly: SolveNlp (nlp_solver.h) with
// `backend = SolverBackend::kIpopt` maps the common options onto these and
// also works, with a clear kInvalidInput status, when walkopt was built
// without IPOPT. This header is always installed, but IpoptSolver is only
// defined in the library when IsBackendAvailable(SolverBackend::kIpopt)
// holds; calling it otherwise is a link error.
//
// What maps onto what:
// - tolerance -> IPOPT `tol` (its scaled overall KKT error);
//   constraint_tolerance -> `constr_viol_tol` (unscaled, absolute);
//   acceptable_tolerance -> `acceptable_tol` and `acceptable_constr_viol_tol`.
//   IPOPT's own unscaled `dual_inf_tol` and `compl_inf_tol` stay at their
//   defaults unless set below.
// - max_seconds is wall time, checked after every iteration (IPOPT 3.11 only
//   knows CPU time, which is also set to the same limit). +inf is no limit:
//   IPOPT's CPU-time limit is then 1e20 s, not inf.
// - hessian kExact uses the NLP's Hessian; an NLP without one (or
//   kQuasiNewton) runs IPOPT's limited-memory BFGS. kGaussNewton gives IPOPT
//   the same Gauss-Newton matrix as SqpSolver (sigma J_r' J_r plus the
//   constraints' part of the NLP's Hessian) as its "exact" Hessian, so both
//   backends compare on identical derivatives; an NLP without residuals is
//   kInvalidInput, as in SqpSolver.
// - IPOPT never reads an options file: `option_file_name` is set to "", so a
//   stray ./ipopt.opt cannot change a run.
//
// Pitfalls:
// - IPOPT solves run one at a time. IPOPT 3.11 with the sequential MUMPS 5.5
//   of Debian keeps global state, and two solves at once in one process
//   crash, so Solve holds a process-wide lock for the whole IPOPT solve:
//   calling it from several threads is safe and gives the same results as
//   serial calls, but no speed-up (run separate processes for that). The
//   summary's times and max_seconds count from the moment the lock is held,
//   not including the wait.
// - IPOPT does not report how many KKT factorizations it made:
//   SolverSummary::num_factorizations and IterationSummary::factorizations
//   are -1 ("n/a" in the reports). IterationSummary::primal_infeasibility
//   and dual_infeasibility are IPOPT's own inf_pr and inf_du; step_length is
//   alpha_pr; note is "restore" in IPOPT's restoration phase.
// - Evaluation counts are calls into the Nlp, which may exceed IPOPT's own
//   counts by one or two (it asks again for values it has cached).
// - IPOPT relaxes bounds internally by `bound_relax_factor` (1e-8 relative)
//   and projects the final point back onto the variable bounds only: an
//   inequality constraint with bound 25 may end violated by 2.5e-7, above
//   constraint_tolerance. The summary's objective and
//   max_constraint_violation are evaluated by walkopt at the returned,
//   unscaled point (one more evaluation of each, counted), so they show
//   this; IPOPT's own values are those of its last iterate.
// - Exceptions thrown by the NLP's callbacks are caught and reported as
//   kEvaluationError, memory that runs out as kNumericalFailure ("out of
//   memory"); Solve itself never throws.
#ifndef WALKOPT_IPOPT_SOLVER_H_
#define WALKOPT_IPOPT_SOLVER_H_

#include <iosfwd>
#include <string>

#include "walkopt/nlp.h"
#include "walkopt/nlp_solver.h"
#include "walkopt/solver_summary.h"

namespace walkopt {

class IpoptSolver {
 public:
  // The shared fields (tolerances, limits, Hessian, log) are those of
  // CommonSolverOptions (nlp_solver.h).
  struct Options : CommonSolverOptions {
    // IPOPT-specific options.
    // IPOPT's print_level (0..12) for the log; 5 is IPOPT's usual table.
    int print_level = 5;
    // IPOPT's linear_solver; MUMPS is the one Debian's IPOPT ships.
    std::string linear_solver = "mumps";
    // History length of the limited-memory BFGS approximation.
    int limited_memory_max_history = 6;
    // Unscaled stationarity and complementarity tolerances of IPOPT's
    // convergence test (IPOPT defaults); `tolerance` governs the scaled one.
    double dual_inf_tol = 1.0;
    double compl_inf_tol = 1e-4;
    // IPOPT relaxes every bound by this factor times max(1, |bound|) (its
    // default); 0 keeps them exact, which can slow degenerate problems.
    double bound_relax_factor = 1e-8;

    bool IsValid(std::string* error) const;
  };

  // Two constructors rather than a default argument: a nested struct with
  // member initializers cannot be default-constructed inside its own class.
  IpoptSolver();
  explicit IpoptSolver(Options options);

  // Solves `nlp` from `start` (empty vectors: the NLP's starting point, zero
  // multipliers; given multipliers switch on IPOPT's warm start, which
  // keeps the point and the multipliers within 1e-9 of their bounds and
  // starts the barrier at mu = 1e-6, so that a solution stays one). Returns
  // IsSuccess(summary->termination_type); never throws.
  bool Solve(Nlp* nlp, const WarmStart& start, SolverSummary* summary) const;

 private:
  Options options_;
};

}  // namespace walkopt

#endif  // WALKOPT_IPOPT_SOLVER_H_
