// walkopt (internal): the filter of the SQP's line search (Fletcher &
// Leyffer 2002; the variant of Waechter & Biegler 2006, section 2.3). A trial
// point is acceptable when no earlier iterate had both a smaller violation
// theta and a smaller objective f, each by a margin; near feasibility, where
// the step is a descent direction for f, it must decrease f (Armijo)
// instead. Unlike the l1 merit function, whose penalty must exceed every
// multiplier, the filter does not weigh violation against objective, so a
// step that trades a small temporary violation for a large decrease of f is
// taken: that is what the curved complementarity rows of walking problems
// need.
#ifndef WALKOPT_SQP_FILTER_H_
#define WALKOPT_SQP_FILTER_H_

#include <vector>

namespace walkopt {

class SqpFilter {
 public:
  // Empties the filter; theta0 is the violation at the starting point, which
  // sets theta_max and theta_min.
  void Reset(double theta0);

  // The step from (theta, f) with directional derivative g'd (< 0: descent)
  // reaches (theta_trial, f_trial) at step length alpha. `f_type` is set
  // when the Armijo condition on f was the test (such steps do not enter the
  // filter).
  bool Accepts(double theta, double f, double gradient_step, double alpha,
               double theta_trial, double f_trial, double armijo,
               bool* f_type) const;

  // Adds the margin-shifted pair of the current iterate after an accepted
  // step that was not an f-type step.
  void Add(double theta, double f);

 private:
  bool Dominated(double theta, double f) const;

  struct Entry {
    double theta, f;
  };
  std::vector<Entry> entries_;
  double theta_max_ = 0.0;
  double theta_min_ = 0.0;
};

}  // namespace walkopt

#endif  // WALKOPT_SQP_FILTER_H_
