// walkopt: the SQP solver for sparse NLPs (docs/solver.md).
//
//   walkopt::SqpSolver::Options options;
//   options.verbose = true;                  // IPOPT-style iteration log
//   walkopt::SqpSolver solver(options);
//   walkopt::SolverSummary summary;
//   solver.Solve(&nlp, walkopt::WarmStart(), &summary);
//   std::cout << summary.FullReport();
//
// Each major iteration solves one convex QP subproblem on a regularized,
// quasi-definite KKT system factorized by sparse LDL' (CHOLMOD), globalized
// by a backtracking line search with a second-order correction that accepts
// steps by a filter (Options::filter_line_search, the default) or by an l1
// merit function.
// The QP is elastic (l1 penalty on the linearized constraints), so it is
// always feasible: rank-deficient or inconsistent linearizations do not stop
// the solver, and a stationary point of the infeasibility is reported as
// kLocallyInfeasible.
//
// Pitfalls:
// - Options are in the scaled problem's units except the tolerances on
//   constraint violation, which are unscaled (as IPOPT's constr_viol_tol).
// - The quasi-Newton Hessian is a dense damped BFGS matrix only up to
//   dense_bfgs_max_variables; above that it is a diagonal damped BFGS, much
//   weaker: provide exact second derivatives for large problems.
// - hessian kGaussNewton needs an NLP with a least-squares objective
//   declared through its residuals (Nlp::has_residuals()); otherwise Solve
//   reports kInvalidInput. It converges fast where the residuals vanish at
//   the solution, only linearly where they are large and curved there.
// - The solver is deterministic: the same NLP, options and start give
//   bitwise the same iterates. It is not thread-safe on one Nlp object;
//   solves of different Nlp objects may run in parallel threads.
#ifndef WALKOPT_SQP_SOLVER_H_
#define WALKOPT_SQP_SOLVER_H_

#include <iosfwd>
#include <string>

#include "walkopt/nlp.h"
#include "walkopt/nlp_solver.h"
#include "walkopt/solver_summary.h"

namespace walkopt {

class SqpSolver {
 public:
  // The shared fields (tolerances, limits, Hessian, log) are those of
  // CommonSolverOptions (nlp_solver.h).
  struct Options : CommonSolverOptions {
    // --- Termination -----------------------------------------------------
    // "Acceptable" needs acceptable_tolerance (stationarity, complementarity)
    // and acceptable_constraint_tolerance (violation) to hold for this many
    // consecutive iterations, or at a point where the line search fails.
    int acceptable_iterations = 15;
    // Never tighter than constraint_tolerance: below it, it acts as that
    // (as IPOPT's acceptable_constr_viol_tol), so that a looser
    // constraint_tolerance alone is valid.
    double acceptable_constraint_tolerance = 1e-6;
    // ... and the objective to change by at most this, relative to
    // max(1, |f|), from one iterate to the next (IPOPT's
    // acceptable_obj_change_tol): iterates that still creep along a
    // degenerate constraint (a cusp without constraint qualification) are
    // not a solution yet, however small their scaled KKT error.
    double acceptable_objective_change = 1e-7;
    // kDiverging when max|x| exceeds diverging_threshold (IPOPT's
    // diverging_iterates_tol), or when the objective goes below
    // -unbounded_objective at a point feasible to the acceptable
    // constraint tolerance (SNOPT's "unbounded objective value").
    double diverging_threshold = 1e20;
    double unbounded_objective = 1e15;

    // --- Scaling (as IPOPT's gradient-based default) -----------------------
    // Objective and each constraint are scaled at the starting point so
    // that their gradients have max-norm at most scaling_max_gradient.
    bool scaling = true;
    double scaling_max_gradient = 100.0;

    // --- QP subproblem (primal-dual interior point, Mehrotra) -------------
    int qp_max_iterations = 200;
    double qp_tolerance = 1e-11;  // relative KKT residual of the QP
    // ... except its linearized constraints, relative to max(1, |c|). The
    // interior point regularizes the constraint block by delta_c about the
    // SQP's multipliers y0, so they hold to this plus delta_c |y - y0|
    // (docs/solver.md, section 2).
    double qp_primal_tolerance = 1e-10;
    // Far from a solution the QPs are solved inexactly, as in an inexact
    // Newton method: their stationarity and complementarity to
    // min(qp_max_tolerance, qp_tolerance_forcing E), where E is the scaled
    // KKT error (stationarity, complementarity) of the current iterate, and
    // never tighter than qp_tolerance. The interior point's last iterations,
    // which only sharpen a step that the next iteration replaces, are
    // saved (docs/solver.md, section 2). Off (0) by default: 1e-6 saves
    // factorizations with the continuation, costs some on Table 1 on one
    // NLP, and converged on two node-sweep solves fewer (measured in
    // docs/performance.md, "The QP: inexact far from a solution").
    double qp_tolerance_forcing = 0.0;
    double qp_max_tolerance = 1e-7;
    // Solve an equality-constrained QP on the previous active set first and
    // keep it when it is optimal for the full QP (one factorization).
    bool qp_active_set_shortcut = true;
    // Where that solution is not optimal, change the active set there and
    // solve again, up to this many times (one factorization each, unless the
    // inertia needs correcting); then the interior point takes over.
    // 0: no repairs.
    int qp_shortcut_repairs = 12;
    // Give up the repairs sooner when this many in a row change no fewer
    // bounds and rows than the fewest before (they cycle); 0: never. 4
    // took 15 % fewer factorizations over the walking step's converging
    // studies (docs/performance.md, "The QP: the shortcut gives up
    // cycling repairs").
    int qp_shortcut_stall_repairs = 4;
    // When the repairs stall, solve the rows they changed (at most 400) as
    // one block this many times in a row before giving up: one
    // factorization, the Schur complement of the block's rows and a dense
    // QP of their multipliers each. 0: off. Only on problems of at least
    // qp_shortcut_block_min_variables variables: on the walking step's
    // grids of 100 to 2000 nodes (400 to 8000 variables) they cut the
    // factorizations by a quarter, at the same optima; on 19 nodes they
    // change which optimum a solve reaches (docs/performance.md, "Block
    // solves on the fine grids").
    int qp_shortcut_block_solves = 4;
    int qp_shortcut_block_min_variables = 300;

    // --- Globalization -----------------------------------------------------
    // Accept steps by a filter (Waechter & Biegler 2006) rather than by the
    // l1 merit function: the merit function's penalty must exceed every
    // multiplier and then rejects steps that trade a little violation for a
    // large decrease of the objective, which on curved degenerate
    // constraints (complementarity) makes the iterates crawl.
    bool filter_line_search = true;
    // The elastic l1 penalty rho (the QP's relaxation of inconsistent
    // linearizations, and the merit function when the filter is off).
    double initial_penalty = 10.0;  // rho, scaled units
    double max_penalty = 1e8;       // beyond it: locally infeasible
    // A solve that ends locally infeasible, having started below
    // max_penalty, starts once more from the same starting point at
    // max_penalty, within the same iteration and time limits; the summary
    // has its outcome and point, and both attempts' work. From a penalty far
    // below the NLP's multipliers the first QPs, nearly LPs, can steer into a
    // stationary point of f + rho v that the penalty's later growth cannot
    // leave (HS106, docs/solver.md, section 5); from the maximal penalty the
    // steps put feasibility first. Solves that end otherwise are not affected.
    bool restart_when_infeasible = true;
    double armijo = 1e-4;  // sufficient decrease of the merit
    double min_step_length = 1e-12;
    // The first trial step moves x by at most this times (1 + max|x|) in
    // the max-norm (SNOPT's "major step limit"): guards against the huge
    // steps of a nearly singular model far from a solution.
    double max_relative_step = 2.0;
    bool second_order_correction = true;

    // --- Regularization of the KKT matrix (IPOPT's scheme) ----------------
    double first_hessian_regularization = 1e-4;
    double min_hessian_regularization = 1e-20;
    double max_hessian_regularization = 1e20;
    // After the correction finds a delta_w that works, it is lowered by
    // quarters up to this many times while the inertia stays right, each
    // try one more factorization (0: IPOPT's rule alone). Growing eightfold
    // from a third of the last value overshoots what the matrix needs, and
    // the overshoot is carried to every later system: on the walking step
    // the SQP then crawls with heavily damped steps (docs/performance.md,
    // "The inertia correction searches down"). >= 0.
    int hessian_regularization_decreases = 8;
    // delta_c on the constraint block; its effect vanishes at convergence
    // because the KKT systems are solved for the multiplier step.
    double constraint_regularization = 1e-8;

    // --- Quasi-Newton ------------------------------------------------------
    int dense_bfgs_max_variables = 500;

    bool IsValid(std::string* error) const;
  };

  SqpSolver();
  explicit SqpSolver(Options options);

  // Returns IsSuccess(summary->termination_type); never throws for a failed
  // optimization. An exception from the NLP's evaluations ends the solve as
  // kEvaluationError with its message, at the point reached; memory that
  // runs out (a problem too large for the machine) as kNumericalFailure,
  // "out of memory". A null summary returns false and solves nothing.
  bool Solve(Nlp* nlp, const WarmStart& start, SolverSummary* summary) const;

 private:
  Options options_;
};

}  // namespace walkopt

#endif  // WALKOPT_SQP_SOLVER_H_
