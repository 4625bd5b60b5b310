// walkopt: checks the exact derivatives of any Nlp (a hand-written one, or an
// AutoDiffNlp of one's own functors) against finite differences of its
// values, row by row.
//
//   walkopt::GradientCheckReport report;
//   for (const std::vector<double>& x : points)
//     if (!walkopt::CheckNlpDerivatives(&nlp, x.data(), nullptr, {}, &report))
//       std::cerr << report.message << "\n";
//   for (const auto& f : report.families)
//     std::cout << f.family << " " << f.max_relative_error << " at "
//               << f.worst_entry << "\n";
//
// Each call adds one point to the report: the constraint Jacobian row by row
// under the rows' constraint_family, the objective gradient as "objective",
// the residual Jacobian of a least-squares objective (has_residuals()) as
// "residuals" and its objective against 1/2 |r|^2 as "residual_objective"
// (relative to the larger of the two), and the Hessian of the Lagrangian f +
// y'c (has_hessian()) as "lagrangian_hessian", at the multipliers y given (all
// ones for nullptr). Each family keeps its worst error over the points.
//
// The reference is Richardson's extrapolation of central differences at
// steps h and h / 2, accurate to O(h^4) (the Hessian's is taken from the
// exact gradient and Jacobian, so check those first). The error of a row is
// the largest difference between the exact derivative and the reference,
// relative to the row's largest reference entry (at least 1). Expect below
// 1e-8 with the default step for smooth functions of variables of order 1;
// a function whose length scale is much below max(1, |x_j|) needs a smaller
// relative_step. A wrong entry shows as an error of its own size, a
// non-finite one (NaN or Inf on either side) as an infinite error.
//
// The check evaluates the NLP 4 n times for the first derivatives and as
// many times again for the Hessian, and holds dense n x m matrices: it is
// meant for problems of up to a few thousand variables.
#ifndef WALKOPT_NLP_DERIVATIVE_CHECK_H_
#define WALKOPT_NLP_DERIVATIVE_CHECK_H_

#include <string>
#include <vector>

#include "walkopt/nlp.h"

namespace walkopt {

struct DerivativeCheckOptions {
  // h_j = relative_step * max(1, |x_j|); in (0, 0.1].
  double relative_step = 1e-6;

  bool IsValid(std::string* error) const;
};

struct GradientFamilyError {
  std::string family;  // a constraint family, "objective", "residuals", ...
  double max_relative_error = 0.0;
  int worst_point = 0;  // the point's number: 0 for the first checked
  // "row 107, control_point[4]" (Jacobian), "entry (control_point[30],
  // control_point[3])" (Hessian): the row or entry and the variables' names.
  std::string worst_entry;
};

struct GradientCheckReport {
  int num_points = 0;   // points checked so far
  std::string message;  // why the last check could not run
  std::vector<GradientFamilyError> families;
};

// Adds the point x (num_variables() entries), with the constraint multipliers
// `multipliers` (num_constraints() entries, or nullptr for all ones) of the
// Hessian's Lagrangian, to *report as its point report->num_points. False,
// with report->message set and the report's errors as before, when the
// options are invalid, x or the multipliers are not finite, or the NLP
// cannot be evaluated near x; false without a report or an NLP.
bool CheckNlpDerivatives(Nlp* nlp, const double* x, const double* multipliers,
                         const DerivativeCheckOptions& options,
                         GradientCheckReport* report);

}  // namespace walkopt

#endif  // WALKOPT_NLP_DERIVATIVE_CHECK_H_
