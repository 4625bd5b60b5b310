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
// Most users do not implement Nlp by hand: AutoDiffNlp (autodiff_nlp.h)
// builds one from templated functors with exact derivatives.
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

  // Optional names, for reports: the family of constraint i ("dynamics",
  // "friction_cone", ...) and the name of variable j. Defaults: "c", "x".
  virtual std::string constraint_family(int /*i*/) const { return "c"; }
  virtual std::string variable_name(int /*j*/) const { return "x"; }
};

}  // namespace walkopt

#endif  // WALKOPT_NLP_H_
