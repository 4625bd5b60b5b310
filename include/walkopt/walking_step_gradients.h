// walkopt: checks the exact derivatives of a walking-step problem against
// central finite differences, family by family (`walkopt check-gradients`).
//
//   walkopt::GradientCheckReport report;
//   walkopt::CheckWalkingStepGradients(options, {}, &report);
//   for (const auto& f : report.families)
//     std::cout << f.family << " " << f.max_relative_error << "\n";
//
// The points are the automatic initial guess and `num_random_points`
// perturbations of it (control points +-0.05 rad, forces up to the body
// weight, sl within 10 %). At each point the constraint Jacobian and the
// objective gradient are checked row by row, each row under its family's
// name, and the Hessian of the Lagrangian f + y'c at multipliers y drawn
// from [-1, 1] as the family "lagrangian_hessian". The reference is
// Richardson's extrapolation of central differences at steps h and h / 2,
// as in CheckNlpDerivatives (nlp_derivative_check.h), which checks any NLP;
// the error of a row is the largest difference between the exact
// derivative and the reference, relative to the row's largest reference
// entry (at least 1). Expect below 1e-8 with the default step,
// also for the sharp default contact terms: the problem is built with the
// configured final smoothing (contact.contact_sharpness and
// sliding_sharpness), the stiffest the solver sees.
#ifndef WALKOPT_WALKING_STEP_GRADIENTS_H_
#define WALKOPT_WALKING_STEP_GRADIENTS_H_

#include <string>
#include <vector>

#include "walkopt/nlp_derivative_check.h"
#include "walkopt/walking_step_options.h"

namespace walkopt {

struct GradientCheckOptions {
  int num_random_points = 3;  // besides the initial guess (>= 0)
  unsigned int seed = 1;      // of the random points
  // h_j = relative_step * max(1, |x_j|); in (0, 0.1].
  double relative_step = 1e-6;
};

// False, with report->message set, when the problem cannot be built
// (invalid options) or evaluated; false without a report.
bool CheckWalkingStepGradients(const WalkingStepOptions& options,
                               const GradientCheckOptions& check,
                               GradientCheckReport* report);

}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_GRADIENTS_H_
