// walkopt (internal): the NLP as the SQP solver sees it: validated sizes and
// bounds, gradient-based scaling of objective and constraints, counted and
// timed evaluations that report non-finite values as failures.
#ifndef WALKOPT_SQP_PROBLEM_H_
#define WALKOPT_SQP_PROBLEM_H_

#include <string>
#include <vector>

#include "walkopt/nlp.h"
#include "walkopt/solver_summary.h"

namespace walkopt {

// What the solver evaluates at one point, in scaled units.
struct SqpPoint {
  std::vector<double> x;
  double f = 0.0;
  std::vector<double> c;
  std::vector<double> g;
  std::vector<double> jacobian;  // values in the NLP's triplet order
};

class SqpProblem {
 public:
  // Reads sizes, bounds and sparsity patterns; false with *error on
  // inconsistent input (kInvalidInput).
  bool Initialize(Nlp* nlp, std::string* error);
  // Gradient-based scaling at x (IPOPT's nlp_scaling_method
  // gradient-based): factor min(1, max_gradient / ||grad||_inf) for the
  // objective and for each constraint row. False when the derivatives at x
  // are not finite.
  bool ComputeScaling(const double* x, bool enabled, double max_gradient);

  bool EvalValues(const double* x, double* f, double* c);
  bool EvalDerivatives(const double* x, double* g, double* jacobian);
  // The Hessian of the scaled Lagrangian sigma_f f + sum y_i s_i c_i.
  bool EvalHessian(const double* x, const double* y, double* values);
  bool EvalPoint(SqpPoint* point);  // all of values and derivatives at x

  int n() const { return n_; }
  int m() const { return m_; }
  bool has_hessian() const { return nlp_->has_hessian(); }
  // Scaled bounds (variables are not scaled).
  const std::vector<double>& x_lower() const { return x_lower_; }
  const std::vector<double>& x_upper() const { return x_upper_; }
  const std::vector<double>& c_lower() const { return c_lower_; }
  const std::vector<double>& c_upper() const { return c_upper_; }
  const std::vector<int>& jacobian_rows() const { return jac_rows_; }
  const std::vector<int>& jacobian_cols() const { return jac_cols_; }
  const std::vector<int>& hessian_rows() const { return hess_rows_; }
  const std::vector<int>& hessian_cols() const { return hess_cols_; }
  double objective_scale() const { return objective_scale_; }
  const std::vector<double>& row_scale() const { return row_scale_; }
  void GetStartingPoint(double* x) const { nlp_->GetStartingPoint(x); }

  // y = J x and y = J' x with the given Jacobian values.
  void JacobianTimes(const double* values, const double* x, double* y) const;
  void JacobianTransposeTimes(const double* values, const double* x,
                              double* y) const;

  // What the first evaluation that threw said (empty when none did). The
  // evaluation counts as failed; the solver stops at its next iteration,
  // keeping the point it reached, as IpoptSolver does.
  const std::string& exception_message() const { return exception_message_; }

  // Evaluation counters and time, copied into the summary at the end.
  void AddCountsTo(SolverSummary* summary) const;
  double evaluation_seconds() const { return seconds_; }

 private:
  bool Values(const double* x, double* f, double* c);
  bool Derivatives(const double* x, double* g, double* jacobian);
  // evaluation(), an exception turned into false (exception_message).
  template <class Evaluation>
  bool Guarded(Evaluation evaluation);

  Nlp* nlp_ = nullptr;
  int n_ = 0, m_ = 0;
  std::vector<double> x_lower_, x_upper_, c_lower_, c_upper_;
  std::vector<double> c_lower_unscaled_, c_upper_unscaled_;
  std::vector<int> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  double objective_scale_ = 1.0;
  std::vector<double> row_scale_;
  std::vector<double> scaled_y_;
  int num_f_ = 0, num_g_ = 0, num_c_ = 0, num_j_ = 0, num_h_ = 0;
  double seconds_ = 0.0;
  std::string exception_message_;
};

}  // namespace walkopt

#endif  // WALKOPT_SQP_PROBLEM_H_
