// walkopt: the SQP solver for sparse NLPs (docs/solver.md).
//
//   walkopt::SqpSolver::Options options;
//   options.verbose = true;                  // IPOPT-style iteration log
//   walkopt::SqpSolver solver(options);
//   walkopt::SolverSummary summary;
//   solver.Solve(&nlp, walkopt::WarmStart(), &summary);
//   std::cout << summary.FullReport();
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
  struct Options {
    // The fields shared with NlpSolverOptions, same names and meaning.
    HessianApproximation hessian = HessianApproximation::kExact;
    double tolerance = 1e-8;
    double constraint_tolerance = 1e-8;
    double acceptable_tolerance = 1e-6;
    int max_iterations = 3000;
    double max_seconds = 3600.0;
    bool verbose = false;
    std::ostream* log = nullptr;
    // SQP-specific options follow (documented defaults).

    bool IsValid(std::string* error) const;
  };

  explicit SqpSolver(Options options = Options());

  // Returns IsSuccess(summary->termination_type); never throws for a failed
  // optimization.
  bool Solve(Nlp* nlp, const WarmStart& start, SolverSummary* summary) const;

 private:
  Options options_;
};

}  // namespace walkopt

#endif  // WALKOPT_SQP_SOLVER_H_
