// walkopt (internal): the l1 merit function phi(x) = f(x) + rho v(x), with
// v the l1 norm of the constraint violation (scaled units), its predicted
// reduction along a QP step, and the penalty update that keeps that
// prediction positive (Nocedal & Wright 2006, eqs. 18.36 and 18.29).
#ifndef WALKOPT_SQP_MERIT_H_
#define WALKOPT_SQP_MERIT_H_

namespace walkopt {

struct MeritModel {
  double gradient_step = 0.0;         // g'd
  double curvature = 0.0;             // d'Hd
  double violation = 0.0;             // v(x)
  double linearized_violation = 0.0;  // v_lin(d) = |c + J d|_1 (distance)
};

inline double Merit(double f, double violation, double penalty) {
  return f + penalty * violation;
}

// pred = -(g'd + sigma/2 d'Hd) + rho (v - v_lin), sigma = [d'Hd > 0].
double PredictedReduction(const MeritModel& model, double penalty);

// The smallest penalty, no larger than max_penalty, for which pred >=
// 0.1 rho (v - v_lin); unchanged when `penalty` already satisfies it.
double UpdatePenalty(const MeritModel& model, double penalty,
                     double max_penalty);

}  // namespace walkopt

#endif  // WALKOPT_SQP_MERIT_H_
