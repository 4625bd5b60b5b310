// walkopt: the sparse nonlinear program that every solver backend consumes.
//
//   minimize    f(x)
//   subject to  x_l <= x <= x_u
//               c_l <= c(x) <= c_u      (an equality where c_l[i] == c_u[i])
//
// Bounds may be +-infinity (std::numeric_limits<double>::infinity()).
//
// The Jacobian of c and the Hessian of the Lagrangian are sparse with a
// pattern fixed once, when the NLP is built: the structure functions must
// return the same pattern every time, and the value functions write values
// into the same slots, in the same order. Solvers analyse the pattern once
// (symbolic factorization) and reuse it for every iterate.
//
// The Lagrangian is  L(x, y) = sigma f(x) + sum_i y_i c_i(x); its Hessian is
// given as its lower triangle (row >= col), duplicates allowed (they add).
//
// Every Eval* function returns false when it cannot evaluate at x (a NaN or
// Inf, a model outside its domain); solvers then backtrack or report an
// evaluation error. They never throw for such a point.
//
// A least-squares objective f(x) = 1/2 sum_k r_k(x)^2 may also be declared
// through its residuals r (has_residuals() and the residual functions, all
// optional): solvers then offer the Gauss-Newton Hessian
// (HessianApproximation::kGaussNewton), which replaces the objective's part
// of the Hessian by J_r' J_r. EvalObjective and EvalGradient must still be
// given and agree with r (f = 1/2 r'r, grad f = J_r' r); solvers check f
// against the residuals at the starting point. The residual Jacobian has a
// fixed triplet pattern, as the constraint Jacobian.
//
// Most users do not implement Nlp by hand: AutoDiffNlp (autodiff_nlp.h)
// builds one from templated functors with exact derivatives, residuals
// included (AutoDiffNlp::AddResidualTerm).
#ifndef WALKOPT_NLP_H_
#define WALKOPT_NLP_H_

#include <string>
#include <vector>

namespace walkopt {

class Nlp {
 public:
  virtual ~Nlp() = default;

  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;

  // Each array has num_variables() or num_constraints() entries.
  virtual void GetBounds(double* x_lower, double* x_upper, double* c_lower,
                         double* c_upper) const = 0;
  // The default starting point used when the caller gives none.
  virtual void GetStartingPoint(double* x) const = 0;

  virtual bool EvalObjective(const double* x, double* f) = 0;
  virtual bool EvalGradient(const double* x, double* gradient) = 0;
  virtual bool EvalConstraints(const double* x, double* c) = 0;

  // The Jacobian dc/dx in triplet form.
  virtual int num_jacobian_nonzeros() const = 0;
  virtual void GetJacobianStructure(int* rows, int* cols) const = 0;
  virtual bool EvalJacobian(const double* x, double* values) = 0;

  // The Hessian of the Lagrangian, lower triangle, in triplet form. An NLP
  // without second derivatives returns false from has_hessian(); solvers
  // then use a quasi-Newton approximation.
  virtual bool has_hessian() const { return false; }
  virtual int num_hessian_nonzeros() const { return 0; }
  virtual void GetHessianStructure(int* /*rows*/, int* /*cols*/) const {}
  virtual bool EvalHessian(const double* /*x*/, double /*objective_factor*/,
                           const double* /*multipliers*/, double* /*values*/) {
    return false;
  }

  // The residuals of a least-squares objective f = 1/2 ||r(x)||^2. An NLP
  // whose objective has another form (or a part that is not a square)
  // returns false from has_residuals(); the other functions are then never
  // called.
  virtual bool has_residuals() const { return false; }
  virtual int num_residuals() const { return 0; }
  // The residual Jacobian dr/dx in triplet form (rows index residuals).
  virtual int num_residual_jacobian_nonzeros() const { return 0; }
  virtual void GetResidualJacobianStructure(int* /*rows*/,
                                            int* /*cols*/) const {}
  virtual bool EvalResiduals(const double* /*x*/, double* /*residuals*/) {
    return false;
  }
  virtual bool EvalResidualJacobian(const double* /*x*/, double* /*values*/) {
    return false;
  }

  // Optional names, for reports: the family of constraint i ("dynamics",
  // "friction_cone", ...) and the name of variable j. Defaults: "c", "x".
  virtual std::string constraint_family(int /*i*/) const { return "c"; }
  virtual std::string variable_name(int /*j*/) const { return "x"; }
};

}  // namespace walkopt

#endif  // WALKOPT_NLP_H_
