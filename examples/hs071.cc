// The smallest complete use of walkopt's NLP interface: Hock-Schittkowski
// problem 71 (the IPOPT tutorial problem),
//
//   minimize    x1 x4 (x1 + x2 + x3) + x3
//   subject to  x1 x2 x3 x4 >= 25
//               x1^2 + x2^2 + x3^2 + x4^2 = 40
//               1 <= x1, x2, x3, x4 <= 5,
//
// from x0 = (1, 5, 5, 1), written with AutoDiffNlp (exact first and second
// derivatives from the templated functors) and solved by SolveNlp with the
// default backend, walkopt's SQP. The optimum is f* = 17.0140173 at
// x* = (1, 4.7429996, 3.8211500, 1.3794083).
//
// Run `hs071 ipopt` to solve the same NLP with IPOPT, when walkopt was built
// with it.
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

#include "walkopt/autodiff_nlp.h"
#include "walkopt/nlp_solver.h"

// Functors are templated on the scalar: double, and Jets for derivatives.
struct Objective {
  template <class T>
  bool operator()(const T* x, T* f) const {
    f[0] = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    return true;
  }
};

struct Constraints {
  template <class T>
  bool operator()(const T* x, T* c) const {
    c[0] = x[0] * x[1] * x[2] * x[3];
    c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
    return true;
  }
};

int main(int argc, char** argv) {
  const double inf = std::numeric_limits<double>::infinity();

  walkopt::AutoDiffNlp nlp;
  const int x = nlp.AddVariables({1, 1, 1, 1}, {5, 5, 5, 5}, {1, 5, 5, 1});
  nlp.AddObjectiveTerm<4>(Objective(), {x, x + 1, x + 2, x + 3});
  nlp.AddConstraintBlock<4, 2>("hs071", Constraints(), {x, x + 1, x + 2, x + 3},
                               {25, 40}, {inf, 40});

  walkopt::NlpSolverOptions options;
  options.verbose = true;  // the per-iteration log on stdout
  if (argc > 1 && !walkopt::StringToSolverBackend(argv[1], &options.backend)) {
    std::fprintf(stderr, "usage: %s [sqp|ipopt]\n", argv[0]);
    return 2;
  }

  walkopt::SolverSummary summary;
  const bool success =
      walkopt::SolveNlp(&nlp, options, walkopt::WarmStart(), &summary);
  std::cout << summary.FullReport();
  if (success) {
    std::printf("x* = (%.7f, %.7f, %.7f, %.7f)\n", summary.x[0], summary.x[1],
                summary.x[2], summary.x[3]);
  }
  return success ? 0 : 1;
}
