#include "walkopt/walking_step_gradients.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

#include "nlp_derivative_check_rows.h"
#include "walkopt/walking_step_problem.h"

namespace walkopt {
namespace {

// A random point near the initial guess (see the header).
std::vector<double> Perturbed(const WalkingStepProblem& problem,
                              std::vector<double> x, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int j = 0; j < problem.num_joints(); ++j) {
    for (int k = 0; k < problem.options().task.num_control_points; ++k) {
      x[problem.control_point_index(j, k)] += 0.05 * unit(*rng);
    }
  }
  for (int h = 1; h < problem.num_nodes(); ++h) {
    x[problem.lambda_x_index(h)] = 0.3 * unit(*rng);
    x[problem.lambda_y_index(h)] = 0.5 + 0.5 * unit(*rng);
  }
  x[problem.sl_index()] *= 1.0 + 0.1 * unit(*rng);
  return x;
}

}  // namespace

bool CheckWalkingStepGradients(const WalkingStepOptions& options,
                               const GradientCheckOptions& check,
                               GradientCheckReport* report) {
  if (report == nullptr) return false;
  *report = GradientCheckReport();
  DerivativeCheckOptions at_point;
  at_point.relative_step = check.relative_step;
  if (!at_point.IsValid(&report->message)) return false;
  if (check.num_random_points < 0) {
    report->message = "num_random_points must be >= 0";
    return false;
  }
  try {
    WalkingStepProblem problem(options, options.contact.contact_sharpness,
                               options.contact.sliding_sharpness);
    const std::vector<double> guess = problem.InitialGuess();
    const auto family = [&problem](int i) { return problem.row_family(i); };
    std::mt19937 rng(check.seed);
    // The multipliers draw from their own sequence, so that the points do
    // not depend on the number of constraints.
    std::mt19937 multiplier_rng(check.seed + 1);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<double> y(problem.nlp().num_constraints());
    for (int point = 0; point <= check.num_random_points; ++point) {
      const std::vector<double> x =
          point == 0 ? guess : Perturbed(problem, guess, &rng);
      for (double& yi : y) yi = unit(multiplier_rng);
      if (!internal::CheckNlpDerivatives(&problem.nlp(), x.data(), y.data(),
                                         at_point, family, report)) {
        report->families.clear();
        return false;
      }
    }
  } catch (const std::invalid_argument& e) {
    report->message = e.what();
    return false;
  }
  return true;
}

}  // namespace walkopt
