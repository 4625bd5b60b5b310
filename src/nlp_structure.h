// walkopt (internal): an Nlp's sizes, bounds and sparsity patterns, read
// and checked once in the same way for every backend, so that what one
// backend refuses as kInvalidInput no other one hands to its solver.
#ifndef WALKOPT_NLP_STRUCTURE_H_
#define WALKOPT_NLP_STRUCTURE_H_

#include <string>
#include <vector>

#include "walkopt/nlp.h"
#include "walkopt/nlp_solver.h"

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

// Checks a solve's start against the NLP: false with *error when a warm
// start's vector does not match the NLP's size, or an entry of the starting
// point (start.x, or the NLP's own when start.x is empty) or of the
// multipliers is not finite.
bool CheckStart(const Nlp& nlp, const WarmStart& start, std::string* error);

}  // namespace walkopt

#endif  // WALKOPT_NLP_STRUCTURE_H_
