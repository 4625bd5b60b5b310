// A small optimal-control problem on walkopt's NLP interface, outside the
// walking step: the brachistochrone in minimum time, by trapezoidal
// collocation on N intervals of a free final time T.
//
//   state (x, y, v), y pointing down, heading theta from the vertical:
//     x' = v sin(theta),  y' = v cos(theta),  v' = g cos(theta),  g = 1,
//   from (0, 0) at rest to (pi, 2), v >= 0, |theta| <= heading bound,
//   0.1 <= T <= 20; minimize T.
//
// The optimum is the cycloid of radius 1, T* = pi (the discretization adds
// O(1/N^2)). The start is the straight line at v = 1, theta = 0.8, T = 4.
//
//   brachistochrone [sqp|ipopt] [N] [heading bound (rad, or pi)] [merit]
//
// defaults sqp, 100, pi/2. With the heading bound pi the SQP's filter
// takes T onto its lower bound in its second step and the solve ends
// locally infeasible, where IPOPT converges (docs/solver.md, "Known
// limitations"); `merit` runs the SQP with the l1 merit line search
// instead of the filter. Exits 0 when the solve converges to T* within
// 1e-3, 1 otherwise, 2 on bad arguments.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>

#include "walkopt/autodiff_nlp.h"
#include "walkopt/nlp_solver.h"
#include "walkopt/sqp_solver.h"

namespace {

const double kPi = std::acos(-1.0);

// One interval's trapezoid: the state change against the mean rate times
// the interval's length T / N. u: x, y, v, theta at both ends, then T.
struct Trapezoid {
  double inverse_intervals;  // 1 / N

  template <class T>
  bool operator()(const T* u, T* c) const {
    using std::cos;
    using std::sin;
    const T half_step = walkopt::Scale(0.5 * inverse_intervals, u[8]);
    const T s0 = sin(u[3]), s1 = sin(u[7]);
    const T c0 = cos(u[3]), c1 = cos(u[7]);
    c[0] = u[4] - u[0] - half_step * (u[2] * s0 + u[6] * s1);
    c[1] = u[5] - u[1] - half_step * (u[2] * c0 + u[6] * c1);
    c[2] = u[6] - u[2] - half_step * (c0 + c1);
    return true;
  }
};

struct FinalTime {
  template <class T>
  bool operator()(const T* u, T* f) const {
    f[0] = u[0];
    return true;
  }
};

// The transcription; returns the index of T.
int Build(int intervals, double heading_bound, walkopt::AutoDiffNlp* nlp) {
  const double inf = std::numeric_limits<double>::infinity();
  const double x_end = kPi, y_end = 2.0;
  for (int k = 0; k <= intervals; ++k) {
    const double s = static_cast<double>(k) / intervals;
    const bool first = k == 0, last = k == intervals;
    const double x_lo = first ? 0.0 : last ? x_end : -inf;
    const double x_hi = first ? 0.0 : last ? x_end : inf;
    const double y_lo = first ? 0.0 : last ? y_end : -inf;
    const double y_hi = first ? 0.0 : last ? y_end : inf;
    nlp->AddVariables({x_lo, y_lo, 0.0, -heading_bound},
                      {x_hi, y_hi, first ? 0.0 : inf, heading_bound},
                      {s * x_end, s * y_end, first ? 0.0 : 1.0, 0.8});
  }
  const int t = nlp->AddVariables(1, 0.1, 20.0, 4.0, "T");
  for (int k = 0; k < intervals; ++k) {
    const int a = 4 * k, b = 4 * (k + 1);
    nlp->AddConstraintBlock<9, 3>(
        "dynamics", Trapezoid{1.0 / intervals},
        {a, a + 1, a + 2, a + 3, b, b + 1, b + 2, b + 3, t}, {0, 0, 0},
        {0, 0, 0});
  }
  nlp->AddLinearObjectiveTerm<1>(FinalTime(), {t});
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  walkopt::NlpSolverOptions options;
  options.verbose = true;  // the per-iteration log on stdout
  const int intervals = argc > 2 ? std::atoi(argv[2]) : 100;
  const std::string bound = argc > 3 ? argv[3] : "";
  const double heading_bound = bound.empty()   ? 0.5 * kPi
                               : bound == "pi" ? kPi
                                               : std::atof(bound.c_str());
  const bool merit = argc > 4 && std::string(argv[4]) == "merit";
  if ((argc > 1 &&
       !walkopt::StringToSolverBackend(argv[1], &options.backend)) ||
      intervals < 1 || !(heading_bound > 0.0) || (argc > 4 && !merit)) {
    std::fprintf(stderr, "usage: %s [sqp|ipopt] [N] [heading bound] [merit]\n",
                 argv[0]);
    return 2;
  }
  walkopt::AutoDiffNlp nlp;
  const int t = Build(intervals, heading_bound, &nlp);

  walkopt::SolverSummary summary;
  if (merit) {
    walkopt::SqpSolver::Options sqp;
    static_cast<walkopt::CommonSolverOptions&>(sqp) = options;
    sqp.filter_line_search = false;
    walkopt::SqpSolver(sqp).Solve(&nlp, walkopt::WarmStart(), &summary);
  } else {
    walkopt::SolveNlp(&nlp, options, walkopt::WarmStart(), &summary);
  }
  std::cout << summary.BriefReport() << "\n";
  if (summary.x.empty()) return 1;
  const double T = summary.x[t];
  std::printf("T = %.7f (T* = pi = %.7f; %d intervals, |theta| <= %.4g)\n", T,
              kPi, intervals, heading_bound);
  return IsSuccess(summary.termination_type) && std::abs(T - kPi) < 1e-3 ? 0
                                                                         : 1;
}
