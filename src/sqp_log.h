// walkopt (internal): the SQP's per-iteration log, in the style of IPOPT's:
//
//  iter    objective    inf_pr   inf_du    compl lg(rg)    ||d||    alpha
//  lg(rho)  ls  qp note
//     0  1.6000000e+01 1.20e+01 5.45e-01 0.00e+00     -        - -     1.0   0
//     0
//
// inf_pr is the unscaled max constraint violation, inf_du the scaled
// stationarity, compl the scaled complementarity, lg(rg) log10 of the
// Hessian regularization delta_w, ||d|| the max-norm of the step, alpha the
// step length, lg(rho) log10 of the l1 penalty, ls the line-search trials,
// qp the KKT factorizations of the iteration (1 = the equality-QP
// shortcut), note "soc" (second-order correction), "eqp" (shortcut),
// "elastic" (the QP relaxed the linearized constraints), "qp-inexact",
// "restart" (the starting point again, at the maximal penalty).
// The header is reprinted every 10 iterations.
#ifndef WALKOPT_SQP_LOG_H_
#define WALKOPT_SQP_LOG_H_

#include <iosfwd>
#include <string>

#include "walkopt/solver_summary.h"

namespace walkopt {

class SqpLog {
 public:
  SqpLog(std::ostream* file, bool to_stdout);
  bool enabled() const { return file_ != nullptr || stdout_; }
  void Line(const IterationSummary& it);
  void Text(const std::string& text);

 private:
  void Write(const std::string& text);
  std::ostream* file_;
  bool stdout_;
  int lines_ = 0;
};

}  // namespace walkopt

#endif  // WALKOPT_SQP_LOG_H_
