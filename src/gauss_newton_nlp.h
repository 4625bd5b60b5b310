// walkopt (internal): an Nlp with a least-squares objective seen through
// its Gauss-Newton Hessian, so that every backend runs
// HessianApproximation::kGaussNewton as an "exact" Hessian on the same
// matrix:
//
//   H(x, sigma, y) = sigma J_r(x)' J_r(x) + sum_i y_i Hess c_i(x),
//
// the second term from the wrapped NLP's EvalHessian with objective factor 0
// when it has a Hessian (else omitted). The dropped term sigma sum_k r_k
// Hess r_k vanishes where the residuals do; the constraint curvature is
// kept because without it the SQP step is not a Newton step on the
// constraints and convergence on curved constraints would be linear at
// best.
//
// The pattern (the union of the lower triangle of J_r' J_r and the NLP's
// Hessian pattern) and the slot of every product J_ka J_kb are built once by
// Initialize; EvalHessian only writes values. Everything else forwards to
// the wrapped NLP, which must outlive the wrapper. Not thread-safe (as the
// NLP it wraps).
#ifndef WALKOPT_GAUSS_NEWTON_NLP_H_
#define WALKOPT_GAUSS_NEWTON_NLP_H_

#include <string>
#include <vector>

#include "walkopt/nlp.h"

namespace walkopt {

class GaussNewtonNlp final : public Nlp {
 public:
  explicit GaussNewtonNlp(Nlp* nlp) : nlp_(nlp) {}

  // Checks that the NLP declares residuals with a valid pattern and builds
  // the Hessian pattern. False with a message for the user otherwise.
  bool Initialize(std::string* error);
  // After Initialize: checks f = 1/2 r'r and grad f = J_r' r at x (relative
  // 1e-8), so that an objective with a part that is not a residual is
  // caught before it silently loses its curvature. True when they agree or
  // when x cannot be evaluated (the solver then reports that itself).
  bool CheckResiduals(const double* x, std::string* error);

  int num_variables() const override { return nlp_->num_variables(); }
  int num_constraints() const override { return nlp_->num_constraints(); }
  void GetBounds(double* x_lower, double* x_upper, double* c_lower,
                 double* c_upper) const override {
    nlp_->GetBounds(x_lower, x_upper, c_lower, c_upper);
  }
  void GetStartingPoint(double* x) const override { nlp_->GetStartingPoint(x); }
  bool EvalObjective(const double* x, double* f) override {
    return nlp_->EvalObjective(x, f);
  }
  bool EvalGradient(const double* x, double* gradient) override {
    return nlp_->EvalGradient(x, gradient);
  }
  bool EvalConstraints(const double* x, double* c) override {
    return nlp_->EvalConstraints(x, c);
  }
  int num_jacobian_nonzeros() const override {
    return nlp_->num_jacobian_nonzeros();
  }
  void GetJacobianStructure(int* rows, int* cols) const override {
    nlp_->GetJacobianStructure(rows, cols);
  }
  bool EvalJacobian(const double* x, double* values) override {
    return nlp_->EvalJacobian(x, values);
  }

  bool has_hessian() const override { return true; }
  int num_hessian_nonzeros() const override {
    return static_cast<int>(rows_.size());
  }
  void GetHessianStructure(int* rows, int* cols) const override;
  bool EvalHessian(const double* x, double objective_factor,
                   const double* multipliers, double* values) override;

  bool has_residuals() const override { return true; }
  int num_residuals() const override { return nlp_->num_residuals(); }
  int num_residual_jacobian_nonzeros() const override {
    return nlp_->num_residual_jacobian_nonzeros();
  }
  void GetResidualJacobianStructure(int* rows, int* cols) const override {
    nlp_->GetResidualJacobianStructure(rows, cols);
  }
  bool EvalResiduals(const double* x, double* residuals) override {
    return nlp_->EvalResiduals(x, residuals);
  }
  bool EvalResidualJacobian(const double* x, double* values) override {
    return nlp_->EvalResidualJacobian(x, values);
  }

  std::string constraint_family(int i) const override {
    return nlp_->constraint_family(i);
  }
  std::string variable_name(int j) const override {
    return nlp_->variable_name(j);
  }

 private:
  // factor * J[a] * J[b] goes into Hessian slot `slot`.
  struct Product {
    int a = 0;
    int b = 0;
    int slot = 0;
    double factor = 1.0;
  };

  bool ReadResidualPattern(std::vector<int>* rows, std::vector<int>* cols,
                           std::string* error) const;

  Nlp* nlp_;
  bool constraint_curvature_ = false;
  std::vector<int> rows_, cols_;    // the Hessian pattern, lower triangle
  std::vector<int> hessian_slots_;  // slot of each of the NLP's entries
  std::vector<Product> products_;
  std::vector<double> residual_jacobian_, nlp_hessian_;
};

}  // namespace walkopt

#endif  // WALKOPT_GAUSS_NEWTON_NLP_H_
