// Test problems for every NLP solver test: Hock-Schittkowski problems with
// their standard starting points and known optima, and the degenerate cases
// issue 4 names, each built with AutoDiffNlp.
//
// Sources: W. Hock, K. Schittkowski, "Test Examples for Nonlinear Programming
// Codes", LNEMS 187, Springer 1981 (problem numbers HSnnn); K. Schittkowski,
// "More Test Examples for Nonlinear Programming Codes", LNEMS 282, Springer
// 1987. x* and f* are the published values: closed forms where the
// literature gives one, otherwise the printed digits (seven significant
// digits for HS077-HS079 and HS100, so compare with a tolerance of about
// 1e-6 relative, not tighter).
//
// Use as a parameterized test table:
//
//   class MySolverTest : public ::testing::TestWithParam<hs::TestProblem> {};
//   TEST_P(MySolverTest, ReachesKnownOptimum) {
//     const hs::TestProblem& problem = GetParam();
//     std::unique_ptr<walkopt::AutoDiffNlp> nlp = problem.make();
//     ...
//   }
//   INSTANTIATE_TEST_SUITE_P(All, MySolverTest,
//                            ::testing::ValuesIn(hs::AllProblems()),
//                            hs::TestProblemName());
//
// Problems deliberately mix block shapes (dense blocks, blocks over subsets
// of the variables, an input repeated within a block, objectives split in
// several terms, problems without constraints) so that the AutoDiffNlp
// assembly is exercised by the same list.
#ifndef WALKOPT_TESTS_HOCK_SCHITTKOWSKI_H_
#define WALKOPT_TESTS_HOCK_SCHITTKOWSKI_H_

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "walkopt/autodiff_nlp.h"

namespace walkopt {
namespace hs {

constexpr double kInf = std::numeric_limits<double>::infinity();

// What a correct solver reports on the problem.
enum class Outcome {
  kOptimum,            // converges to x*, f*
  kLocallyInfeasible,  // x* is then a stationary point of the violation
  kUnbounded,          // f is unbounded below on the feasible set
};

struct TestProblem {
  std::string name;  // a valid gtest name: letters, digits, underscores
  std::function<std::unique_ptr<AutoDiffNlp>()> make;
  Outcome outcome = Outcome::kOptimum;
  std::vector<double> x_star;
  double f_star = 0.0;
  // LICQ fails at x*, or the constraint Jacobian is rank deficient: an
  // interior-point or SQP method may reach x* or report a clean failure.
  bool degenerate = false;
  // A quasi-Newton (limited-memory) Hessian is expected to reach x* too.
  bool quasi_newton = true;
  // How closely a solver that converged (constraint tolerance 1e-8) must
  // match x* and f*, relative to max(1, |value|). 1e-6 but where the note
  // says why the problem or its published digits allow no better.
  double tolerance = 1e-6;
  std::string note;
};

// Lets gtest print a problem by name and name the instantiated tests.
inline void PrintTo(const TestProblem& problem, std::ostream* os) {
  *os << problem.name;
}
struct TestProblemName {
  template <class ParamInfo>
  std::string operator()(const ParamInfo& info) const {
    return info.param.name;
  }
};

namespace internal {

// A number with all its significant digits, for messages.
inline std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.12g", value);
  return buffer;
}

// A double constant as the functor's scalar (short for Constant<T>).
template <class T>
inline T C(double value) {
  return Constant<T>(value);
}

// The scalar type a generic functor lambda is called with.
template <class Pointer>
using ScalarOf = std::remove_cv_t<std::remove_pointer_t<Pointer>>;

inline std::unique_ptr<AutoDiffNlp> WithVariables(
    const std::vector<double>& start, const std::vector<double>& lower,
    const std::vector<double>& upper) {
  auto nlp = std::make_unique<AutoDiffNlp>();
  nlp->AddVariables(lower, upper, start, "x");
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Free(const std::vector<double>& start) {
  return WithVariables(start, std::vector<double>(start.size(), -kInf),
                       std::vector<double>(start.size(), kInf));
}

// ---- Hock & Schittkowski (1981) --------------------------------------------

inline std::unique_ptr<AutoDiffNlp> Hs001() {
  auto nlp = WithVariables({-2.0, 1.0}, {-kInf, -1.5}, {kInf, kInf});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[1] - x[0] * x[0];
        const T b = C<T>(1.0) - x[0];
        f[0] = C<T>(100.0) * a * a + b * b;
        return true;
      },
      {0, 1});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs006() {
  auto nlp = Free({-1.2, 1.0});
  nlp->AddObjectiveTerm<1>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = (C<T>(1.0) - x[0]) * (C<T>(1.0) - x[0]);
        return true;
      },
      {0});
  nlp->AddConstraintBlock<2, 1>("parabola",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = C<T>(10.0) * (x[1] - x[0] * x[0]);
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs007() {
  auto nlp = Free({2.0, 2.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        using std::log;
        f[0] = log(C<T>(1.0) + x[0] * x[0]) - x[1];
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("curve",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  const T a = C<T>(1.0) + x[0] * x[0];
                                  c[0] = a * a + x[1] * x[1] - C<T>(4.0);
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs010() {
  auto nlp = Free({-10.0, 10.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        f[0] = x[0] - x[1];
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("ellipse",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = C<T>(-3.0) * x[0] * x[0] +
                                         C<T>(2.0) * x[0] * x[1] - x[1] * x[1] +
                                         C<T>(1.0);
                                  return true;
                                },
                                {0, 1}, {0.0}, {kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs011() {
  auto nlp = Free({4.9, 0.1});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] =
            (x[0] - C<T>(5.0)) * (x[0] - C<T>(5.0)) + x[1] * x[1] - C<T>(25.0);
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("parabola",
                                [](const auto* x, auto* c) {
                                  c[0] = x[1] - x[0] * x[0];
                                  return true;
                                },
                                {0, 1}, {0.0}, {kInf});
  nlp->Finalize();
  return nlp;
}

// HS011's optimum lies on x2 = x1^2, where stationarity is the cubic
// 2 x1^3 + x1 - 5 = 0 (Cardano's formula).
inline std::vector<double> Hs011Solution() {
  const double q = 1.25;  // x^3 + p x = 2q with p = 1/2
  const double d = std::sqrt(q * q + 0.5 * 0.5 * 0.5 / 27.0);
  const double x1 = std::cbrt(q + d) + std::cbrt(q - d);
  return {x1, x1 * x1};
}

inline std::unique_ptr<AutoDiffNlp> Hs012() {
  auto nlp = Free({0.0, 0.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = C<T>(0.5) * x[0] * x[0] + x[1] * x[1] - x[0] * x[1] -
               C<T>(7.0) * x[0] - C<T>(7.0) * x[1];
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("ellipse",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = C<T>(25.0) - C<T>(4.0) * x[0] * x[0] -
                                         x[1] * x[1];
                                  return true;
                                },
                                {0, 1}, {0.0}, {kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs013() {
  auto nlp = WithVariables({-2.0, -2.0}, {0.0, 0.0}, {kInf, kInf});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = (x[0] - C<T>(2.0)) * (x[0] - C<T>(2.0)) + x[1] * x[1];
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("cusp",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  const T a = C<T>(1.0) - x[0];
                                  c[0] = a * a * a - x[1];
                                  return true;
                                },
                                {0, 1}, {0.0}, {kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs014() {
  auto nlp = Free({2.0, 2.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = (x[0] - C<T>(2.0)) * (x[0] - C<T>(2.0)) +
               (x[1] - C<T>(1.0)) * (x[1] - C<T>(1.0));
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 2>("line_and_ellipse",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] - C<T>(2.0) * x[1] + C<T>(1.0);
                                  c[1] = C<T>(-0.25) * x[0] * x[0] -
                                         x[1] * x[1] + C<T>(1.0);
                                  return true;
                                },
                                {0, 1}, {0.0, 0.0}, {0.0, kInf});
  nlp->Finalize();
  return nlp;
}

// HS015: Rosenbrock's valley cut by the hyperbola x1 x2 >= 1 and x1 <= 0.5.
// The start (-2, 1) violates x1 x2 >= 1 and lies on the wrong branch of the
// hyperbola; the optimum (0.5, 2) is a vertex (two active constraints, f* =
// 306.5 far above the unconstrained 0). A second local solution lies on the
// negative branch.
inline std::unique_ptr<AutoDiffNlp> Hs015() {
  auto nlp = WithVariables({-2.0, 1.0}, {-kInf, -kInf}, {0.5, kInf});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[1] - x[0] * x[0];
        const T b = C<T>(1.0) - x[0];
        f[0] = C<T>(100.0) * a * a + b * b;
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 2>("hyperbola_and_parabola",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] * x[1] - C<T>(1.0);
                                  c[1] = x[0] + x[1] * x[1];
                                  return true;
                                },
                                {0, 1}, {0.0, 0.0}, {kInf, kInf});
  nlp->Finalize();
  return nlp;
}

// HS016: Rosenbrock with two parabolic inequalities; the start (-2, 1)
// violates the bound x1 >= -0.5, and the optimum (0.5, 0.25) lies at the
// bound x1 <= 0.5 with x1^2 + x2 >= 0 active. The bounds disagree between
// sources: -0.5 <= x1 (CUTEst's HS16 as in OptimizationProblems.jl and
// sif2jax), -2 <= x1 (ROL, NLSProblems.jl). With -2 the start is feasible
// for the bounds and both the SQP and IPOPT stop at the local solution
// (-0.990968, 0.995474), f = 3.98206, which x1 >= -0.5 cuts off.
inline std::unique_ptr<AutoDiffNlp> Hs016() {
  auto nlp = WithVariables({-2.0, 1.0}, {-0.5, -kInf}, {0.5, 1.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[1] - x[0] * x[0];
        const T b = C<T>(1.0) - x[0];
        f[0] = C<T>(100.0) * a * a + b * b;
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 2>("parabolas",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] + x[1] * x[1];
                                  c[1] = x[0] * x[0] + x[1];
                                  return true;
                                },
                                {0, 1}, {0.0, 0.0}, {kInf, kInf});
  nlp->Finalize();
  return nlp;
}

// HS018: the start (2, 2) violates both inequalities; the objective weighs
// x1 by 0.01 and x2 by 1, and at x* = (sqrt(250), sqrt(2.5)) the hyperbola
// x1 x2 >= 25 is active, the circle not.
inline std::unique_ptr<AutoDiffNlp> Hs018() {
  auto nlp = WithVariables({2.0, 2.0}, {2.0, 0.0}, {50.0, 50.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = C<T>(0.01) * x[0] * x[0] + x[1] * x[1];
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 2>("hyperbola_and_circle",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] * x[1] - C<T>(25.0);
                                  c[1] = x[0] * x[0] + x[1] * x[1] - C<T>(25.0);
                                  return true;
                                },
                                {0, 1}, {0.0, 0.0}, {kInf, kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs021() {
  auto nlp = WithVariables({-1.0, -1.0}, {2.0, -50.0}, {50.0, 50.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = C<T>(0.01) * x[0] * x[0] + x[1] * x[1] - C<T>(100.0);
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("linear",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = C<T>(10.0) * x[0] - x[1] - C<T>(10.0);
                                  return true;
                                },
                                {0, 1}, {0.0}, {kInf});
  nlp->Finalize();
  return nlp;
}

// HS023: five inequalities, three of them nonconvex (outside a circle and
// an ellipse), from the start (3, 1), which violates x2^2 >= x1; at x* =
// (1, 1) the two parabolas x1^2 >= x2 and x2^2 >= x1 cross and are active.
inline std::unique_ptr<AutoDiffNlp> Hs023() {
  auto nlp = WithVariables({3.0, 1.0}, {-50.0, -50.0}, {50.0, 50.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        f[0] = x[0] * x[0] + x[1] * x[1];
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 5>(
      "outside_and_parabolas",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        c[0] = x[0] + x[1] - C<T>(1.0);
        c[1] = x[0] * x[0] + x[1] * x[1] - C<T>(1.0);
        c[2] = C<T>(9.0) * x[0] * x[0] + x[1] * x[1] - C<T>(9.0);
        c[3] = x[0] * x[0] - x[1];
        c[4] = x[1] * x[1] - x[0];
        return true;
      },
      {0, 1}, std::vector<double>(5, 0.0), std::vector<double>(5, kInf));
  nlp->Finalize();
  return nlp;
}

// HS026: a quartic objective (x1 - x2)^2 + (x2 - x3)^4 with a nonlinear
// equality; at x* = (1, 1, 1) the Hessian of the Lagrangian is singular on
// the tangent space (f = 0 with a zero multiplier), so convergence is only
// linear and x is determined to about f^(1/4): tolerance 1e-3.
inline std::unique_ptr<AutoDiffNlp> Hs026() {
  auto nlp = Free({-2.6, 2.0, 2.0});
  nlp->AddObjectiveTerm<3>(
      [](const auto* x, auto* f) {
        const auto a = x[0] - x[1], b = x[1] - x[2];
        f[0] = a * a + b * b * b * b;
        return true;
      },
      {0, 1, 2});
  nlp->AddConstraintBlock<3, 1>("quartic",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = (C<T>(1.0) + x[1] * x[1]) * x[0] +
                                         x[2] * x[2] * x[2] * x[2] - C<T>(3.0);
                                  return true;
                                },
                                {0, 1, 2}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs028() {
  auto nlp = Free({-4.0, 1.0, 1.0});
  nlp->AddObjectiveTerm<3>(
      [](const auto* x, auto* f) {
        f[0] = (x[0] + x[1]) * (x[0] + x[1]) + (x[1] + x[2]) * (x[1] + x[2]);
        return true;
      },
      {0, 1, 2});
  nlp->AddConstraintBlock<3, 1>("linear",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] + C<T>(2.0) * x[1] +
                                         C<T>(3.0) * x[2] - C<T>(1.0);
                                  return true;
                                },
                                {0, 1, 2}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

// HS032: a convex quadratic over a simplex cut by a cubic inequality; the
// optimum (0, 0, 1) is a vertex of the bounds and the equality, the cubic
// row inactive there.
inline std::unique_ptr<AutoDiffNlp> Hs032() {
  auto nlp =
      WithVariables({0.1, 0.7, 0.2}, {0.0, 0.0, 0.0}, {kInf, kInf, kInf});
  nlp->AddObjectiveTerm<3>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[0] + C<T>(3.0) * x[1] + x[2], b = x[0] - x[1];
        f[0] = a * a + C<T>(4.0) * b * b;
        return true;
      },
      {0, 1, 2});
  nlp->AddConstraintBlock<3, 2>("cubic_and_simplex",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = C<T>(6.0) * x[1] + C<T>(4.0) * x[2] -
                                         x[0] * x[0] * x[0] - C<T>(3.0);
                                  c[1] = C<T>(1.0) - x[0] - x[1] - x[2];
                                  return true;
                                },
                                {0, 1, 2}, {0.0, 0.0}, {kInf, 0.0});
  nlp->Finalize();
  return nlp;
}

// HS034: nested exponentials x2 >= exp(x1), x3 >= exp(x2) with x3 <= 10;
// x* = (ln ln 10, ln 10, 10), f* = -ln ln 10. The linearization of exp far
// from x* overshoots: a full step in x1 of 1 raises exp(exp(x1)) by e^e.
inline std::unique_ptr<AutoDiffNlp> Hs034() {
  auto nlp =
      WithVariables({0.0, 1.05, 2.9}, {0.0, 0.0, 0.0}, {100.0, 100.0, 10.0});
  nlp->AddObjectiveTerm<1>(
      [](const auto* x, auto* f) {
        f[0] = -x[0];
        return true;
      },
      {0});
  nlp->AddConstraintBlock<3, 2>("exponentials",
                                [](const auto* x, auto* c) {
                                  using std::exp;
                                  c[0] = x[1] - exp(x[0]);
                                  c[1] = x[2] - exp(x[1]);
                                  return true;
                                },
                                {0, 1, 2}, {0.0, 0.0}, {kInf, kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs035() {
  auto nlp =
      WithVariables({0.5, 0.5, 0.5}, {0.0, 0.0, 0.0}, {kInf, kInf, kInf});
  nlp->AddObjectiveTerm<3>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = C<T>(9.0) - C<T>(8.0) * x[0] - C<T>(6.0) * x[1] -
               C<T>(4.0) * x[2] + C<T>(2.0) * x[0] * x[0] +
               C<T>(2.0) * x[1] * x[1] + x[2] * x[2] + C<T>(2.0) * x[0] * x[1] +
               C<T>(2.0) * x[0] * x[2];
        return true;
      },
      {0, 1, 2});
  nlp->AddConstraintBlock<3, 1>("linear",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = C<T>(3.0) - x[0] - x[1] -
                                         C<T>(2.0) * x[2];
                                  return true;
                                },
                                {0, 1, 2}, {0.0}, {kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs039() {
  auto nlp = Free({2.0, 2.0, 2.0, 2.0});
  nlp->AddObjectiveTerm<1>(
      [](const auto* x, auto* f) {
        f[0] = -x[0];
        return true;
      },
      {0});
  // Two blocks over overlapping subsets of x.
  nlp->AddConstraintBlock<3, 1>("cubic",
                                [](const auto* x, auto* c) {
                                  c[0] =
                                      x[1] - x[0] * x[0] * x[0] - x[2] * x[2];
                                  return true;
                                },
                                {0, 1, 2}, {0.0}, {0.0});
  nlp->AddConstraintBlock<3, 1>("quadratic",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] * x[0] - x[1] - x[2] * x[2];
                                  return true;
                                },
                                {0, 1, 3}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs040() {
  auto nlp = Free({0.8, 0.8, 0.8, 0.8});
  nlp->AddObjectiveTerm<4>(
      [](const auto* x, auto* f) {
        f[0] = -x[0] * x[1] * x[2] * x[3];
        return true;
      },
      {0, 1, 2, 3});
  nlp->AddConstraintBlock<2, 1>("cubic",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] * x[0] * x[0] + x[1] * x[1] -
                                         C<T>(1.0);
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  // x1^2 x4 - x3 written as u0 * u1 * u2 - u3 with x1 given twice: exercises
  // a repeated input within a block.
  nlp->AddConstraintBlock<4, 1>("product",
                                [](const auto* u, auto* c) {
                                  c[0] = u[0] * u[1] * u[2] - u[3];
                                  return true;
                                },
                                {0, 0, 3, 2}, {0.0}, {0.0});
  nlp->AddConstraintBlock<2, 1>("square",
                                [](const auto* x, auto* c) {
                                  c[0] = x[1] * x[1] - x[0];
                                  return true;
                                },
                                {1, 3}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs043() {
  auto nlp = Free({0.0, 0.0, 0.0, 0.0});
  nlp->AddObjectiveTerm<4>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = x[0] * x[0] + x[1] * x[1] + C<T>(2.0) * x[2] * x[2] +
               x[3] * x[3] - C<T>(5.0) * x[0] - C<T>(5.0) * x[1] -
               C<T>(21.0) * x[2] + C<T>(7.0) * x[3];
        return true;
      },
      {0, 1, 2, 3});
  nlp->AddConstraintBlock<4, 3>(
      "rosen_suzuki",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        c[0] = C<T>(8.0) - x[0] * x[0] - x[1] * x[1] - x[2] * x[2] -
               x[3] * x[3] - x[0] + x[1] - x[2] + x[3];
        c[1] = C<T>(10.0) - x[0] * x[0] - C<T>(2.0) * x[1] * x[1] -
               x[2] * x[2] - C<T>(2.0) * x[3] * x[3] + x[0] + x[3];
        c[2] = C<T>(5.0) - C<T>(2.0) * x[0] * x[0] - x[1] * x[1] - x[2] * x[2] -
               C<T>(2.0) * x[0] + x[1] + x[3];
        return true;
      },
      {0, 1, 2, 3}, {0.0, 0.0, 0.0}, {kInf, kInf, kInf});
  nlp->Finalize();
  return nlp;
}

// A squared difference (u0 - u1)^2, or (u0 - 1)^2 with one input and the
// constant, used by the sum-of-squares objectives below as separate terms.
struct SquaredDifference {
  template <class T>
  bool operator()(const T* u, T* f) const {
    const T d = u[0] - u[1];
    f[0] = d * d;
    return true;
  }
};
struct SquaredDistanceToOne {
  template <class T>
  bool operator()(const T* u, T* f) const {
    const T d = u[0] - C<T>(1.0);
    f[0] = d * d;
    return true;
  }
};

// HS046: two nonlinear equalities (one with a sine) and an objective with
// quartic and sixth-power terms; at x* = (1, 1, 1, 1, 1), f* = 0, the
// Lagrangian's Hessian is singular on the tangent space, so convergence is
// slow and x is determined to about f^(1/6) only: tolerance 1e-2.
inline std::unique_ptr<AutoDiffNlp> Hs046() {
  auto nlp = Free({0.5 * std::sqrt(2.0), 1.75, 0.5, 2.0, 2.0});
  nlp->AddObjectiveTerm<2>(SquaredDifference(), {0, 1});
  nlp->AddObjectiveTerm<1>(SquaredDistanceToOne(), {2});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[0] - C<T>(1.0), b = x[1] - C<T>(1.0);
        const T a2 = a * a, b2 = b * b;
        f[0] = a2 * a2 + b2 * b2 * b2;
        return true;
      },
      {3, 4});
  nlp->AddConstraintBlock<5, 2>(
      "equalities",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        using std::sin;
        c[0] = x[0] * x[0] * x[3] + sin(x[3] - x[4]) - C<T>(1.0);
        c[1] = x[1] + x[2] * x[2] * x[2] * x[2] * x[3] * x[3] - C<T>(2.0);
        return true;
      },
      {0, 1, 2, 3, 4}, {0.0, 0.0}, {0.0, 0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs048() {
  auto nlp = Free({3.0, 5.0, -3.0, 2.0, -2.0});
  nlp->AddObjectiveTerm<1>(SquaredDistanceToOne(), {0});
  nlp->AddObjectiveTerm<2>(SquaredDifference(), {1, 2});
  nlp->AddObjectiveTerm<2>(SquaredDifference(), {3, 4});
  nlp->AddConstraintBlock<5, 2>(
      "linear",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        c[0] = x[0] + x[1] + x[2] + x[3] + x[4] - C<T>(5.0);
        c[1] = x[2] - C<T>(2.0) * (x[3] + x[4]) + C<T>(3.0);
        return true;
      },
      {0, 1, 2, 3, 4}, {0.0, 0.0}, {0.0, 0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs051() {
  auto nlp = Free({2.5, 0.5, 2.0, -1.0, 0.5});
  nlp->AddObjectiveTerm<2>(SquaredDifference(), {0, 1});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T d = x[0] + x[1] - C<T>(2.0);
        f[0] = d * d;
        return true;
      },
      {1, 2});
  nlp->AddObjectiveTerm<1>(SquaredDistanceToOne(), {3});
  nlp->AddObjectiveTerm<1>(SquaredDistanceToOne(), {4});
  // Each row over its own subset of x: a sparse Jacobian.
  nlp->AddConstraintBlock<2, 1>("row1",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] + C<T>(3.0) * x[1] - C<T>(4.0);
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->AddConstraintBlock<3, 1>("row2",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] + x[1] - C<T>(2.0) * x[2];
                                  return true;
                                },
                                {2, 3, 4}, {0.0}, {0.0});
  nlp->AddConstraintBlock<2, 1>("row3",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] - x[1];
                                  return true;
                                },
                                {1, 4}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

// HS060: HS026's quartic equality shifted (x1 (1 + x2^2) + x3^4 = 4 +
// 3 sqrt 2) with an objective that no longer vanishes at x*: a regular
// solution on a curved manifold, within the box [-10, 10]^3.
inline std::unique_ptr<AutoDiffNlp> Hs060() {
  auto nlp =
      WithVariables({2.0, 2.0, 2.0}, {-10.0, -10.0, -10.0}, {10.0, 10.0, 10.0});
  nlp->AddObjectiveTerm<3>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[0] - C<T>(1.0), b = x[0] - x[1], d = x[1] - x[2];
        f[0] = a * a + b * b + d * d * d * d;
        return true;
      },
      {0, 1, 2});
  nlp->AddConstraintBlock<3, 1>("quartic",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] * (C<T>(1.0) + x[1] * x[1]) +
                                         x[2] * x[2] * x[2] * x[2] -
                                         C<T>(4.0 + 3.0 * std::sqrt(2.0));
                                  return true;
                                },
                                {0, 1, 2}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

// HS065: the start (-5, 5, 0) lies outside the bounds |x1|, |x2| <= 4.5;
// the optimum is on the sphere |x|^2 <= 48 with the bounds inactive.
inline std::unique_ptr<AutoDiffNlp> Hs065() {
  auto nlp =
      WithVariables({-5.0, 5.0, 0.0}, {-4.5, -4.5, -5.0}, {4.5, 4.5, 5.0});
  nlp->AddObjectiveTerm<3>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[0] - x[1], b = x[0] + x[1] - C<T>(10.0),
                d = x[2] - C<T>(5.0);
        f[0] = a * a + b * b / C<T>(9.0) + d * d;
        return true;
      },
      {0, 1, 2});
  nlp->AddConstraintBlock<3, 1>("sphere",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = C<T>(48.0) - x[0] * x[0] -
                                         x[1] * x[1] - x[2] * x[2];
                                  return true;
                                },
                                {0, 1, 2}, {0.0}, {kInf});
  nlp->Finalize();
  return nlp;
}

// HS066: HS034's nested exponentials with the linear objective 0.2 x3 -
// 0.8 x1: both exponential rows active at x*, no bound.
inline std::unique_ptr<AutoDiffNlp> Hs066() {
  auto nlp =
      WithVariables({0.0, 1.05, 2.9}, {0.0, 0.0, 0.0}, {100.0, 100.0, 10.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = C<T>(0.2) * x[1] - C<T>(0.8) * x[0];
        return true;
      },
      {0, 2});
  nlp->AddConstraintBlock<3, 2>("exponentials",
                                [](const auto* x, auto* c) {
                                  using std::exp;
                                  c[0] = x[1] - exp(x[0]);
                                  c[1] = x[2] - exp(x[1]);
                                  return true;
                                },
                                {0, 1, 2}, {0.0, 0.0}, {kInf, kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs071() {
  auto nlp = WithVariables({1.0, 5.0, 5.0, 1.0}, {1.0, 1.0, 1.0, 1.0},
                           {5.0, 5.0, 5.0, 5.0});
  nlp->AddObjectiveTerm<4>(
      [](const auto* x, auto* f) {
        f[0] = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
        return true;
      },
      {0, 1, 2, 3});
  nlp->AddConstraintBlock<4, 1>("product",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] * x[1] * x[2] * x[3];
                                  return true;
                                },
                                {0, 1, 2, 3}, {25.0}, {kInf});
  nlp->AddConstraintBlock<4, 1>("sphere",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] * x[0] + x[1] * x[1] +
                                         x[2] * x[2] + x[3] * x[3];
                                  return true;
                                },
                                {0, 1, 2, 3}, {40.0}, {40.0});
  nlp->Finalize();
  return nlp;
}

// HS072: badly scaled: the start (1, 1, 1, 1) violates 0.0401 >= 4/x1 +
// 2.25/x2 + 1/x3 + 0.25/x4 by 7.5, about 200 times the row's constant; the
// optimum near x = 190 has row gradients of 1e-4, bounds from 1e-3 to 4e5.
// The upper bounds (5 - i) 1e5 of the book (and OptimizationProblems.jl's
// ADNLPProblems); its older JuMP model reads (5 - i) 10e5, inactive either
// way.
inline std::unique_ptr<AutoDiffNlp> Hs072() {
  auto nlp = WithVariables({1.0, 1.0, 1.0, 1.0}, {0.001, 0.001, 0.001, 0.001},
                           {4e5, 3e5, 2e5, 1e5});
  nlp->AddObjectiveTerm<4>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = C<T>(1.0) + x[0] + x[1] + x[2] + x[3];
        return true;
      },
      {0, 1, 2, 3});
  nlp->AddConstraintBlock<4, 2>(
      "reciprocals",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        c[0] = C<T>(0.0401) - C<T>(4.0) / x[0] - C<T>(2.25) / x[1] -
               C<T>(1.0) / x[2] - C<T>(0.25) / x[3];
        c[1] = C<T>(0.010085) - C<T>(0.16) / x[0] - C<T>(0.36) / x[1] -
               C<T>(0.64) / x[2] - C<T>(0.64) / x[3];
        return true;
      },
      {0, 1, 2, 3}, {0.0, 0.0}, {kInf, kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs076() {
  auto nlp = WithVariables({0.5, 0.5, 0.5, 0.5}, {0.0, 0.0, 0.0, 0.0},
                           {kInf, kInf, kInf, kInf});
  nlp->AddObjectiveTerm<4>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = x[0] * x[0] + C<T>(0.5) * x[1] * x[1] + x[2] * x[2] +
               C<T>(0.5) * x[3] * x[3] - x[0] * x[2] + x[2] * x[3] - x[0] -
               C<T>(3.0) * x[1] + x[2] - x[3];
        return true;
      },
      {0, 1, 2, 3});
  nlp->AddConstraintBlock<4, 3>(
      "linear",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        c[0] = C<T>(5.0) - x[0] - C<T>(2.0) * x[1] - x[2] - x[3];
        c[1] = C<T>(4.0) - C<T>(3.0) * x[0] - x[1] - C<T>(2.0) * x[2] + x[3];
        c[2] = x[1] + C<T>(4.0) * x[2] - C<T>(1.5);
        return true;
      },
      {0, 1, 2, 3}, {0.0, 0.0, 0.0}, {kInf, kInf, kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs077() {
  auto nlp = Free({2.0, 2.0, 2.0, 2.0, 2.0});
  nlp->AddObjectiveTerm<5>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[0] - C<T>(1.0), b = x[0] - x[1], d = x[2] - C<T>(1.0);
        const T e = x[3] - C<T>(1.0), g = x[4] - C<T>(1.0);
        f[0] = a * a + b * b + d * d + e * e * e * e + g * g * g * g * g * g;
        return true;
      },
      {0, 1, 2, 3, 4});
  nlp->AddConstraintBlock<5, 2>(
      "equalities",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        using std::sin;
        c[0] =
            x[0] * x[0] * x[3] + sin(x[3] - x[4]) - C<T>(2.0 * std::sqrt(2.0));
        c[1] = x[1] + x[2] * x[2] * x[2] * x[2] * x[3] * x[3] -
               C<T>(8.0 + std::sqrt(2.0));
        return true;
      },
      {0, 1, 2, 3, 4}, {0.0, 0.0}, {0.0, 0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs078() {
  auto nlp = Free({-2.0, 1.5, 2.0, -1.0, -1.0});
  nlp->AddObjectiveTerm<5>(
      [](const auto* x, auto* f) {
        f[0] = x[0] * x[1] * x[2] * x[3] * x[4];
        return true;
      },
      {0, 1, 2, 3, 4});
  nlp->AddConstraintBlock<5, 1>("sphere",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] * x[0] + x[1] * x[1] +
                                         x[2] * x[2] + x[3] * x[3] +
                                         x[4] * x[4] - C<T>(10.0);
                                  return true;
                                },
                                {0, 1, 2, 3, 4}, {0.0}, {0.0});
  nlp->AddConstraintBlock<4, 1>("products",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] * x[1] - C<T>(5.0) * x[2] * x[3];
                                  return true;
                                },
                                {1, 2, 3, 4}, {0.0}, {0.0});
  nlp->AddConstraintBlock<2, 1>("cubes",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] * x[0] * x[0] +
                                         x[1] * x[1] * x[1] + C<T>(1.0);
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

// HS079's three nonlinear equalities (shared with its least-squares form).
inline void AddHs079Constraints(AutoDiffNlp* nlp) {
  nlp->AddConstraintBlock<3, 1>("c1",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] + x[1] * x[1] +
                                         x[2] * x[2] * x[2] -
                                         C<T>(2.0 + 3.0 * std::sqrt(2.0));
                                  return true;
                                },
                                {0, 1, 2}, {0.0}, {0.0});
  nlp->AddConstraintBlock<3, 1>("c2",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] - x[1] * x[1] + x[2] + C<T>(2.0) -
                                         C<T>(2.0 * std::sqrt(2.0));
                                  return true;
                                },
                                {1, 2, 3}, {0.0}, {0.0});
  nlp->AddConstraintBlock<2, 1>("c3",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] * x[1] - C<T>(2.0);
                                  return true;
                                },
                                {0, 4}, {0.0}, {0.0});
}

inline std::unique_ptr<AutoDiffNlp> Hs079() {
  auto nlp = Free({2.0, 2.0, 2.0, 2.0, 2.0});
  nlp->AddObjectiveTerm<1>(SquaredDistanceToOne(), {0});
  nlp->AddObjectiveTerm<2>(SquaredDifference(), {0, 1});
  nlp->AddObjectiveTerm<2>(SquaredDifference(), {1, 2});
  auto quartic_difference = [](const auto* u, auto* f) {
    const auto d = u[0] - u[1];
    f[0] = d * d * d * d;
    return true;
  };
  nlp->AddObjectiveTerm<2>(quartic_difference, {2, 3});
  nlp->AddObjectiveTerm<2>(quartic_difference, {3, 4});
  AddHs079Constraints(nlp.get());
  nlp->Finalize();
  return nlp;
}

// HS080: HS078's three equalities with the objective exp(x1 x2 x3 x4 x5)
// and bounds: the same minimizer as HS078 (f* = exp(-2.9197)), an
// exponential objective whose gradient scales with f.
inline std::unique_ptr<AutoDiffNlp> Hs080() {
  auto nlp =
      WithVariables({-2.0, 2.0, 2.0, -1.0, -1.0},
                    {-2.3, -2.3, -3.2, -3.2, -3.2}, {2.3, 2.3, 3.2, 3.2, 3.2});
  nlp->AddObjectiveTerm<5>(
      [](const auto* x, auto* f) {
        using std::exp;
        f[0] = exp(x[0] * x[1] * x[2] * x[3] * x[4]);
        return true;
      },
      {0, 1, 2, 3, 4});
  nlp->AddConstraintBlock<5, 3>(
      "equalities",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        c[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] +
               x[4] * x[4] - C<T>(10.0);
        c[1] = x[1] * x[2] - C<T>(5.0) * x[3] * x[4];
        c[2] = x[0] * x[0] * x[0] + x[1] * x[1] * x[1] + C<T>(1.0);
        return true;
      },
      {0, 1, 2, 3, 4}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs100() {
  auto nlp = Free({1.0, 2.0, 0.0, 4.0, 0.0, 1.0, 1.0});
  // The objective split in two terms over different subsets.
  nlp->AddObjectiveTerm<5>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T a = x[0] - C<T>(10.0), b = x[1] - C<T>(12.0),
                d = x[3] - C<T>(11.0);
        const T x3sq = x[2] * x[2], x5sq = x[4] * x[4];
        f[0] = a * a + C<T>(5.0) * b * b + x3sq * x3sq + C<T>(3.0) * d * d +
               C<T>(10.0) * x5sq * x5sq * x5sq;
        return true;
      },
      {0, 1, 2, 3, 4});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T x7sq = x[1] * x[1];
        f[0] = C<T>(7.0) * x[0] * x[0] + x7sq * x7sq - C<T>(4.0) * x[0] * x[1] -
               C<T>(10.0) * x[0] - C<T>(8.0) * x[1];
        return true;
      },
      {5, 6});
  nlp->AddConstraintBlock<5, 2>(
      "c12",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        const T x2sq = x[1] * x[1];
        c[0] = C<T>(127.0) - C<T>(2.0) * x[0] * x[0] - C<T>(3.0) * x2sq * x2sq -
               x[2] - C<T>(4.0) * x[3] * x[3] - C<T>(5.0) * x[4];
        c[1] = C<T>(282.0) - C<T>(7.0) * x[0] - C<T>(3.0) * x[1] -
               C<T>(10.0) * x[2] * x[2] - x[3] + x[4];
        return true;
      },
      {0, 1, 2, 3, 4}, {0.0, 0.0}, {kInf, kInf});
  nlp->AddConstraintBlock<5, 2>(
      "c34",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        // x = (x1, x2, x3, x6, x7)
        c[0] = C<T>(196.0) - C<T>(23.0) * x[0] - x[1] * x[1] -
               C<T>(6.0) * x[3] * x[3] + C<T>(8.0) * x[4];
        c[1] = C<T>(-4.0) * x[0] * x[0] - x[1] * x[1] +
               C<T>(3.0) * x[0] * x[1] - C<T>(2.0) * x[2] * x[2] -
               C<T>(5.0) * x[3] + C<T>(11.0) * x[4];
        return true;
      },
      {0, 1, 2, 5, 6}, {0.0, 0.0}, {kInf, kInf});
  nlp->Finalize();
  return nlp;
}

// HS106: 8 variables between 10 and 1e4, a linear objective, three linear
// inequalities with gradients of 0.0025 to 0.01 and three bilinear ones
// (problem Hs106Problem() below).
inline std::unique_ptr<AutoDiffNlp> Hs106() {
  auto nlp = WithVariables(
      {5000.0, 5000.0, 5000.0, 200.0, 350.0, 150.0, 225.0, 425.0},
      {100.0, 1000.0, 1000.0, 10.0, 10.0, 10.0, 10.0, 10.0},
      {10000.0, 10000.0, 10000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0});
  nlp->AddObjectiveTerm<3>(
      [](const auto* x, auto* f) {
        f[0] = x[0] + x[1] + x[2];
        return true;
      },
      {0, 1, 2});
  nlp->AddConstraintBlock<8, 6>(
      "c",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        c[0] = C<T>(1.0) - C<T>(0.0025) * (x[3] + x[5]);
        c[1] = C<T>(1.0) - C<T>(0.0025) * (x[4] + x[6] - x[3]);
        c[2] = C<T>(1.0) - C<T>(0.01) * (x[7] - x[4]);
        c[3] = x[0] * x[5] - C<T>(833.33252) * x[3] - C<T>(100.0) * x[0] +
               C<T>(83333.333);
        c[4] = x[1] * x[6] - C<T>(1250.0) * x[4] - x[1] * x[3] +
               C<T>(1250.0) * x[3];
        c[5] =
            x[2] * x[7] - C<T>(1250000.0) - x[2] * x[4] + C<T>(2500.0) * x[4];
        return true;
      },
      {0, 1, 2, 3, 4, 5, 6, 7}, std::vector<double>(6, 0.0),
      std::vector<double>(6, kInf));
  nlp->Finalize();
  return nlp;
}

// HS111: chemical equilibrium in log variables (HS112 with x = exp(y)):
// f = sum_j e^xj (c_j + x_j - log sum_k e^xk), three equalities in e^x.
// The species fractions at x* range from 7e-4 to 0.78 (x from -7.3 to
// -0.24): exponentials with gradients over three orders of magnitude.
// f* = -47.76109026 (Schittkowski 2009; the 1981 book prints -47.707579).
// The x* printed with HS111 (-3.201212, -1.912060, -0.2444413, -6.537489,
// ...) is not the minimizer that both the SQP and IPOPT reach (x4 =
// -6.561177 against -6.537489); the logarithms of HS112's printed x* are
// (to 1e-6): x* is taken from those, matched to 1e-5.
inline std::unique_ptr<AutoDiffNlp> Hs111() {
  auto nlp = WithVariables(std::vector<double>(10, -2.3),
                           std::vector<double>(10, -100.0),
                           std::vector<double>(10, 100.0));
  nlp->AddObjectiveTerm<10>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        using std::exp;
        using std::log;
        static constexpr double kC[10] = {-6.089,  -17.164, -34.054, -5.914,
                                          -24.721, -14.986, -24.1,   -10.708,
                                          -26.662, -22.179};
        T e[10];
        T sum = C<T>(0.0);
        for (int j = 0; j < 10; ++j) {
          e[j] = exp(x[j]);
          sum = sum + e[j];
        }
        const T log_sum = log(sum);
        T value = C<T>(0.0);
        for (int j = 0; j < 10; ++j) {
          value = value + e[j] * (C<T>(kC[j]) + x[j] - log_sum);
        }
        f[0] = value;
        return true;
      },
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  nlp->AddConstraintBlock<10, 3>(
      "balances",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        using std::exp;
        c[0] = exp(x[0]) + C<T>(2.0) * exp(x[1]) + C<T>(2.0) * exp(x[2]) +
               exp(x[5]) + exp(x[9]) - C<T>(2.0);
        c[1] = exp(x[3]) + C<T>(2.0) * exp(x[4]) + exp(x[5]) + exp(x[6]) -
               C<T>(1.0);
        c[2] = exp(x[2]) + exp(x[6]) + exp(x[7]) + C<T>(2.0) * exp(x[8]) +
               exp(x[9]) - C<T>(1.0);
        return true;
      },
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  nlp->Finalize();
  return nlp;
}

// HS114: the alkylation process (Bracken and McCormick): 10 variables from
// 1e-5 to 1.6e4, three equalities (one rational), eight inequalities that
// come in pairs bounding a quantity from both sides within a factor
// 1/0.99^2, a bilinear objective term; badly scaled. f* = -1768.80696 as
// printed; the printed x* (1698.096, 15818.73, 54.10228, 3031.226, 2000,
// 90.11537, 95, 10.49336, 1.561636, 153.53535) violates 1.22 x4 = x1 + x5
// by 2.8e-4 and differs from the point that both the SQP and IPOPT reach
// by up to 7e-6 relative (x3 = 54.10268): x* is that point (they agree to
// 4e-7), matched to 1e-5.
inline std::unique_ptr<AutoDiffNlp> Hs114() {
  auto nlp = WithVariables(
      {1745.0, 12000.0, 110.0, 3048.0, 1974.0, 89.2, 92.8, 8.0, 3.6, 145.0},
      {1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 85.0, 90.0, 3.0, 1.2, 145.0},
      {2000.0, 16000.0, 120.0, 5000.0, 2000.0, 93.0, 95.0, 12.0, 4.0, 162.0});
  nlp->AddObjectiveTerm<10>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = C<T>(5.04) * x[0] + C<T>(0.035) * x[1] + C<T>(10.0) * x[2] +
               C<T>(3.36) * x[4] - C<T>(0.063) * x[3] * x[6];
        return true;
      },
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
  nlp->AddConstraintBlock<10, 11>(
      "alkylation",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        const double a = 0.99, b = 0.9;
        const T g1 = C<T>(35.82) - C<T>(0.222) * x[9] - C<T>(b) * x[8];
        const T g2 = C<T>(-133.0) + C<T>(3.0) * x[6] - C<T>(a) * x[9];
        const T g5 = C<T>(1.12) * x[0] + C<T>(0.13167) * x[0] * x[7] -
                     C<T>(0.00667) * x[0] * x[7] * x[7] - C<T>(a) * x[3];
        const T g6 = C<T>(57.425) + C<T>(1.098) * x[7] -
                     C<T>(0.038) * x[7] * x[7] + C<T>(0.325) * x[5] -
                     C<T>(a) * x[6];
        c[0] = g1;
        c[1] = g2;
        c[2] = -g1 + C<T>(1.0 / b - b) * x[8];
        c[3] = -g2 + C<T>(1.0 / a - a) * x[9];
        c[4] = g5;
        c[5] = g6;
        c[6] = -g5 + C<T>(1.0 / a - a) * x[3];
        c[7] = -g6 + C<T>(1.0 / a - a) * x[6];
        c[8] = C<T>(1.22) * x[3] - x[0] - x[4];
        // Quotients as products with a reciprocal: ceres::Jet divides so,
        // and the rows' cancellation would show the rounding difference
        // between the Jet's value and the double evaluation.
        c[9] = C<T>(98000.0) * x[2] *
                   (C<T>(1.0) / (x[3] * x[8] + C<T>(1000.0) * x[2])) -
               x[5];
        c[10] = (x[1] + x[4]) * (C<T>(1.0) / x[0]) - x[7];
        return true;
      },
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, std::vector<double>(11, 0.0),
      {kInf, kInf, kInf, kInf, kInf, kInf, kInf, kInf, 0.0, 0.0, 0.0});
  nlp->Finalize();
  return nlp;
}

// HS116: 13 variables between 1e-4 and 1e3, a linear objective, fifteen
// inequalities, most of them bilinear (problem Hs116Problem() below).
inline std::unique_ptr<AutoDiffNlp> Hs116() {
  auto nlp = WithVariables(
      {0.5, 0.8, 0.9, 0.1, 0.14, 0.5, 489.0, 80.0, 650.0, 450.0, 150.0, 150.0,
       150.0},
      {0.1, 0.1, 0.1, 1e-4, 0.1, 0.1, 0.1, 0.1, 500.0, 0.1, 1.0, 1e-4, 1e-4},
      {1.0, 1.0, 1.0, 0.1, 0.9, 0.9, 1000.0, 1000.0, 1000.0, 500.0, 150.0,
       150.0, 150.0});
  nlp->AddObjectiveTerm<3>(
      [](const auto* x, auto* f) {
        f[0] = x[0] + x[1] + x[2];
        return true;
      },
      {10, 11, 12});
  nlp->AddConstraintBlock<13, 15>(
      "c",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        const T a = C<T>(0.002), b = C<T>(1.262626), e = C<T>(1.231059),
                p = C<T>(0.03475), q = C<T>(0.975), r = C<T>(0.00975);
        c[0] = x[2] - x[1];
        c[1] = x[1] - x[0];
        c[2] = C<T>(1.0) - a * x[6] + a * x[7];
        c[3] = x[10] + x[11] + x[12] - C<T>(50.0);
        c[4] = x[12] - b * x[9] + e * x[2] * x[9];
        c[5] = x[4] - p * x[1] - q * x[1] * x[4] + r * x[1] * x[1];
        c[6] = x[5] - p * x[2] - q * x[2] * x[5] + r * x[2] * x[2];
        c[7] = x[3] - p * x[0] - q * x[0] * x[3] + r * x[0] * x[0];
        c[8] = x[11] - b * x[8] + e * x[1] * x[8];
        c[9] = x[10] - b * x[7] + e * x[0] * x[7];
        c[10] = x[4] * x[6] - x[0] * x[7] - x[3] * x[6] + x[3] * x[7];
        c[11] = C<T>(1.0) -
                a * (x[1] * x[8] + x[4] * x[7] - x[0] * x[7] - x[5] * x[8]) -
                x[4] - x[5];
        c[12] = x[1] * x[8] - x[2] * x[9] - x[5] * x[8] - C<T>(500.0) * x[1] +
                C<T>(500.0) * x[5] + x[1] * x[9];
        c[13] = x[1] - C<T>(0.9) - a * (x[1] * x[9] - x[2] * x[9]);
        c[14] = C<T>(250.0) - x[10] - x[11] - x[12];
        return true;
      },
      {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}, std::vector<double>(15, 0.0),
      std::vector<double>(15, kInf));
  nlp->Finalize();
  return nlp;
}
// ---- Least-squares forms ----------------------------------------------------
//
// Hock-Schittkowski problems whose objective is a sum of squares, written
// with AddResidualTerm as f = 1/2 ||r||^2 with r = sqrt(2) (the squared
// bases), so that f is the published objective and x*, f* the published
// optimum. Zero residual at x* (HS001, HS006, HS028, HS048, HS051), linear
// residuals with a nonzero optimum (HS014, HS042), a residual that is
// linear where it is nonzero at x* (HS027), and curved residuals nonzero at
// x* (HS079: Gauss-Newton converges only linearly there).

constexpr double kSqrt2 = 1.4142135623730951;

// r = sqrt(2) (u0 - target).
struct ScaledOffset {
  double target = 0.0;
  template <class T>
  bool operator()(const T* u, T* r) const {
    r[0] = C<T>(kSqrt2) * (u[0] - C<T>(target));
    return true;
  }
};
// r = sqrt(2) (u0 - u1).
struct ScaledDifference {
  template <class T>
  bool operator()(const T* u, T* r) const {
    r[0] = C<T>(kSqrt2) * (u[0] - u[1]);
    return true;
  }
};
// r = sqrt(2) (u0 - u1)^2: a quartic term (u0 - u1)^4 of f.
struct ScaledSquaredDifference {
  template <class T>
  bool operator()(const T* u, T* r) const {
    const T d = u[0] - u[1];
    r[0] = C<T>(kSqrt2) * d * d;
    return true;
  }
};

inline std::unique_ptr<AutoDiffNlp> Hs001LeastSquares() {
  auto nlp = WithVariables({-2.0, 1.0}, {-kInf, -1.5}, {kInf, kInf});
  nlp->AddResidualTerm<2, 2>(
      [](const auto* x, auto* r) {
        using T = ScalarOf<decltype(x)>;
        r[0] = C<T>(10.0 * kSqrt2) * (x[1] - x[0] * x[0]);
        r[1] = C<T>(kSqrt2) * (C<T>(1.0) - x[0]);
        return true;
      },
      {0, 1});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs006LeastSquares() {
  auto nlp = Free({-1.2, 1.0});
  nlp->AddResidualTerm<1, 1>(ScaledOffset{1.0}, {0});
  nlp->AddConstraintBlock<2, 1>("parabola",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = C<T>(10.0) * (x[1] - x[0] * x[0]);
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs014LeastSquares() {
  auto nlp = Free({2.0, 2.0});
  nlp->AddResidualTerm<1, 1>(ScaledOffset{2.0}, {0});
  nlp->AddResidualTerm<1, 1>(ScaledOffset{1.0}, {1});
  nlp->AddConstraintBlock<2, 2>("line_and_ellipse",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] - C<T>(2.0) * x[1] + C<T>(1.0);
                                  c[1] = C<T>(-0.25) * x[0] * x[0] -
                                         x[1] * x[1] + C<T>(1.0);
                                  return true;
                                },
                                {0, 1}, {0.0, 0.0}, {0.0, kInf});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs027LeastSquares() {
  auto nlp = Free({2.0, 2.0, 2.0});
  nlp->AddResidualTerm<2, 2>(
      [](const auto* x, auto* r) {
        using T = ScalarOf<decltype(x)>;
        r[0] = C<T>(0.1 * kSqrt2) * (x[0] - C<T>(1.0));
        r[1] = C<T>(kSqrt2) * (x[1] - x[0] * x[0]);
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("curve",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] + x[1] * x[1] + C<T>(1.0);
                                  return true;
                                },
                                {0, 2}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs028LeastSquares() {
  auto nlp = Free({-4.0, 1.0, 1.0});
  nlp->AddResidualTerm<3, 2>(
      [](const auto* x, auto* r) {
        using T = ScalarOf<decltype(x)>;
        r[0] = C<T>(kSqrt2) * (x[0] + x[1]);
        r[1] = C<T>(kSqrt2) * (x[1] + x[2]);
        return true;
      },
      {0, 1, 2});
  nlp->AddConstraintBlock<3, 1>("linear",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] + C<T>(2.0) * x[1] +
                                         C<T>(3.0) * x[2] - C<T>(1.0);
                                  return true;
                                },
                                {0, 1, 2}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs042LeastSquares() {
  auto nlp = Free({1.0, 1.0, 1.0, 1.0});
  nlp->AddResidualTerm<4, 4>(
      [](const auto* x, auto* r) {
        using T = ScalarOf<decltype(x)>;
        for (int i = 0; i < 4; ++i) {
          r[i] = C<T>(kSqrt2) * (x[i] - C<T>(i + 1.0));
        }
        return true;
      },
      {0, 1, 2, 3});
  nlp->AddConstraintBlock<3, 2>("line_and_circle",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] - C<T>(2.0);
                                  c[1] = x[1] * x[1] + x[2] * x[2] - C<T>(2.0);
                                  return true;
                                },
                                {0, 2, 3}, {0.0, 0.0}, {0.0, 0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs048LeastSquares() {
  auto nlp = Free({3.0, 5.0, -3.0, 2.0, -2.0});
  nlp->AddResidualTerm<1, 1>(ScaledOffset{1.0}, {0});
  nlp->AddResidualTerm<2, 1>(ScaledDifference(), {1, 2});
  nlp->AddResidualTerm<2, 1>(ScaledDifference(), {3, 4});
  nlp->AddConstraintBlock<5, 2>(
      "linear",
      [](const auto* x, auto* c) {
        using T = ScalarOf<decltype(x)>;
        c[0] = x[0] + x[1] + x[2] + x[3] + x[4] - C<T>(5.0);
        c[1] = x[2] - C<T>(2.0) * (x[3] + x[4]) + C<T>(3.0);
        return true;
      },
      {0, 1, 2, 3, 4}, {0.0, 0.0}, {0.0, 0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs051LeastSquares() {
  auto nlp = Free({2.5, 0.5, 2.0, -1.0, 0.5});
  nlp->AddResidualTerm<2, 1>(ScaledDifference(), {0, 1});
  nlp->AddResidualTerm<2, 1>(
      [](const auto* x, auto* r) {
        using T = ScalarOf<decltype(x)>;
        r[0] = C<T>(kSqrt2) * (x[0] + x[1] - C<T>(2.0));
        return true;
      },
      {1, 2});
  // One term over two variables with two residuals, one input repeated.
  nlp->AddResidualTerm<3, 2>(
      [](const auto* x, auto* r) {
        using T = ScalarOf<decltype(x)>;
        r[0] = C<T>(kSqrt2) * (x[0] - C<T>(1.0));
        r[1] = C<T>(0.5 * kSqrt2) * (x[1] + x[2] - C<T>(2.0));
        return true;
      },
      {3, 4, 4});
  nlp->AddConstraintBlock<2, 1>("row1",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] + C<T>(3.0) * x[1] - C<T>(4.0);
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->AddConstraintBlock<3, 1>("row2",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] + x[1] - C<T>(2.0) * x[2];
                                  return true;
                                },
                                {2, 3, 4}, {0.0}, {0.0});
  nlp->AddConstraintBlock<2, 1>("row3",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] - x[1];
                                  return true;
                                },
                                {1, 4}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline std::unique_ptr<AutoDiffNlp> Hs079LeastSquares() {
  auto nlp = Free({2.0, 2.0, 2.0, 2.0, 2.0});
  nlp->AddResidualTerm<1, 1>(ScaledOffset{1.0}, {0});
  nlp->AddResidualTerm<2, 1>(ScaledDifference(), {0, 1});
  nlp->AddResidualTerm<2, 1>(ScaledDifference(), {1, 2});
  nlp->AddResidualTerm<2, 1>(ScaledSquaredDifference(), {2, 3});
  nlp->AddResidualTerm<2, 1>(ScaledSquaredDifference(), {3, 4});
  AddHs079Constraints(nlp.get());
  nlp->Finalize();
  return nlp;
}

// ---- Degenerate cases of issue 4 --------------------------------------------

// Four equalities of rank two, consistent: min |x|^2 over x in R^5 s.t.
//   s(x) = 5, 2 s(x) = 10, s(x)^2 = 25 (all one constraint), x1 - x2 = 1,
// with s(x) = x1 + ... + x5. The Jacobian has rank two at every point (the
// gradient of s^2 is 2 s times that of s). Five variables, so that no solver
// treats it as a square system. Solution (1.5, 0.5, 1, 1, 1), f = 5.5.
inline std::unique_ptr<AutoDiffNlp> DependentEqualities() {
  auto nlp = Free({3.0, -1.0, 0.5, 2.0, 0.0});
  nlp->AddObjectiveTerm<5>(
      [](const auto* x, auto* f) {
        f[0] =
            x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + x[4] * x[4];
        return true;
      },
      {0, 1, 2, 3, 4});
  nlp->AddConstraintBlock<5, 3>("redundant",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  const T s = x[0] + x[1] + x[2] + x[3] + x[4];
                                  c[0] = s - C<T>(5.0);
                                  c[1] = C<T>(2.0) * s - C<T>(10.0);
                                  c[2] = s * s - C<T>(25.0);
                                  return true;
                                },
                                {0, 1, 2, 3, 4}, {0.0, 0.0, 0.0},
                                {0.0, 0.0, 0.0});
  nlp->AddConstraintBlock<2, 1>("difference",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  c[0] = x[0] - x[1] - C<T>(1.0);
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

// An MPCC: min (x1 - 1)^2 + (x2 + 1)^2 s.t. x1 x2 = 0, x >= 0. The unique
// solution (1, 0) has the active gradients (0, 1) of x1 x2 and of x2 >= 0:
// linearly dependent, so neither LICQ nor MFCQ holds.
inline std::unique_ptr<AutoDiffNlp> Complementarity() {
  auto nlp = WithVariables({1.0, 1.0}, {0.0, 0.0}, {kInf, kInf});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] = (x[0] - C<T>(1.0)) * (x[0] - C<T>(1.0)) +
               (x[1] + C<T>(1.0)) * (x[1] + C<T>(1.0));
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("complementarity",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] * x[1];
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

// Two disjoint unit discs centred at (0, 0) and (3, 0): no feasible point.
// The constraint violation (l1 or l2) is stationary at (1.5, 0).
inline std::unique_ptr<AutoDiffNlp> Infeasible() {
  auto nlp = Free({0.5, 0.5});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        f[0] = x[0] * x[0] + x[1] * x[1];
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 2>("discs",
                                [](const auto* x, auto* c) {
                                  using T = ScalarOf<decltype(x)>;
                                  const T d = x[0] - C<T>(3.0);
                                  c[0] = x[0] * x[0] + x[1] * x[1];
                                  c[1] = d * d + x[1] * x[1];
                                  return true;
                                },
                                {0, 1}, {-kInf, -kInf}, {1.0, 1.0});
  nlp->Finalize();
  return nlp;
}

// min x1 - log(x1) + (x2 - 1)^2 s.t. x1^2 + x2^2 <= 10, with no bound on
// x1: the objective cannot be evaluated for x1 <= 0 (returns false). From
// (3, 0) the full Newton step in x1 is -6, to x1 = -3: a solver must
// backtrack. Solution (1, 1), f = 1, the constraint inactive.
inline std::unique_ptr<AutoDiffNlp> NanObjective() {
  auto nlp = Free({3.0, 0.0});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        using std::log;
        if (!(x[0] > C<T>(0.0))) return false;
        f[0] = x[0] - log(x[0]) + (x[1] - C<T>(1.0)) * (x[1] - C<T>(1.0));
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("disc",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] * x[0] + x[1] * x[1];
                                  return true;
                                },
                                {0, 1}, {-kInf}, {10.0});
  nlp->Finalize();
  return nlp;
}

// min -x1 - x2 s.t. x1 = x2, x1 >= 0: unbounded below along x1 = x2 -> inf.
inline std::unique_ptr<AutoDiffNlp> Unbounded() {
  auto nlp = WithVariables({1.0, 1.0}, {0.0, -kInf}, {kInf, kInf});
  nlp->AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        f[0] = -x[0] - x[1];
        return true;
      },
      {0, 1});
  nlp->AddConstraintBlock<2, 1>("diagonal",
                                [](const auto* x, auto* c) {
                                  c[0] = x[0] - x[1];
                                  return true;
                                },
                                {0, 1}, {0.0}, {0.0});
  nlp->Finalize();
  return nlp;
}

inline TestProblem Optimum(std::string name,
                           std::function<std::unique_ptr<AutoDiffNlp>()> make,
                           std::vector<double> x_star, double f_star,
                           std::string note) {
  TestProblem problem;
  problem.name = std::move(name);
  problem.make = std::move(make);
  problem.x_star = std::move(x_star);
  problem.f_star = f_star;
  problem.note = std::move(note);
  return problem;
}

inline std::vector<TestProblem> MakeAllProblems() {
  const double sqrt3 = std::sqrt(3.0), sqrt7 = std::sqrt(7.0);
  const std::vector<double> hs011 = Hs011Solution();
  const double hs011_f =
      (hs011[0] - 5.0) * (hs011[0] - 5.0) + hs011[1] * hs011[1] - 25.0;
  std::vector<TestProblem> all = {
      Optimum("hs001", Hs001, {1.0, 1.0}, 0.0,
              "Rosenbrock with a bound x2 >= -1.5; no constraints"),
      Optimum("hs006", Hs006, {1.0, 1.0}, 0.0, "one nonlinear equality"),
      Optimum("hs007", Hs007, {0.0, sqrt3}, -sqrt3, "one nonlinear equality"),
      Optimum("hs010", Hs010, {0.0, 1.0}, -1.0,
              "far start (-10, 10), one active inequality"),
      Optimum("hs011", Hs011, hs011, hs011_f,
              "x* from the cubic 2 x1^3 + x1 - 5 = 0 on x2 = x1^2"),
      Optimum("hs012", Hs012, {2.0, 3.0}, -30.0, "one active inequality"),
      Optimum("hs013", Hs013, {1.0, 0.0}, 1.0,
              "degenerate: the cusp (1 - x1)^3 >= x2 meets x2 >= 0 at x*, no "
              "constraint qualification holds; the start violates the "
              "bounds; a violation eps moves x* by eps^(1/3): tolerance "
              "1e-2"),
      Optimum("hs014", Hs014, {0.5 * (sqrt7 - 1.0), 0.25 * (sqrt7 + 1.0)},
              9.0 - 23.0 * sqrt7 / 8.0, "an equality and an inequality"),
      Optimum("hs015", Hs015, {0.5, 2.0}, 306.5,
              "Rosenbrock at a vertex of x1 x2 >= 1 and x1 <= 0.5; the "
              "start violates the hyperbola"),
      Optimum("hs018", Hs018, {std::sqrt(250.0), std::sqrt(2.5)}, 5.0,
              "two nonconvex inequalities, both violated at the start"),
      Optimum("hs021", Hs021, {2.0, 0.0}, -99.96,
              "active bound, start outside the bounds"),
      Optimum("hs023", Hs023, {1.0, 1.0}, 2.0,
              "five inequalities, three nonconvex; infeasible start"),
      Optimum("hs026", Hs026, {1.0, 1.0, 1.0}, 0.0,
              "nonlinear equality, quartic objective; singular reduced "
              "Hessian at x*: x only to about f^(1/4), tolerance 1e-3"),
      Optimum("hs028", Hs028, {0.5, -0.5, 0.5}, 0.0, "linear equality"),
      Optimum("hs032", Hs032, {0.0, 0.0, 1.0}, 1.0,
              "cubic inequality and a simplex; x1 >= 0 weakly active at x* "
              "(zero multiplier): tolerance 1e-4"),
      Optimum("hs034", Hs034, {std::log(std::log(10.0)), std::log(10.0), 10.0},
              -std::log(std::log(10.0)), "nested exponential inequalities"),
      Optimum("hs035", Hs035, {4.0 / 3.0, 7.0 / 9.0, 4.0 / 9.0}, 1.0 / 9.0,
              "convex QP with bounds"),
      Optimum("hs039", Hs039, {1.0, 1.0, 0.0, 0.0}, -1.0,
              "two equalities over overlapping variable subsets"),
      Optimum("hs040", Hs040,
              {std::pow(2.0, -1.0 / 3.0), std::pow(2.0, -0.5),
               std::pow(2.0, -11.0 / 12.0), std::pow(2.0, -0.25)},
              -0.25, "three equalities; one block repeats an input"),
      Optimum("hs043", Hs043, {0.0, 1.0, 2.0, -1.0}, -44.0,
              "Rosen-Suzuki, three inequalities"),
      Optimum("hs046", Hs046, {1.0, 1.0, 1.0, 1.0, 1.0}, 0.0,
              "two nonlinear equalities; singular reduced Hessian at x*: x "
              "only to about f^(1/6), tolerance 1e-2"),
      Optimum("hs048", Hs048, {1.0, 1.0, 1.0, 1.0, 1.0}, 0.0,
              "linear equalities, objective in three terms"),
      Optimum("hs051", Hs051, {1.0, 1.0, 1.0, 1.0, 1.0}, 0.0,
              "sparse linear equalities, objective in four terms"),
      Optimum("hs060", Hs060, {1.104859024, 1.196674194, 1.535262257},
              0.03256820025, "one quartic equality within bounds"),
      Optimum("hs065", Hs065, {3.650461821, 3.650461821, 4.6204170507},
              0.9535288567, "start outside the bounds; a sphere inequality"),
      Optimum("hs066", Hs066, {0.1841264879, 1.202167873, 3.327322322},
              0.5181632741, "nested exponential inequalities, both active"),
      Optimum("hs071", Hs071, {1.0, 4.74299963, 3.82114998, 1.37940829},
              17.0140173, "the IPOPT tutorial problem"),
      Optimum("hs072", Hs072, {193.4071, 179.5475, 185.0186, 168.7062},
              727.67937,
              "badly scaled reciprocal inequalities, start far infeasible; "
              "seven-digit x*"),
      Optimum("hs076", Hs076, {3.0 / 11.0, 23.0 / 11.0, 0.0, 6.0 / 11.0},
              -103.0 / 22.0, "QP with linear inequalities and bounds"),
      Optimum("hs077", Hs077,
              {1.166172, 1.182111, 1.380257, 1.506036, 0.6109203}, 0.24150513,
              "two nonlinear equalities, 7-digit literature values"),
      Optimum("hs078", Hs078,
              {-1.717142, 1.595708, 1.827248, -0.7636429, -0.7636435},
              -2.91970041,
              "three nonlinear equalities; the published x* is accurate to "
              "about 2e-6 only (its x4 and x5 differ by 6e-7 although the "
              "problem is symmetric in them): tolerance 1e-5"),
      Optimum("hs079", Hs079,
              {1.191127, 1.362603, 1.472818, 1.635017, 1.679081}, 0.0787768209,
              "three nonlinear equalities over variable subsets"),
      Optimum("hs080", Hs080,
              {-1.717142, 1.595708, 1.827248, -0.7636429, -0.7636435},
              0.0539498478,
              "HS078's equalities with an exponential objective and bounds; "
              "HS078's x*, accurate to about 2e-6: tolerance 1e-5"),
      Optimum("hs100", Hs100,
              {2.330499, 1.951372, -0.4775414, 4.365726, -0.6244870, 1.038131,
               1.594227},
              680.6300573, "four nonlinear inequalities, 7 variables"),
      Optimum("hs111", Hs111,
              {std::log(0.0406681), std::log(0.14773), std::log(0.783153),
               std::log(0.00141422), std::log(0.485247), std::log(0.000693175),
               std::log(0.0273993), std::log(0.0179473), std::log(0.0373144),
               std::log(0.0968713)},
              -47.76109026,
              "chemical equilibrium in log variables: exponentials in the "
              "objective and the three equalities; x* from HS112's "
              "six-digit x*"),
      Optimum("hs114", Hs114,
              {1698.094765, 15818.61492, 54.10268233, 3031.225217, 2000.0,
               90.1154222, 95.0, 10.49329831, 1.561636364, 153.5353535},
              -1768.80696,
              "alkylation process: badly scaled, a rational equality, "
              "paired inequalities; x* as reached (the printed one is "
              "infeasible by 3e-4)"),
      Optimum("dependent_equalities", DependentEqualities,
              {1.5, 0.5, 1.0, 1.0, 1.0}, 5.5,
              "degenerate: four consistent equalities of rank two"),
      Optimum("complementarity", Complementarity, {1.0, 0.0}, 1.0,
              "degenerate: MPCC x1 x2 = 0, x >= 0; no LICQ/MFCQ at x*"),
      Optimum("nan_objective", NanObjective, {1.0, 1.0}, 1.0,
              "objective returns false for x1 <= 0, hit by the first full "
              "step"),
  };
  for (TestProblem& problem : all) {
    if (problem.name == "hs013" || problem.name == "dependent_equalities" ||
        problem.name == "complementarity") {
      problem.degenerate = true;
    }
    if (problem.name == "hs078" || problem.name == "hs080") {
      problem.tolerance = 1e-5;
    }
    if (problem.name == "hs026") problem.tolerance = 1e-3;
    if (problem.name == "hs046") problem.tolerance = 1e-2;
    // x1 >= 0 is active at x* with a zero multiplier (no strict
    // complementarity): IPOPT stops at x1 = 2e-5, f 2e-8 above f*.
    if (problem.name == "hs032") problem.tolerance = 1e-4;
    // Seven printed digits; IPOPT's point (inside its relaxed bounds and
    // rows, gradients of 1e-4) differs from them by 4e-6 relative.
    if (problem.name == "hs072") problem.tolerance = 1e-5;
    if (problem.name == "hs111") problem.tolerance = 1e-5;
    if (problem.name == "hs114") problem.tolerance = 1e-5;
    // At the cusp a violation eps of x2 >= 0 (IPOPT relaxes bounds by 1e-8)
    // admits x1 - 1 ~ eps^(1/3), about 2e-3, and f lower by as much.
    if (problem.name == "hs013") problem.tolerance = 1e-2;
  }

  TestProblem infeasible = Optimum(
      "infeasible", Infeasible, {1.5, 0.0}, 2.25,
      "two disjoint discs; x* is the stationary point of the violation");
  infeasible.outcome = Outcome::kLocallyInfeasible;
  all.push_back(infeasible);

  TestProblem unbounded =
      Optimum("unbounded", Unbounded, {}, -kInf,
              "linear objective unbounded below along x1 = x2");
  unbounded.outcome = Outcome::kUnbounded;
  all.push_back(unbounded);
  return all;
}

inline std::vector<TestProblem> MakeLeastSquaresProblems() {
  const double sqrt2 = std::sqrt(2.0), sqrt7 = std::sqrt(7.0);
  return {
      Optimum("hs001_ls", Hs001LeastSquares, {1.0, 1.0}, 0.0,
              "Rosenbrock as two residuals; zero residual at x*"),
      Optimum("hs006_ls", Hs006LeastSquares, {1.0, 1.0}, 0.0,
              "one residual, one nonlinear equality: the constraint "
              "curvature is all the curvature there is"),
      Optimum("hs014_ls", Hs014LeastSquares,
              {0.5 * (sqrt7 - 1.0), 0.25 * (sqrt7 + 1.0)},
              9.0 - 23.0 * sqrt7 / 8.0,
              "linear residuals, nonzero at x*; an equality and an active "
              "inequality"),
      Optimum("hs027_ls", Hs027LeastSquares, {-1.0, 1.0, 0.0}, 0.04,
              "f* = 0.04 from the linear residual; the curved one is zero"),
      Optimum("hs028_ls", Hs028LeastSquares, {0.5, -0.5, 0.5}, 0.0,
              "linear residuals and equality"),
      Optimum("hs042_ls", Hs042LeastSquares,
              {2.0, 2.0, 0.6 * sqrt2, 0.8 * sqrt2}, 28.0 - 10.0 * sqrt2,
              "linear residuals, nonzero at x*; a circle equality"),
      Optimum("hs048_ls", Hs048LeastSquares, {1.0, 1.0, 1.0, 1.0, 1.0}, 0.0,
              "three residual terms, linear equalities"),
      Optimum("hs051_ls", Hs051LeastSquares, {1.0, 1.0, 1.0, 1.0, 1.0}, 0.0,
              "sparse residual terms, one repeating an input"),
      Optimum("hs079_ls", Hs079LeastSquares,
              {1.191127, 1.362603, 1.472818, 1.635017, 1.679081}, 0.0787768209,
              "curved residuals nonzero at x* (linear convergence), 7-digit "
              "literature values"),
  };
}

}  // namespace internal

// The least-squares forms (f = 1/2 ||r||^2 through AddResidualTerm), for
// the Gauss-Newton Hessian, in a fixed order.
inline const std::vector<TestProblem>& LeastSquaresProblems() {
  static const std::vector<TestProblem> all =
      internal::MakeLeastSquaresProblems();
  return all;
}

// Every problem, in a fixed order.
inline const std::vector<TestProblem>& AllProblems() {
  static const std::vector<TestProblem> all = internal::MakeAllProblems();
  return all;
}

// The problems with Outcome::kOptimum.
inline std::vector<TestProblem> OptimumProblems() {
  std::vector<TestProblem> result;
  for (const TestProblem& problem : AllProblems()) {
    if (problem.outcome == Outcome::kOptimum) result.push_back(problem);
  }
  return result;
}

// Empty when x and f agree with the problem's x*, f* to `tolerance`
// (relative to max(1, |value|), entry by entry; by default the problem's
// own tolerance); otherwise what differs.
inline std::string OptimumMismatch(const TestProblem& problem,
                                   const std::vector<double>& x, double f,
                                   double tolerance = -1.0) {
  if (tolerance < 0.0) tolerance = problem.tolerance;
  if (x.size() != problem.x_star.size()) {
    return "x has " + std::to_string(x.size()) + " entries, x* " +
           std::to_string(problem.x_star.size());
  }
  std::string why;
  for (size_t j = 0; j < x.size(); ++j) {
    const double target = problem.x_star[j];
    if (!(std::abs(x[j] - target) <=
          tolerance * std::max(1.0, std::abs(target)))) {
      why += "x[" + std::to_string(j) + "] = " + internal::Num(x[j]) +
             ", x* = " + internal::Num(target) + "; ";
    }
  }
  if (!(std::abs(f - problem.f_star) <=
        tolerance * std::max(1.0, std::abs(problem.f_star)))) {
    why +=
        "f = " + internal::Num(f) + ", f* = " + internal::Num(problem.f_star);
  }
  return why;
}

// min 1/2 r^2, r = x, x in [-10, 10] from 3, as a least-squares objective
// whose residual throws "model exploded" for x > 0: a user's model failing
// where Gauss-Newton first checks it.
inline std::unique_ptr<AutoDiffNlp> ThrowingResidual() {
  auto nlp = std::make_unique<AutoDiffNlp>();
  nlp->AddVariables(1, -10.0, 10.0, 3.0);
  nlp->AddResidualTerm<1, 1>(
      [](const auto* x, auto* r) {
        if (x[0] > 0.0) throw std::runtime_error("model exploded");
        r[0] = x[0];
        return true;
      },
      {0});
  return nlp;
}

// HS016, not in AllProblems(): a local method may stop at either local
// minimizer. The SQP moves the start (-2, 1) onto the box (x1 = -0.5) and
// slides to the corner (-0.5, 1/sqrt(2)) where x1 + x2^2 >= 0 is active, a
// strict local minimizer, f = 100 (1/sqrt(2) - 1/4)^2 + 9/4; IPOPT, started
// inside the box, reaches the published x* = (0.5, 0.25), f* = 0.25.
inline TestProblem Hs016Problem() {
  return internal::Optimum(
      "hs016", internal::Hs016, {0.5, 0.25}, 0.25,
      "Rosenbrock with two parabolic inequalities; the start violates a "
      "bound, and a second local minimizer lies at a corner");
}

// HS106, badly scaled, and not in AllProblems(): from the default initial
// penalty the SQP solves it only by its restart at the maximal penalty
// (docs/solver.md, section 5). f* = 7049.24802 (Schittkowski 2009; the 1981
// book prints 7049.330923); the x* printed with it differs from the point that
// both the SQP and IPOPT reach (x3 = 5109.9707 against 5110.071) by up to 2e-5
// relative: matched to 1e-4.
inline TestProblem Hs106Problem() {
  TestProblem problem = internal::Optimum(
      "hs106", internal::Hs106,
      {579.3167, 1359.943, 5110.071, 182.0174, 295.5985, 217.9799, 286.4162,
       395.5979},
      7049.24802,
      "badly scaled: variables from 10 to 1e4, linear rows with gradients "
      "of 0.0025, bilinear rows, linear objective");
  problem.tolerance = 1e-4;
  return problem;
}

// HS116, badly scaled, and not in AllProblems(): the published x* differs
// from the point that both the SQP and IPOPT reach by up to 5e-5 relative
// (x11 = 20.23309 against 20.23413), where f* = 97.5875096 (Schittkowski
// 2009; the 1981 book prints 97.588409) holds to 1e-9: x* is matched to
// 1e-4 only, f* to 1e-6 by the test.
inline TestProblem Hs116Problem() {
  TestProblem problem = internal::Optimum(
      "hs116", internal::Hs116,
      {0.8037703, 0.8999860, 0.9709724, 0.09999952, 0.1908154, 0.4605717,
       574.0803, 74.08043, 500.0162, 0.1, 20.23413, 77.34755, 0.00673039},
      97.5875096,
      "badly scaled: variables from 1e-4 to 1e3, bilinear inequalities, "
      "linear objective; seven-digit x*");
  problem.tolerance = 1e-4;
  return problem;
}

// The problem named `name`; aborts the test program (a typo in a test) when
// there is none.
inline const TestProblem& ProblemNamed(const std::string& name) {
  for (const TestProblem& problem : AllProblems()) {
    if (problem.name == name) return problem;
  }
  std::abort();
}

}  // namespace hs
}  // namespace walkopt

#endif  // WALKOPT_TESTS_HOCK_SCHITTKOWSKI_H_
