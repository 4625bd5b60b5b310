// walkopt (internal): the optimality measures of an SQP iterate, as IPOPT
// defines them: stationarity of the Lagrangian scaled by
// s_d = max(s_max, mean |multiplier|) / s_max, complementarity scaled by
// s_c = max(s_max, mean |z|) / s_max, s_max = 100; constraint violation
// unscaled (max norm) for the convergence test, scaled (l1) for the merit.
#ifndef WALKOPT_SQP_CONVERGENCE_H_
#define WALKOPT_SQP_CONVERGENCE_H_

#include <vector>

#include "sqp_problem.h"

namespace walkopt {

struct KktErrors {
  double max_violation = 0.0;          // unscaled, constraints and bounds
  double stationarity = 0.0;           // scaled, divided by s_d
  double complementarity = 0.0;        // scaled, divided by s_c
  double unscaled_stationarity = 0.0;  // ||grad L||_inf, unscaled
  double unscaled_complementarity = 0.0;
};

// sum_i dist(c_i, [c_l_i, c_u_i]) in the scaled units of c.
double L1Violation(const std::vector<double>& c,
                   const std::vector<double>& c_lower,
                   const std::vector<double>& c_upper);

KktErrors ComputeKktErrors(const SqpProblem& problem, const SqpPoint& point,
                           const std::vector<double>& y,
                           const std::vector<double>& z);

}  // namespace walkopt

#endif  // WALKOPT_SQP_CONVERGENCE_H_
