// walkopt (internal): the summary of a solve that an exception ended,
// shared by the backends so that each names the same causes alike.
#ifndef WALKOPT_SOLVE_EXCEPTION_H_
#define WALKOPT_SOLVE_EXCEPTION_H_

#include <string>

#include "walkopt/solver_summary.h"

namespace walkopt {

// Call from a catch block only: it rethrows the exception being handled to
// tell its kind. An allocation that failed (std::bad_alloc, or a size
// std::length_error refuses) ends the solve as kNumericalFailure, "out of
// memory"; any other exception as `other`, "<prefix>: <what()>".
void ReportSolveException(TerminationType other, const std::string& prefix,
                          SolverSummary* summary);

}  // namespace walkopt

#endif  // WALKOPT_SOLVE_EXCEPTION_H_
