// walkopt (internal): an Nlp's sizes, bounds and sparsity patterns, read
// and checked once in the same way for every backend, so that what one
// backend refuses as kInvalidInput no other one hands to its solver.
#ifndef WALKOPT_NLP_STRUCTURE_H_
#define WALKOPT_NLP_STRUCTURE_H_

#include <string>
#include <vector>

#include "walkopt/nlp.h"
#include "walkopt/nlp_solver.h"
#include "walkopt/solver_summary.h"

namespace walkopt {

struct NlpStructure {
  int n = 0, m = 0;
  std::vector<double> x_lower, x_upper, c_lower, c_upper;
  std::vector<int> jacobian_rows, jacobian_cols;
  std::vector<int> hessian_rows, hessian_cols;  // empty without a Hessian
};

// Reads nlp's structure into *structure. False with *error when a count
// is negative or there are no variables, a bound is NaN, the bounds cross
// or a lower bound is +inf (an upper one -inf), or a triplet lies outside
// its matrix (a Hessian triplet also above the diagonal).
bool ReadNlpStructure(const Nlp& nlp, NlpStructure* structure,
                      std::string* error);

// The point a solve starts from: start.x, or the NLP's own when start.x is
// empty, moved into nlp's variable bounds [x_lower, x_upper]. False with
// *error when a warm start's vector does not match the NLP's sizes (n =
// x_lower.size() variables, m constraints), or an entry of the point or of
// the multipliers is not finite.
bool ReadStart(const Nlp& nlp, const std::vector<double>& x_lower,
               const std::vector<double>& x_upper, int m,
               const WarmStart& start, std::vector<double>* x,
               std::string* error);

// Moves the entries of x that lie on a finite bound of [x_lower, x_upper]
// inside it, by IPOPT's bound_push rule: min(1e-2 max(1, |bound|), 1e-2
// (upper - lower)), fixed variables excepted. False when none is on a
// bound.
bool PushOffBounds(const std::vector<double>& x_lower,
                   const std::vector<double>& x_upper, std::vector<double>* x);

// The summary of a solve whose point x could not be evaluated (the start,
// or IPOPT's returned point): x, zero multipliers for m constraints, the
// objective, stationarity and complementarity NaN, the violation +inf.
void ReportUnevaluated(const std::vector<double>& x, int m,
                       SolverSummary* summary);

}  // namespace walkopt

#endif  // WALKOPT_NLP_STRUCTURE_H_
