// The SQP solver on the shared Hock-Schittkowski table (known optima from
// the literature) and on the degenerate, infeasible, NaN and unbounded
// cases of issue 4.
#include "walkopt/sqp_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cycling_qp.h"
#include "hock_schittkowski.h"
#include "walkopt/autodiff_nlp.h"

namespace walkopt {
namespace {

SqpSolver::Options OptionsWith(HessianApproximation hessian) {
  SqpSolver::Options options;
  options.hessian = hessian;
  options.max_iterations = 500;
  return options;
}

// The iterations' counts include the line search's second-order
// corrections.
void ExpectFactorizationsAddUp(const SolverSummary& summary) {
  int sum = 0;
  for (const IterationSummary& it : summary.iterations) {
    sum += it.factorizations;
  }
  EXPECT_EQ(sum, summary.num_factorizations);
}

void ExpectOptimum(const hs::TestProblem& problem,
                   const SolverSummary& summary) {
  // Iteration and factorization counts in the XML report, for comparisons.
  ::testing::Test::RecordProperty("iterations", summary.num_iterations);
  ::testing::Test::RecordProperty("factorizations", summary.num_factorizations);
  ASSERT_TRUE(IsSuccess(summary.termination_type))
      << TerminationTypeToString(summary.termination_type) << ": "
      << summary.message;
  ASSERT_EQ(summary.x.size(), problem.x_star.size());
  // 1e-6 but where the problem's note says why its x* allows no better.
  const double tolerance = std::max(1e-6, problem.tolerance);
  for (size_t j = 0; j < problem.x_star.size(); ++j) {
    EXPECT_NEAR(summary.x[j], problem.x_star[j],
                tolerance * (1.0 + std::abs(problem.x_star[j])))
        << "x[" << j << "]";
  }
  EXPECT_NEAR(summary.objective, problem.f_star,
              tolerance * (1.0 + std::abs(problem.f_star)));
  EXPECT_LE(summary.max_constraint_violation, 1e-6);
  ExpectFactorizationsAddUp(summary);
}

class SqpOnTable : public ::testing::TestWithParam<hs::TestProblem> {
 protected:
  // Solves the parameter problem with `options`, its log kept for a failure.
  void ExpectKnownOptimum(SqpSolver::Options options) {
    const hs::TestProblem& problem = GetParam();
    auto nlp = problem.make();
    std::ostringstream log;
    options.log = &log;
    SolverSummary summary;
    SqpSolver(options).Solve(nlp.get(), WarmStart(), &summary);
    SCOPED_TRACE(log.str());
    ExpectOptimum(problem, summary);
  }
};

TEST_P(SqpOnTable, ExactHessianReachesTheKnownOptimum) {
  ExpectKnownOptimum(OptionsWith(HessianApproximation::kExact));
}

// Inexact QPs far from the solution: the same optimum.
TEST_P(SqpOnTable, InexactQpsReachTheKnownOptimum) {
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  options.qp_tolerance_forcing = 1e-6;
  ExpectKnownOptimum(options);
}

TEST_P(SqpOnTable, QuasiNewtonReachesTheKnownOptimum) {
  if (!GetParam().quasi_newton) return;
  ExpectKnownOptimum(OptionsWith(HessianApproximation::kQuasiNewton));
}

SolverSummary SolveNamed(const std::string& name, SqpSolver::Options options,
                         const WarmStart& start = WarmStart()) {
  auto nlp = hs::ProblemNamed(name).make();
  // SQP_TEST_VERBOSE=1 prints the iteration logs when debugging a failure.
  if (std::getenv("SQP_TEST_VERBOSE") != nullptr) options.verbose = true;
  SolverSummary summary;
  SqpSolver(options).Solve(nlp.get(), start, &summary);
  return summary;
}

std::string Describe(const SolverSummary& summary) {
  return std::string(TerminationTypeToString(summary.termination_type)) + ": " +
         summary.message;
}

TEST(SqpSolver, Hs013ConvergesOrFailsCleanly) {
  // No constraint qualification at x*: the known point or a reported
  // failure, within the iteration limit (never a hang).
  for (HessianApproximation h :
       {HessianApproximation::kExact, HessianApproximation::kQuasiNewton}) {
    SqpSolver::Options options = OptionsWith(h);
    const SolverSummary summary = SolveNamed("hs013", options);
    EXPECT_LE(summary.num_iterations, options.max_iterations);
    if (IsSuccess(summary.termination_type)) {
      // At the cusp (1 - x1)^3 >= x2 a violation v allows x1 - 1 up to
      // v^(1/3): the distance to x* follows from the reached violation.
      EXPECT_LE(summary.max_constraint_violation,
                options.acceptable_constraint_tolerance);
      const double reach =
          2.0 * std::cbrt(summary.max_constraint_violation) + 1e-6;
      EXPECT_NEAR(summary.x[0], 1.0, reach);
      EXPECT_NEAR(summary.x[1], 0.0, reach);
      EXPECT_NEAR(summary.objective, 1.0, 3.0 * reach);
    } else {
      EXPECT_FALSE(summary.message.empty());
      EXPECT_NE(summary.termination_type, TerminationType::kInvalidInput);
    }
  }
}

TEST(SqpSolver, InfeasibleProblemIsReportedLocallyInfeasible) {
  for (HessianApproximation h :
       {HessianApproximation::kExact, HessianApproximation::kQuasiNewton}) {
    const SolverSummary summary = SolveNamed("infeasible", OptionsWith(h));
    EXPECT_EQ(summary.termination_type, TerminationType::kLocallyInfeasible)
        << Describe(summary);
    const hs::TestProblem& problem = hs::ProblemNamed("infeasible");
    ASSERT_EQ(summary.x.size(), 2u);
    EXPECT_NEAR(summary.x[0], problem.x_star[0], 1e-4);
    EXPECT_NEAR(summary.x[1], problem.x_star[1], 1e-4);
    EXPECT_GT(summary.max_constraint_violation, 0.1);
  }
}

template <class Pointer>
using ScalarOf = std::remove_cv_t<std::remove_pointer_t<Pointer>>;

// Adds (x - a)^2 + (y - b)^2 of the variables x, x + 1 to the objective.
void AddSquaredDistance(AutoDiffNlp* nlp, int x, double a, double b) {
  nlp->AddObjectiveTerm<2>(
      [a, b](const auto* u, auto* f) {
        using T = ScalarOf<decltype(u)>;
        const T du = u[0] - Constant<T>(a), dv = u[1] - Constant<T>(b);
        f[0] = du * du + dv * dv;
        return true;
      },
      {x, x + 1});
}

// Adds the row lower <= x y <= 0 of the variables x, x + 1.
void AddComplementarity(AutoDiffNlp* nlp, int x, double lower) {
  nlp->AddConstraintBlock<2, 1>("complementarity",
                                [](const auto* u, auto* c) {
                                  c[0] = u[0] * u[1];
                                  return true;
                                },
                                {x, x + 1}, {lower}, {0.0});
}

// The regular 200-gon of circumradius 1 with a vertex at angle 0, as 200
// linear rows n_k . (x, y) <= cos(pi / 200), n_k at the edges' midpoints.
std::unique_ptr<AutoDiffNlp> PolygonRegion(double x0, double y0) {
  constexpr int kEdges = 200;
  const double pi = std::acos(-1.0);
  auto nlp = std::make_unique<AutoDiffNlp>();
  const double inf = std::numeric_limits<double>::infinity();
  const int x = nlp->AddVariables({-inf, -inf}, {inf, inf}, {x0, y0});
  for (int k = 0; k < kEdges; ++k) {
    const double angle = (2 * k + 1) * pi / kEdges;
    const double a = std::cos(angle), b = std::sin(angle);
    nlp->AddLinearConstraintBlock<2, 1>(
        "edge",
        [a, b](const auto* u, auto* c) {
          c[0] = Scale(a, u[0]) + Scale(b, u[1]);
          return true;
        },
        {x, x + 1}, {-inf}, {std::cos(pi / kEdges)});
  }
  return nlp;
}

// Problems off the Hock-Schittkowski set whose optima follow from geometry:
// on the 200-gon the nearest point to (3, 3) is its vertex at 45 degrees,
// and the least -x - 2 y its best vertex; the complementarity constraint
// x y <= 0, x, y >= 0 (MacMPEC's simplest) leaves the axes, on which the
// nearest points to (1, 1) are (1, 0) and (0, 1), f = 1.
TEST(SqpSolver, ProblemsWithGeometricOptimaReachThem) {
  const double pi = std::acos(-1.0);
  {
    auto nlp = PolygonRegion(0.0, 0.0);
    AddSquaredDistance(nlp.get(), 0, 3.0, 3.0);
    nlp->Finalize();
    SolverSummary summary;
    ASSERT_TRUE(
        SqpSolver(SqpSolver::Options()).Solve(nlp.get(), WarmStart{}, &summary))
        << Describe(summary);
    const double v = std::sqrt(0.5);
    EXPECT_NEAR(summary.x[0], v, 1e-9);
    EXPECT_NEAR(summary.x[1], v, 1e-9);
    EXPECT_NEAR(summary.objective, 2.0 * (3.0 - v) * (3.0 - v), 1e-9);
  }
  {
    auto nlp = PolygonRegion(0.0, 0.0);
    nlp->AddLinearObjectiveTerm<2>(
        [](const auto* u, auto* f) {
          f[0] = -u[0] - Scale(2.0, u[1]);
          return true;
        },
        {0, 1});
    nlp->Finalize();
    double best = 0.0;  // the least -x - 2 y over the vertices
    for (int k = 0; k < 200; ++k) {
      const double angle = 2 * k * pi / 200;
      best = std::min(best, -std::cos(angle) - 2.0 * std::sin(angle));
    }
    SolverSummary summary;
    ASSERT_TRUE(
        SqpSolver(SqpSolver::Options()).Solve(nlp.get(), WarmStart{}, &summary))
        << Describe(summary);
    EXPECT_NEAR(summary.objective, best, 1e-9);
  }
  for (const auto& [x0, y0] :
       std::vector<std::pair<double, double>>{{1.0, 1.0}, {2.0, 0.5}}) {
    SCOPED_TRACE(std::to_string(x0) + ", " + std::to_string(y0));
    const double inf = std::numeric_limits<double>::infinity();
    AutoDiffNlp nlp;
    const int x = nlp.AddVariables({0.0, 0.0}, {inf, inf}, {x0, y0});
    AddSquaredDistance(&nlp, x, 1.0, 1.0);
    AddComplementarity(&nlp, x, -inf);
    nlp.Finalize();
    SolverSummary summary;
    ASSERT_TRUE(
        SqpSolver(SqpSolver::Options()).Solve(&nlp, WarmStart{}, &summary))
        << Describe(summary);
    EXPECT_NEAR(summary.objective, 1.0, 1e-8);
    EXPECT_NEAR(std::min(summary.x[0], summary.x[1]), 0.0, 1e-8);
    EXPECT_NEAR(std::max(summary.x[0], summary.x[1]), 1.0, 1e-8);
  }
}

// A start on a bound where the gradient is infinite (sqrt(x1) at x1 = 0,
// also after the projection of a start outside the bound) is pushed inside
// the bounds instead of ending the solve; the minimizer is where
// 2 (x1 - 2) = 0.05 / sqrt(x1), x2 = 1.
TEST(SqpSolver, AStartWhereTheGradientIsInfiniteIsPushedOffItsBound) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double x1 : {0.0, -1.0, 1e-3}) {
    SCOPED_TRACE(x1);
    AutoDiffNlp nlp;
    const int x = nlp.AddVariables({0.0, -inf}, {inf, inf}, {x1, 0.0});
    nlp.AddObjectiveTerm<2>(
        [](const auto* u, auto* f) {
          using std::sqrt;
          using T = std::remove_const_t<std::remove_pointer_t<decltype(u)>>;
          const T a = u[0] - Constant<T>(2.0), b = u[1] - Constant<T>(1.0);
          f[0] = a * a + b * b - Scale(0.1, sqrt(u[0]));
          return true;
        },
        {x, x + 1});
    nlp.Finalize();
    SolverSummary summary;
    ASSERT_TRUE(
        SqpSolver(SqpSolver::Options()).Solve(&nlp, WarmStart{}, &summary))
        << Describe(summary);
    const double x1_star = summary.x[0];
    EXPECT_NEAR(2.0 * (x1_star - 2.0) * std::sqrt(x1_star), 0.05, 1e-8);
    EXPECT_NEAR(summary.x[1], 1.0, 1e-8);
  }
}

// x >= 1 and x <= 0 as two rows: every x in [0, 1] violates them by 1, so
// no penalty makes the linearization any less violated, and the penalty
// stays below its maximum. Reported as locally infeasible, not run into
// the iteration limit; the restart at the maximal penalty confirms it.
TEST(SqpSolver, ContradictoryRowsAreLocallyInfeasibleBelowTheMaximalPenalty) {
  const double inf = std::numeric_limits<double>::infinity();
  AutoDiffNlp nlp;
  const int x = nlp.AddVariables(1, -inf, inf, 0.5);
  nlp.AddObjectiveTerm<1>(
      [](const auto* u, auto* f) {
        f[0] = u[0] * u[0];
        return true;
      },
      {x});
  nlp.AddConstraintBlock<1, 2>("contradiction",
                               [](const auto* u, auto* c) {
                                 c[0] = u[0];
                                 c[1] = u[0];
                                 return true;
                               },
                               {x}, {1.0, -inf}, {inf, 0.0});
  nlp.Finalize();
  SqpSolver::Options options;
  options.restart_when_infeasible = false;
  SolverSummary summary;
  SqpSolver(options).Solve(&nlp, WarmStart{}, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kLocallyInfeasible)
      << Describe(summary);
  EXPECT_LE(summary.num_iterations, 20);
  EXPECT_NEAR(summary.max_constraint_violation, 1.0, 1e-3);  // 1 - x, x near 0
  // The verdict names the penalty it was reached at, not the maximal one.
  EXPECT_NE(summary.message.find(" (max violation 1) at penalty "),
            std::string::npos)
      << summary.message;
  EXPECT_NE(summary.message.find(" nor at a tenfold one"), std::string::npos)
      << summary.message;

  SolverSummary restarted;
  SqpSolver(SqpSolver::Options()).Solve(&nlp, WarmStart{}, &restarted);
  EXPECT_EQ(restarted.termination_type, TerminationType::kLocallyInfeasible)
      << Describe(restarted);
  EXPECT_LE(restarted.num_iterations, 40);
  EXPECT_NE(restarted.message.find("the first attempt: locally infeasible: "
                                   "the linearized constraints admit no "
                                   "reduction of the violation (max "
                                   "violation 1) at penalty "),
            std::string::npos)
      << restarted.message;
  // At the maximal penalty the objective hardly counts: x anywhere in
  // [0, 1], violating one row by max(x, 1 - x).
  EXPECT_GE(restarted.max_constraint_violation, 0.5 - 1e-6);
  EXPECT_LE(restarted.max_constraint_violation, 1.0 + 1e-6);
}

// x in [0, 1] with x >= b > 1: at x = 1 the bound leaves no step, and
// whatever the margin b - 1, the verdict is local infeasibility (not a
// failure because the steps vanished first), at the violation b - 1.
TEST(SqpSolver, ABoundAgainstARowIsLocallyInfeasibleAtAnyMargin) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double b : {1.001, 1.1, 1.5, 2.0, 5.0, 100.0}) {
    SCOPED_TRACE(b);
    AutoDiffNlp nlp;
    const int x = nlp.AddVariables(1, 0.0, 1.0, 0.5);
    nlp.AddObjectiveTerm<1>(
        [](const auto* u, auto* f) {
          f[0] = u[0] * u[0];
          return true;
        },
        {x});
    nlp.AddConstraintBlock<1, 1>("above_the_bound",
                                 [](const auto* u, auto* c) {
                                   c[0] = u[0];
                                   return true;
                                 },
                                 {x}, {b}, {inf});
    nlp.Finalize();
    SolverSummary summary;
    SqpSolver().Solve(&nlp, WarmStart{}, &summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kLocallyInfeasible)
        << Describe(summary);
    ASSERT_EQ(summary.x.size(), 1u);
    EXPECT_NEAR(summary.x[0], 1.0, 1e-8);
    EXPECT_NEAR(summary.max_constraint_violation, b - 1.0, 1e-6 * b);
  }
}

TEST(SqpSolver, UnboundedProblemIsReportedDiverging) {
  const SolverSummary summary =
      SolveNamed("unbounded", OptionsWith(HessianApproximation::kExact));
  EXPECT_EQ(summary.termination_type, TerminationType::kDiverging)
      << Describe(summary);
}

TEST(SqpSolver, NanAtTrialPointsIsBacktracked) {
  const SolverSummary summary =
      SolveNamed("nan_objective", OptionsWith(HessianApproximation::kExact));
  ASSERT_TRUE(IsSuccess(summary.termination_type)) << Describe(summary);
  EXPECT_NEAR(summary.x[0], 1.0, 1e-6);
  EXPECT_NEAR(summary.x[1], 1.0, 1e-6);
  bool backtracked = false;
  for (const IterationSummary& it : summary.iterations) {
    backtracked = backtracked || it.line_search_trials > 1;
  }
  EXPECT_TRUE(backtracked);
}

TEST(SqpSolver, NanAtTheStartIsAnEvaluationError) {
  WarmStart start;
  start.x = {-1.0, 0.0};  // the objective cannot be evaluated at x1 <= 0
  const SolverSummary summary = SolveNamed(
      "nan_objective", OptionsWith(HessianApproximation::kExact), start);
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError)
      << Describe(summary);
  EXPECT_EQ(summary.num_iterations, 0);
}

TEST(SqpSolver, IterationLimitIsReported) {
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  options.max_iterations = 2;
  const SolverSummary summary = SolveNamed("hs071", options);
  EXPECT_EQ(summary.termination_type, TerminationType::kIterationLimit);
  EXPECT_EQ(summary.num_iterations, 2);
  EXPECT_EQ(summary.iterations.size(), 3u);  // iterates 0, 1, 2
}

TEST(SqpSolver, TimeLimitIsReported) {
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  options.max_seconds = 1e-12;
  const SolverSummary summary = SolveNamed("hs100", options);
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit)
      << Describe(summary);
  EXPECT_EQ(summary.message, "wall-time limit (1e-12 s) reached");
}

TEST(SqpSolver, RerunGivesBitwiseTheSameIterates) {
  for (const char* name : {"hs071", "hs100", "complementarity"}) {
    const SolverSummary a =
        SolveNamed(name, OptionsWith(HessianApproximation::kExact));
    const SolverSummary b =
        SolveNamed(name, OptionsWith(HessianApproximation::kExact));
    ASSERT_EQ(a.iterations.size(), b.iterations.size()) << name;
    for (size_t k = 0; k < a.iterations.size(); ++k) {
      EXPECT_EQ(a.iterations[k].objective, b.iterations[k].objective);
      EXPECT_EQ(a.iterations[k].step_norm, b.iterations[k].step_norm);
      EXPECT_EQ(a.iterations[k].dual_infeasibility,
                b.iterations[k].dual_infeasibility);
    }
    EXPECT_EQ(a.x, b.x) << name;
    EXPECT_EQ(a.constraint_multipliers, b.constraint_multipliers) << name;
  }
}

TEST(SqpSolver, WarmStartFromTheSolutionConvergesAtOnce) {
  for (const char* name : {"hs071", "hs035", "hs040", "hs100"}) {
    const SqpSolver::Options options =
        OptionsWith(HessianApproximation::kExact);
    const SolverSummary cold = SolveNamed(name, options);
    ASSERT_TRUE(IsSuccess(cold.termination_type)) << name;
    WarmStart start;
    start.x = cold.x;
    start.constraint_multipliers = cold.constraint_multipliers;
    start.bound_multipliers = cold.bound_multipliers;
    const SolverSummary warm = SolveNamed(name, options, start);
    ASSERT_TRUE(IsSuccess(warm.termination_type)) << name;
    EXPECT_LE(warm.num_iterations, 1) << name;
    EXPECT_LT(warm.num_iterations, cold.num_iterations) << name;
  }
}

TEST(SqpSolver, WarmStartNearTheSolutionUsesTheGivenActiveSet) {
  // Multipliers predict the active set (x1 at its lower bound, the product
  // constraint at its lower bound): the first QP is the one-factorization
  // equality QP, and the solve converges quickly.
  const SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  const SolverSummary cold = SolveNamed("hs071", options);
  ASSERT_TRUE(IsSuccess(cold.termination_type));
  WarmStart start;
  start.x = cold.x;
  for (double& v : start.x) v += 1e-3;
  start.constraint_multipliers = cold.constraint_multipliers;
  start.bound_multipliers = cold.bound_multipliers;
  const SolverSummary warm = SolveNamed("hs071", options, start);
  ASSERT_TRUE(IsSuccess(warm.termination_type)) << Describe(warm);
  ASSERT_GE(warm.iterations.size(), 2u);
  EXPECT_EQ(warm.iterations[1].factorizations, 1);
  EXPECT_LE(warm.num_iterations, 5);
  for (size_t j = 0; j < cold.x.size(); ++j) {
    EXPECT_NEAR(warm.x[j], cold.x[j], 1e-8);
  }
}

TEST(SqpSolver, SummaryIsFilled) {
  std::ostringstream log;
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  options.log = &log;
  const SolverSummary s = SolveNamed("hs071", options);
  ASSERT_TRUE(IsSuccess(s.termination_type));
  EXPECT_EQ(s.backend, "sqp");
  EXPECT_EQ(s.constraint_multipliers.size(), 2u);
  EXPECT_EQ(s.bound_multipliers.size(), 4u);
  EXPECT_GT(s.num_factorizations, 0);
  EXPECT_GT(s.num_objective_evaluations, s.num_iterations);
  EXPECT_GT(s.num_hessian_evaluations, 0);
  EXPECT_EQ(static_cast<int>(s.iterations.size()), s.num_iterations + 1);
  EXPECT_NEAR(s.total_seconds,
              s.evaluation_seconds + s.linear_solver_seconds + s.other_seconds,
              1e-9 + 1e-9 * s.total_seconds);
  // HS071's published multipliers (IPOPT's tutorial output): the product
  // constraint is active with y = -0.55229366, the norm with 0.16146856.
  EXPECT_NEAR(s.constraint_multipliers[0], -0.55229366, 1e-6);
  EXPECT_NEAR(s.constraint_multipliers[1], 0.16146856, 1e-6);
  EXPECT_NEAR(s.bound_multipliers[0], 1.08787121, 1e-6);  // x1 at its lower
  EXPECT_LE(s.stationarity, options.tolerance);
  EXPECT_NE(log.str().find("inf_pr"), std::string::npos);
  EXPECT_NE(log.str().find("EXIT: converged"), std::string::npos);
}

// The recipe of nlp_solver.h: the common options copied over. A constraint
// tolerance looser than the acceptable one (1e-6) is valid; the acceptable
// test then uses it, and HS071 converges.
TEST(SqpSolver, LooseConstraintToleranceAloneIsValid) {
  CommonSolverOptions common;
  common.constraint_tolerance = 1e-4;
  SqpSolver::Options options;
  static_cast<CommonSolverOptions&>(options) = common;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  const SolverSummary summary = SolveNamed("hs071", options);
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged)
      << Describe(summary);
  EXPECT_NEAR(summary.objective, 17.0140173, 1e-6);
}

TEST(SqpSolver, InvalidOptionsAreReported) {
  SqpSolver::Options options;
  options.tolerance = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(error.empty());
  const SolverSummary summary = SolveNamed("hs071", options);
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_TRUE(SqpSolver::Options().IsValid(&error));
  SqpSolver::Options no_primal_tolerance;
  no_primal_tolerance.qp_primal_tolerance = 0.0;
  EXPECT_FALSE(no_primal_tolerance.IsValid(&error));
  EXPECT_NE(error.find("qp_primal_tolerance"), std::string::npos);
  SqpSolver::Options negative_forcing;
  negative_forcing.qp_tolerance_forcing = -1e-6;
  EXPECT_FALSE(negative_forcing.IsValid(&error));
  EXPECT_NE(error.find("qp_tolerance_forcing"), std::string::npos);
  SqpSolver::Options no_max_tolerance;
  no_max_tolerance.qp_max_tolerance = 0.0;
  EXPECT_FALSE(no_max_tolerance.IsValid(&error));
  EXPECT_NE(error.find("qp_max_tolerance"), std::string::npos);
  SqpSolver::Options negative_repairs;
  negative_repairs.qp_shortcut_repairs = -1;
  EXPECT_FALSE(negative_repairs.IsValid(&error));
  EXPECT_NE(error.find("qp_shortcut_repairs"), std::string::npos);
  SqpSolver::Options negative_stall;
  negative_stall.qp_shortcut_stall_repairs = -1;
  EXPECT_FALSE(negative_stall.IsValid(&error));
  EXPECT_NE(error.find("qp_shortcut_stall_repairs"), std::string::npos);
  SqpSolver::Options negative_blocks;
  negative_blocks.qp_shortcut_block_solves = -1;
  EXPECT_FALSE(negative_blocks.IsValid(&error));
  EXPECT_NE(error.find("qp_shortcut_block_solves"), std::string::npos);
  SqpSolver::Options negative_block_size;
  negative_block_size.qp_shortcut_block_min_variables = -1;
  EXPECT_FALSE(negative_block_size.IsValid(&error));
  EXPECT_NE(error.find("qp_shortcut_block_min_variables"), std::string::npos);
  SqpSolver::Options negative_decreases;
  negative_decreases.hessian_regularization_decreases = -1;
  EXPECT_FALSE(negative_decreases.IsValid(&error));
  EXPECT_NE(error.find("hessian_regularization_decreases"), std::string::npos);
}

// The first QP of a convex QP is the problem itself, and the shortcut's
// first prediction (nothing active) is wrong at every one of these optima,
// which hold bounds and rows active. Its repairs must find the active set:
// the first QP is then solved as an equality QP, with fewer factorizations
// than the interior point takes for it, and the known optimum is reached.
TEST(SqpSolver, ShortcutRepairsFindTheActiveSetOfConvexQps) {
  for (const std::string name : {"hs021", "hs035", "hs076"}) {
    SCOPED_TRACE(name);
    const hs::TestProblem& problem = hs::ProblemNamed(name);
    SqpSolver::Options interior_point =
        OptionsWith(HessianApproximation::kExact);
    interior_point.qp_shortcut_repairs = 0;
    const SolverSummary repaired =
        SolveNamed(name, OptionsWith(HessianApproximation::kExact));
    const SolverSummary unrepaired = SolveNamed(name, interior_point);
    ExpectOptimum(problem, repaired);
    ExpectOptimum(problem, unrepaired);
    ASSERT_GE(repaired.iterations.size(), 2u);
    ASSERT_GE(unrepaired.iterations.size(), 2u);
    const IterationSummary& first = repaired.iterations[1];
    EXPECT_NE(first.note.find("eqp"), std::string::npos) << first.note;
    EXPECT_EQ(unrepaired.iterations[1].note.find("eqp"), std::string::npos);
    EXPECT_LT(first.factorizations, unrepaired.iterations[1].factorizations);
  }
}

// The QP of cycling_qp.h, whose shortcut repairs cycle from the first
// prediction (nothing active), as an NLP: its first QP is the problem
// itself. A block solve settles that QP, and the block solves run only on
// problems of at least qp_shortcut_block_min_variables variables.
TEST(SqpSolver, BlockSolvesRunOnlyOnProblemsOfTheirMinimumSize) {
  using namespace cycling_qp;
  const double inf = std::numeric_limits<double>::infinity();
  AutoDiffNlp nlp;
  const int x = nlp.AddVariables(kN, -inf, inf, 0.0);
  nlp.AddObjectiveTerm<kN>(
      [](const auto* u, auto* f) {
        f[0] = Scale(kG[0], u[0]) + Scale(kG[1], u[1]) + Scale(kG[2], u[2]);
        for (int j = 0; j < kN; ++j) f[0] += Scale(0.5 * kH[j], u[j] * u[j]);
        return true;
      },
      {x, x + 1, x + 2});
  // The rows c + J d within their bounds: J d within the bounds less c.
  std::vector<double> lower(kM), upper(kM);
  for (int i = 0; i < kM; ++i) {
    lower[i] = kCLower[i] - kC[i];
    upper[i] = kCUpper[i] - kC[i];
  }
  nlp.AddLinearConstraintBlock<kN, kM>(
      "rows",
      [](const auto* u, auto* c) {
        for (int i = 0; i < kM; ++i) {
          c[i] = Scale(kJ[i][0], u[0]) + Scale(kJ[i][1], u[1]) +
                 Scale(kJ[i][2], u[2]);
        }
        return true;
      },
      {x, x + 1, x + 2}, lower, upper);
  nlp.Finalize();
  auto solve = [&](int block_solves, int min_variables) {
    SqpSolver::Options options;
    options.qp_shortcut_block_solves = block_solves;
    options.qp_shortcut_block_min_variables = min_variables;
    SolverSummary summary;
    EXPECT_TRUE(SqpSolver(options).Solve(&nlp, WarmStart{}, &summary))
        << summary.message;
    return summary;
  };
  const SolverSummary off = solve(0, 0);
  const SolverSummary too_small = solve(4, 4);
  const SolverSummary on = solve(4, 3);
  ASSERT_GE(on.iterations.size(), 2u);
  ASSERT_GE(off.iterations.size(), 2u);
  // Below the size the solve is the one without block solves, to the bit.
  EXPECT_EQ(too_small.x, off.x);
  EXPECT_EQ(too_small.num_factorizations, off.num_factorizations);
  // At it the first QP ends in the shortcut, with fewer factorizations
  // than the interior point takes, at the same solution.
  EXPECT_EQ(off.iterations[1].note.find("eqp"), std::string::npos);
  EXPECT_NE(on.iterations[1].note.find("eqp"), std::string::npos);
  EXPECT_LT(on.iterations[1].factorizations, off.iterations[1].factorizations);
  for (int j = 0; j < kN; ++j) EXPECT_NEAR(on.x[j], off.x[j], 1e-8);
}

TEST(SqpSolver, WrongWarmStartSizeIsInvalidInput) {
  WarmStart start;
  start.x = {1.0, 2.0};
  const SolverSummary summary =
      SolveNamed("hs071", OptionsWith(HessianApproximation::kExact), start);
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  EXPECT_FALSE(SqpSolver().Solve(nlp.get(), WarmStart(), nullptr));
}

// An NLP seen through a change of units: f times f_scale, constraint i
// times c_scale[i] (positive), optionally one variable fixed (x_l = x_u)
// and the Hessian hidden. The optimum in x is the same; the multipliers
// scale as y_i f_scale / c_scale[i].
class TransformedNlp : public Nlp {
 public:
  TransformedNlp(Nlp* base, double f_scale, std::vector<double> c_scale)
      : base_(base), f_scale_(f_scale), c_scale_(std::move(c_scale)) {
    rows_.resize(base->num_jacobian_nonzeros());
    cols_.resize(rows_.size());
    base->GetJacobianStructure(rows_.data(), cols_.data());
  }
  void FixVariable(int j, double value) {
    fixed_ = j;
    fixed_value_ = value;
  }
  void HideHessian() { hide_hessian_ = true; }

  int num_variables() const override { return base_->num_variables(); }
  int num_constraints() const override { return base_->num_constraints(); }
  void GetBounds(double* xl, double* xu, double* cl,
                 double* cu) const override {
    base_->GetBounds(xl, xu, cl, cu);
    for (int i = 0; i < num_constraints(); ++i) {
      cl[i] *= c_scale_[i];
      cu[i] *= c_scale_[i];
    }
    if (fixed_ >= 0) xl[fixed_] = xu[fixed_] = fixed_value_;
  }
  void GetStartingPoint(double* x) const override {
    base_->GetStartingPoint(x);
  }
  bool EvalObjective(const double* x, double* f) override {
    if (!base_->EvalObjective(x, f)) return false;
    *f *= f_scale_;
    return true;
  }
  bool EvalGradient(const double* x, double* g) override {
    if (!base_->EvalGradient(x, g)) return false;
    for (int j = 0; j < num_variables(); ++j) g[j] *= f_scale_;
    return true;
  }
  bool EvalConstraints(const double* x, double* c) override {
    if (!base_->EvalConstraints(x, c)) return false;
    for (int i = 0; i < num_constraints(); ++i) c[i] *= c_scale_[i];
    return true;
  }
  int num_jacobian_nonzeros() const override {
    return static_cast<int>(rows_.size());
  }
  void GetJacobianStructure(int* rows, int* cols) const override {
    base_->GetJacobianStructure(rows, cols);
  }
  bool EvalJacobian(const double* x, double* values) override {
    if (!base_->EvalJacobian(x, values)) return false;
    for (size_t k = 0; k < rows_.size(); ++k) values[k] *= c_scale_[rows_[k]];
    return true;
  }
  bool has_hessian() const override {
    return !hide_hessian_ && base_->has_hessian();
  }
  int num_hessian_nonzeros() const override {
    return base_->num_hessian_nonzeros();
  }
  void GetHessianStructure(int* rows, int* cols) const override {
    base_->GetHessianStructure(rows, cols);
  }
  bool EvalHessian(const double* x, double sigma, const double* y,
                   double* values) override {
    std::vector<double> scaled(y, y + num_constraints());
    for (int i = 0; i < num_constraints(); ++i) scaled[i] *= c_scale_[i];
    return base_->EvalHessian(x, sigma * f_scale_, scaled.data(), values);
  }

 private:
  Nlp* base_;
  double f_scale_;
  std::vector<double> c_scale_;
  std::vector<int> rows_, cols_;
  int fixed_ = -1;
  double fixed_value_ = 0.0;
  bool hide_hessian_ = false;
};

// The objective turns NaN everywhere after its first evaluations: no
// trial point of a line search can be evaluated, which is the NLP's
// evaluation error (as IPOPT reports it), not a numerical failure of the
// solver's.
class PoisonedObjective : public TransformedNlp {
 public:
  PoisonedObjective(Nlp* base, int good_calls)
      : TransformedNlp(base, 1.0,
                       std::vector<double>(base->num_constraints(), 1.0)),
        good_calls_(good_calls) {}
  bool EvalObjective(const double* x, double* f) override {
    if (!TransformedNlp::EvalObjective(x, f)) return false;
    if (++calls_ > good_calls_) *f = std::nan("");
    return true;
  }

 private:
  int good_calls_;
  int calls_ = 0;
};

TEST(SqpSolver, AnObjectiveThatTurnsNanEverywhereIsAnEvaluationError) {
  auto base = hs::ProblemNamed("hs071").make();
  PoisonedObjective nlp(base.get(), 5);
  SolverSummary summary;
  EXPECT_FALSE(SqpSolver(OptionsWith(HessianApproximation::kExact))
                   .Solve(&nlp, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError)
      << Describe(summary);
  EXPECT_NE(summary.message.find("any trial point of the line search"),
            std::string::npos)
      << summary.message;
  // The point returned is the last one evaluated, with its values.
  EXPECT_TRUE(std::isfinite(summary.objective));
  EXPECT_EQ(summary.x.size(), 4u);
}

TEST(SqpSolver, BadlyScaledProblemConvergesAndReportsUnscaledMultipliers) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  const SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  auto reference_nlp = problem.make();
  SolverSummary reference;
  SqpSolver(options).Solve(reference_nlp.get(), WarmStart(), &reference);
  ASSERT_TRUE(IsSuccess(reference.termination_type));

  auto base = problem.make();
  TransformedNlp nlp(base.get(), 1e4, {1e3, 1e-2});
  SolverSummary summary;
  SqpSolver(options).Solve(&nlp, WarmStart(), &summary);
  ASSERT_TRUE(IsSuccess(summary.termination_type)) << Describe(summary);
  for (size_t j = 0; j < problem.x_star.size(); ++j) {
    EXPECT_NEAR(summary.x[j], problem.x_star[j],
                1e-6 * (1 + problem.x_star[j]));
  }
  EXPECT_NEAR(summary.objective, 1e4 * problem.f_star, 1e-6 * 1e4 * 17.0);
  EXPECT_NEAR(summary.constraint_multipliers[0],
              reference.constraint_multipliers[0] * 1e4 / 1e3, 1e-5);
  EXPECT_NEAR(summary.constraint_multipliers[1],
              reference.constraint_multipliers[1] * 1e4 / 1e-2, 1e-1);
  EXPECT_NEAR(summary.bound_multipliers[0],
              reference.bound_multipliers[0] * 1e4, 1e-2);
  // The unscaled stationarity is that of the problem as given.
  EXPECT_LE(summary.unscaled_stationarity, 1e-8 * 1e4 * 100.0);
}

// HS116 from its standard start: the linear objective takes the first
// steps to x11 + x12 + x13 = 50, where f + rho v is stationary with the
// constraints violated and the QP elastic until rho = 1e6. The multipliers
// of that elastic phase (|y| up to 1e6, 2.1e3 at x*) kept the Hessian
// inflated; without their restart at zero (AcceptStep) the solve ends in a
// numerical failure at f = 99.80.
// A solve of `problem` from its standard start, its log printed with
// SQP_TEST_VERBOSE=1.
SolverSummary SolveLogged(const hs::TestProblem& problem,
                          SqpSolver::Options options) {
  if (std::getenv("SQP_TEST_VERBOSE") != nullptr) options.verbose = true;
  SolverSummary summary;
  SqpSolver(options).Solve(problem.make().get(), WarmStart(), &summary);
  return summary;
}

void ExpectPublishedOptimum(const hs::TestProblem& problem,
                            const SolverSummary& summary) {
  ASSERT_TRUE(IsSuccess(summary.termination_type)) << Describe(summary);
  EXPECT_NEAR(summary.objective, problem.f_star, 1e-6 * problem.f_star);
  EXPECT_LE(summary.max_constraint_violation, 1e-8);
  EXPECT_EQ(hs::OptimumMismatch(problem, summary.x, summary.objective), "");
}

TEST(SqpSolver, Hs116ReachesItsOptimumAfterAnElasticPhase) {
  const hs::TestProblem problem = hs::Hs116Problem();
  ExpectPublishedOptimum(
      problem, SolveLogged(problem, OptionsWith(HessianApproximation::kExact)));
}

// HS016's start lies outside its box; the SQP's first step onto the box
// leads it to the other local minimizer, a corner (hock_schittkowski.h).
TEST(SqpSolver, Hs016StopsAtTheCornerLocalMinimizer) {
  const hs::TestProblem problem = hs::Hs016Problem();
  const SolverSummary summary =
      SolveLogged(problem, OptionsWith(HessianApproximation::kExact));
  ASSERT_EQ(summary.termination_type, TerminationType::kConverged)
      << Describe(summary);
  const double x2 = std::sqrt(0.5);
  ASSERT_EQ(summary.x.size(), 2u);
  EXPECT_NEAR(summary.x[0], -0.5, 1e-8);
  EXPECT_NEAR(summary.x[1], x2, 1e-8);
  EXPECT_NEAR(summary.objective, 100.0 * (x2 - 0.25) * (x2 - 0.25) + 2.25,
              1e-8);
  // Strict: the bound's and the active row's multipliers are positive
  // (z = z_lower - z_upper; a >= row's y is negative, L = f + y'c).
  EXPECT_GT(summary.bound_multipliers[0], 1.0);
  EXPECT_LT(summary.constraint_multipliers[0], -1.0);
}

// HS106 from the default rho = 10, far below its multipliers (5.2e3 at x*,
// least-squares estimates of 1.2e4 at the start): the first QPs take x1..x3
// to their lower bounds, a stationary point of f + rho v that the penalty's
// growth cannot leave (docs/solver.md, section 5). The restart from the
// starting point at the maximal penalty reaches the optimum
// (SQP_TEST_VERBOSE=1 prints both attempts' log).
TEST(SqpSolver, Hs106ReachesItsOptimumByTheRestartAtTheMaximalPenalty) {
  const hs::TestProblem problem = hs::Hs106Problem();
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  options.restart_when_infeasible = false;
  const SolverSummary first = SolveLogged(problem, options);
  ASSERT_EQ(first.termination_type, TerminationType::kLocallyInfeasible)
      << Describe(first);
  EXPECT_NE(first.message.find("(max violation "), std::string::npos)
      << first.message;

  const SolverSummary restarted =
      SolveLogged(problem, OptionsWith(HessianApproximation::kExact));
  ExpectPublishedOptimum(problem, restarted);
  // Both attempts are reported: the first one's iterations, then the
  // restart's from the starting point again, numbered on.
  ASSERT_GT(restarted.iterations.size(), first.iterations.size());
  for (size_t k = 0; k < first.iterations.size(); ++k) {
    EXPECT_EQ(restarted.iterations[k].iteration, first.iterations[k].iteration);
    EXPECT_EQ(restarted.iterations[k].objective, first.iterations[k].objective);
  }
  const IterationSummary& again = restarted.iterations[first.iterations.size()];
  EXPECT_EQ(again.note, "restart");
  EXPECT_EQ(again.iteration, first.num_iterations);
  EXPECT_EQ(again.objective, first.iterations.front().objective);
  EXPECT_EQ(again.penalty, options.max_penalty);
  EXPECT_GT(restarted.num_iterations, first.num_iterations);
  EXPECT_GT(restarted.num_factorizations, first.num_factorizations);
  EXPECT_GT(restarted.num_objective_evaluations,
            first.num_objective_evaluations);
  EXPECT_NE(restarted.message.find("the first attempt: locally infeasible"),
            std::string::npos)
      << restarted.message;
}

// The iteration limit holds for both attempts together.
TEST(SqpSolver, TheRestartSharesTheIterationLimit) {
  const hs::TestProblem problem = hs::Hs106Problem();
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  options.restart_when_infeasible = false;
  const int first = SolveLogged(problem, options).num_iterations;
  options.restart_when_infeasible = true;
  options.max_iterations = first + 2;
  const SolverSummary summary = SolveLogged(problem, options);
  EXPECT_EQ(summary.termination_type, TerminationType::kIterationLimit)
      << Describe(summary);
  EXPECT_EQ(summary.num_iterations, first + 2);
  // A solve that starts at the maximal penalty has nothing to restart.
  options.max_iterations = 3000;
  options.initial_penalty = options.max_penalty;
  const SolverSummary at_maximum = SolveLogged(problem, options);
  for (const IterationSummary& it : at_maximum.iterations) {
    EXPECT_NE(it.note, "restart");
  }
}

TEST(SqpSolver, FixedVariableStaysFixed) {
  // HS071 with x4 fixed at its optimal value: the same optimum.
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  auto base = problem.make();
  TransformedNlp nlp(base.get(), 1.0, {1.0, 1.0});
  nlp.FixVariable(3, problem.x_star[3]);
  SolverSummary summary;
  SqpSolver(OptionsWith(HessianApproximation::kExact))
      .Solve(&nlp, WarmStart(), &summary);
  ASSERT_TRUE(IsSuccess(summary.termination_type)) << Describe(summary);
  EXPECT_EQ(summary.x[3], problem.x_star[3]);
  for (size_t j = 0; j < problem.x_star.size(); ++j) {
    EXPECT_NEAR(summary.x[j], problem.x_star[j],
                1e-6 * (1 + problem.x_star[j]));
  }
}

TEST(SqpSolver, NlpWithoutHessianUsesQuasiNewton) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs100");
  auto base = problem.make();
  TransformedNlp nlp(base.get(), 1.0, std::vector<double>(4, 1.0));
  nlp.HideHessian();
  std::ostringstream log;
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  options.log = &log;
  SolverSummary summary;
  SqpSolver(options).Solve(&nlp, WarmStart(), &summary);
  ExpectOptimum(problem, summary);
  EXPECT_EQ(summary.num_hessian_evaluations, 0);
  EXPECT_NE(log.str().find("damped BFGS"), std::string::npos);
}

TEST(SqpSolver, LogReprintsTheHeaderEveryTenIterations) {
  std::ostringstream log;
  SqpSolver::Options options = OptionsWith(HessianApproximation::kQuasiNewton);
  options.log = &log;
  const SolverSummary summary = SolveNamed("hs100", options);
  ASSERT_GT(summary.iterations.size(), 10u);  // at least one reprint
  size_t headers = 0;
  for (size_t at = log.str().find("iter    objective"); at != std::string::npos;
       at = log.str().find("iter    objective", at + 1)) {
    ++headers;
  }
  EXPECT_EQ(headers, (summary.iterations.size() + 9) / 10);
}

// A large, sparse, degenerate problem shaped like the walking transcription:
// P independent pairs, each min (x - a)^2 + (y - b)^2 s.t. x + y = 1 stated
// three times (s - 1 = 0, 2 s - 2 = 0, s^2 - 1 = 0: 3P equality rows of
// rank P), x, y >= 0 with the bound active in some pairs. Optimum in closed
// form: x = clamp((1 + a - b) / 2, 0, 1), y = 1 - x.
struct PairProblem {
  std::unique_ptr<AutoDiffNlp> nlp;
  std::vector<double> x_star;
  double f_star = 0.0;
};

PairProblem MakePairProblem(int pairs) {
  PairProblem p;
  p.nlp = std::make_unique<AutoDiffNlp>();
  for (int k = 0; k < pairs; ++k) {
    const double a = 1.5 * std::sin(0.7 * k), b = 0.8 * std::cos(1.3 * k);
    const int v = p.nlp->AddVariables(2, 0.0, hs::kInf, 2.0);
    p.nlp->AddObjectiveTerm<2>(
        [a, b](const auto* x, auto* f) {
          using T = ScalarOf<decltype(x)>;
          const T dx = x[0] - Constant<T>(a), dy = x[1] - Constant<T>(b);
          f[0] = dx * dx + dy * dy;
          return true;
        },
        {v, v + 1});
    p.nlp->AddConstraintBlock<2, 3>(
        "pair",
        [](const auto* x, auto* c) {
          using T = ScalarOf<decltype(x)>;
          const T s = x[0] + x[1];
          c[0] = s - Constant<T>(1.0);
          c[1] = Constant<T>(2.0) * s - Constant<T>(2.0);
          c[2] = s * s - Constant<T>(1.0);
          return true;
        },
        {v, v + 1}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
    const double x = std::min(std::max(0.5 * (1.0 + a - b), 0.0), 1.0);
    p.x_star.push_back(x);
    p.x_star.push_back(1.0 - x);
    p.f_star += (x - a) * (x - a) + (1.0 - x - b) * (1.0 - x - b);
  }
  p.nlp->Finalize();
  return p;
}

TEST(SqpSolver, LargeRankDeficientProblemConvergesWithOneFactorizationLate) {
  PairProblem p = MakePairProblem(2000);  // 4000 variables, 6000 rows
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  if (std::getenv("SQP_TEST_VERBOSE") != nullptr) options.verbose = true;
  SolverSummary summary;
  SqpSolver(options).Solve(p.nlp.get(), WarmStart(), &summary);
  ASSERT_TRUE(IsSuccess(summary.termination_type)) << Describe(summary);
  ASSERT_EQ(summary.x.size(), p.x_star.size());
  double max_error = 0.0;
  for (size_t j = 0; j < p.x_star.size(); ++j) {
    max_error = std::max(max_error, std::abs(summary.x[j] - p.x_star[j]));
  }
  EXPECT_LE(max_error, 1e-6);
  EXPECT_NEAR(summary.objective, p.f_star, 1e-6 * (1.0 + p.f_star));
  // Near convergence the active set has settled: the equality-QP shortcut
  // solves each QP with one factorization.
  ASSERT_GE(summary.iterations.size(), 3u);
  EXPECT_EQ(summary.iterations.back().factorizations, 1);
}

TEST(SqpSolver, LargeProblemWithQuasiNewtonConverges) {
  // Beyond dense_bfgs_max_variables: the diagonal damped BFGS model.
  PairProblem p = MakePairProblem(700);
  SqpSolver::Options options = OptionsWith(HessianApproximation::kQuasiNewton);
  if (std::getenv("SQP_TEST_VERBOSE") != nullptr) options.verbose = true;
  SolverSummary summary;
  SqpSolver(options).Solve(p.nlp.get(), WarmStart(), &summary);
  ASSERT_TRUE(IsSuccess(summary.termination_type)) << Describe(summary);
  double max_error = 0.0;
  for (size_t j = 0; j < p.x_star.size(); ++j) {
    max_error = std::max(max_error, std::abs(summary.x[j] - p.x_star[j]));
  }
  EXPECT_LE(max_error, 1e-6);
}

TEST(SqpSolver, ManyComplementarityPairsReachLocalOptima) {
  // P pairs min (x - a)^2 + (y - b)^2 s.t. x y = 0, x, y >= 0, the shape of
  // a contact gap times its normal force: an MPCC, no LICQ at any solution.
  // The local solutions of a pair are (max(a, 0), 0) and (0, max(b, 0)) (or
  // the origin when both a, b <= 0); the SQP must end at one of them in
  // every pair.
  const int pairs = 150;
  AutoDiffNlp nlp;
  std::vector<double> a(pairs), b(pairs);
  for (int k = 0; k < pairs; ++k) {
    a[k] = 1.2 * std::sin(0.9 * k + 0.3);
    b[k] = 1.1 * std::cos(0.4 * k);
    const int v = nlp.AddVariables(2, 0.0, hs::kInf, 0.7);
    AddSquaredDistance(&nlp, v, a[k], b[k]);
    AddComplementarity(&nlp, v, 0.0);
  }
  nlp.Finalize();
  for (HessianApproximation h :
       {HessianApproximation::kExact, HessianApproximation::kQuasiNewton}) {
    SqpSolver::Options options = OptionsWith(h);
    if (std::getenv("SQP_TEST_VERBOSE") != nullptr) options.verbose = true;
    SolverSummary summary;
    SqpSolver(options).Solve(&nlp, WarmStart(), &summary);
    ASSERT_TRUE(IsSuccess(summary.termination_type)) << Describe(summary);
    for (int k = 0; k < pairs; ++k) {
      const double x = summary.x[2 * k], y = summary.x[2 * k + 1];
      const bool first =
          std::abs(x - std::max(a[k], 0.0)) < 1e-6 && std::abs(y) < 1e-6;
      const bool second =
          std::abs(x) < 1e-6 && std::abs(y - std::max(b[k], 0.0)) < 1e-6;
      EXPECT_TRUE(first || second) << "pair " << k << ": (" << x << ", " << y
                                   << "), a = " << a[k] << ", b = " << b[k];
    }
  }
}

// Every problem with a known optimum, but HS013, which may also fail
// cleanly (its own test above).
std::vector<hs::TestProblem> ProblemsThatMustConverge() {
  std::vector<hs::TestProblem> result;
  for (const hs::TestProblem& problem : hs::OptimumProblems()) {
    if (problem.name != "hs013") result.push_back(problem);
  }
  return result;
}

INSTANTIATE_TEST_SUITE_P(Hs, SqpOnTable,
                         ::testing::ValuesIn(ProblemsThatMustConverge()),
                         hs::TestProblemName());

}  // namespace
}  // namespace walkopt

namespace walkopt {
namespace {

// min (x1 - 0.1)^2 + x2^2 s.t. x2 = x1^2, x2 = 2 - x1^2, from (0, 0.5):
// at x1 = 0 both rows have the gradient (0, 1) and the values x2 and
// x2 - 2, so the linearization is inconsistent whatever the penalty. The
// solutions are (1, 1), f* = 1.81, and (-1, 1), f* = 2.21.
// The elastic QP must not drive rho to its maximum (issue: |y| <= rho
// then inflates the constraint curvature of H); the penalty steering keeps
// a raised rho only when it reduces the linearized violation.
TEST(SqpSolver, InconsistentLinearizationAtTheStartConverges) {
  AutoDiffNlp nlp;
  const int v = nlp.AddVariables(2, -hs::kInf, hs::kInf, 0.0);
  nlp.SetStartingPoint(v + 1, 0.5);
  nlp.AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        const T dx = x[0] - Constant<T>(0.1);
        f[0] = dx * dx + x[1] * x[1];
        return true;
      },
      {v, v + 1});
  nlp.AddConstraintBlock<2, 2>("parabolas",
                               [](const auto* x, auto* c) {
                                 using T = ScalarOf<decltype(x)>;
                                 c[0] = x[1] - x[0] * x[0];
                                 c[1] = x[1] + x[0] * x[0] - Constant<T>(2.0);
                                 return true;
                               },
                               {v, v + 1}, {0.0, 0.0}, {0.0, 0.0});
  nlp.Finalize();
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  if (std::getenv("SQP_TEST_VERBOSE") != nullptr) options.verbose = true;
  SolverSummary summary;
  SqpSolver(options).Solve(&nlp, WarmStart(), &summary);
  ASSERT_EQ(summary.termination_type, TerminationType::kConverged)
      << Describe(summary);
  // Either local solution (+-1, 1), f = (x1 - 0.1)^2 + 1.
  EXPECT_NEAR(std::abs(summary.x[0]), 1.0, 1e-6);
  EXPECT_NEAR(summary.x[1], 1.0, 1e-6);
  const double dx = summary.x[0] - 0.1;
  EXPECT_NEAR(summary.objective, dx * dx + 1.0, 1e-6);
  EXPECT_TRUE(std::abs(summary.objective - 1.81) < 1e-6 ||
              std::abs(summary.objective - 2.21) < 1e-6);
  double largest_penalty = 0.0;
  for (const IterationSummary& it : summary.iterations) {
    largest_penalty = std::max(largest_penalty, it.penalty);
  }
  EXPECT_LE(largest_penalty, 0.1 * options.max_penalty);
}

}  // namespace
}  // namespace walkopt

namespace walkopt {
namespace {

// The redundant pairs s - 1 = 0, 2 s - 2 = 0, s^2 - 1 = 0 are inconsistent
// when linearized anywhere off s = 1, whatever the penalty: the elastic QP
// relaxes them at every iterate until s = 1, and raising rho would not
// change its step. Without the steering rule rho grows tenfold per elastic
// QP (to ~1e3 here); with it, the only change allowed is the l1 exactness
// rule rho = 1.5 max |y| once the shortcut's multipliers, which start on
// the box |y| = rho of the elastic QP, step just beyond it.
TEST(SqpSolver, RedundantInconsistentRowsKeepTheInitialPenalty) {
  PairProblem p = MakePairProblem(20);
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  if (std::getenv("SQP_TEST_VERBOSE") != nullptr) options.verbose = true;
  SolverSummary summary;
  SqpSolver(options).Solve(p.nlp.get(), WarmStart(), &summary);
  ASSERT_EQ(summary.termination_type, TerminationType::kConverged)
      << Describe(summary);
  for (size_t j = 0; j < p.x_star.size(); ++j) {
    EXPECT_NEAR(summary.x[j], p.x_star[j], 1e-6) << "x[" << j << "]";
  }
  EXPECT_NEAR(summary.objective, p.f_star, 1e-6 * (1.0 + p.f_star));
  double largest_penalty = 0.0;
  for (const IterationSummary& it : summary.iterations) {
    largest_penalty = std::max(largest_penalty, it.penalty);
  }
  EXPECT_LE(largest_penalty, 2.0 * options.initial_penalty);
}

}  // namespace
}  // namespace walkopt

namespace walkopt {
namespace {

// The Maratos example (Nocedal & Wright 2006, Example 15.4):
// min 2 (x1^2 + x2^2 - 1) - x1 s.t. x1^2 + x2^2 = 1, x* = (1, 0), f* = -1,
// y* = -3/2. From a point on the circle near x* the full SQP step raises
// the l1 merit; the second-order correction must restore the full step and
// the fast local convergence.
TEST(SqpSolver, MaratosExampleTakesCorrectedFullSteps) {
  AutoDiffNlp nlp;
  const double theta = 0.3;
  const int v = nlp.AddVariables(2, -hs::kInf, hs::kInf, 0.0);
  nlp.SetStartingPoint(v, std::cos(theta));
  nlp.SetStartingPoint(v + 1, std::sin(theta));
  nlp.AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = ScalarOf<decltype(x)>;
        f[0] =
            Constant<T>(2.0) * (x[0] * x[0] + x[1] * x[1] - Constant<T>(1.0)) -
            x[0];
        return true;
      },
      {v, v + 1});
  nlp.AddConstraintBlock<2, 1>("circle",
                               [](const auto* x, auto* c) {
                                 using T = ScalarOf<decltype(x)>;
                                 c[0] = x[0] * x[0] + x[1] * x[1] -
                                        Constant<T>(1.0);
                                 return true;
                               },
                               {v, v + 1}, {0.0}, {0.0});
  nlp.Finalize();
  SqpSolver::Options options = OptionsWith(HessianApproximation::kExact);
  if (std::getenv("SQP_TEST_VERBOSE") != nullptr) options.verbose = true;
  SolverSummary summary;
  SqpSolver(options).Solve(&nlp, WarmStart(), &summary);
  ASSERT_EQ(summary.termination_type, TerminationType::kConverged)
      << Describe(summary);
  EXPECT_NEAR(summary.x[0], 1.0, 1e-8);
  EXPECT_NEAR(summary.x[1], 0.0, 1e-8);
  EXPECT_NEAR(summary.objective, -1.0, 1e-8);
  ASSERT_EQ(summary.constraint_multipliers.size(), 1u);
  EXPECT_NEAR(summary.constraint_multipliers[0], -1.5, 1e-6);
  int corrected_full_steps = 0;
  for (const IterationSummary& it : summary.iterations) {
    if (it.note.find("soc") != std::string::npos && it.step_length == 1.0) {
      ++corrected_full_steps;
    }
  }
  EXPECT_GE(corrected_full_steps, 1);
  EXPECT_LE(summary.num_iterations, 8);
  ExpectFactorizationsAddUp(summary);
}

}  // namespace
}  // namespace walkopt

// ---- Gauss-Newton Hessian
// -----------------------------------------------------

namespace walkopt {
namespace {

class SqpGaussNewton : public ::testing::TestWithParam<hs::TestProblem> {};

TEST_P(SqpGaussNewton, ReachesTheKnownOptimum) {
  const hs::TestProblem& problem = GetParam();
  auto nlp = problem.make();
  ASSERT_TRUE(nlp->has_residuals());
  std::ostringstream log;
  SqpSolver::Options options = OptionsWith(HessianApproximation::kGaussNewton);
  options.log = &log;
  SolverSummary summary;
  SqpSolver(options).Solve(nlp.get(), WarmStart(), &summary);
  SCOPED_TRACE(log.str());
  ExpectOptimum(problem, summary);
  EXPECT_NE(log.str().find("Gauss-Newton Hessian"), std::string::npos);
  EXPECT_GT(summary.num_hessian_evaluations, 0);
}

// The same problems with the exact Hessian of 1/2 ||r||^2 (J'J plus the
// residuals' curvature, from AddResidualTerm) and with quasi-Newton.
TEST_P(SqpGaussNewton, ExactAndQuasiNewtonReachTheSameOptimum) {
  const hs::TestProblem& problem = GetParam();
  for (HessianApproximation h :
       {HessianApproximation::kExact, HessianApproximation::kQuasiNewton}) {
    SCOPED_TRACE(HessianApproximationToString(h));
    auto nlp = problem.make();
    SolverSummary summary;
    SqpSolver(OptionsWith(h)).Solve(nlp.get(), WarmStart(), &summary);
    ExpectOptimum(problem, summary);
  }
}

INSTANTIATE_TEST_SUITE_P(LeastSquares, SqpGaussNewton,
                         ::testing::ValuesIn(hs::LeastSquaresProblems()),
                         hs::TestProblemName());

// Zero residual at x*: the Gauss-Newton matrix is the exact Hessian there,
// so convergence is as fast as with the exact Hessian (a few iterations on
// Rosenbrock, where the far start costs most of them).
TEST(SqpSolver, GaussNewtonIsFastAtZeroResidual) {
  for (const char* name : {"hs001_ls", "hs006_ls", "hs028_ls", "hs048_ls"}) {
    SCOPED_TRACE(name);
    const hs::TestProblem* problem = nullptr;
    for (const hs::TestProblem& p : hs::LeastSquaresProblems()) {
      if (p.name == name) problem = &p;
    }
    ASSERT_NE(problem, nullptr);
    auto gn_nlp = problem->make();
    auto exact_nlp = problem->make();
    SolverSummary gn, exact;
    SqpSolver(OptionsWith(HessianApproximation::kGaussNewton))
        .Solve(gn_nlp.get(), WarmStart(), &gn);
    SqpSolver(OptionsWith(HessianApproximation::kExact))
        .Solve(exact_nlp.get(), WarmStart(), &exact);
    ASSERT_TRUE(IsSuccess(gn.termination_type)) << Describe(gn);
    ASSERT_TRUE(IsSuccess(exact.termination_type)) << Describe(exact);
    EXPECT_LE(gn.num_iterations, exact.num_iterations + 5);
  }
}

// Residuals linear or zero at x*, curved constraints with nonzero
// multipliers: with the constraints' curvature in the Gauss-Newton matrix
// the SQP converges as Newton does (without it, HS042 took 224 iterations
// and HS027 failed).
TEST(SqpSolver, GaussNewtonKeepsTheConstraintCurvature) {
  for (const char* name : {"hs027_ls", "hs042_ls"}) {
    SCOPED_TRACE(name);
    for (const hs::TestProblem& problem : hs::LeastSquaresProblems()) {
      if (problem.name != name) continue;
      auto nlp = problem.make();
      SolverSummary summary;
      SqpSolver(OptionsWith(HessianApproximation::kGaussNewton))
          .Solve(nlp.get(), WarmStart(), &summary);
      ExpectOptimum(problem, summary);
      EXPECT_LE(summary.num_iterations, 15);
    }
  }
}

TEST(SqpSolver, GaussNewtonWithoutResidualsIsInvalidInput) {
  // HS071's objective is not a sum of squares.
  SolverSummary summary =
      SolveNamed("hs071", OptionsWith(HessianApproximation::kGaussNewton));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_NE(summary.message.find("gauss_newton"), std::string::npos)
      << summary.message;
  EXPECT_NE(summary.message.find("residuals"), std::string::npos)
      << summary.message;
  EXPECT_EQ(summary.num_iterations, 0);

  // An objective term next to a residual term: no least-squares objective.
  AutoDiffNlp mixed;
  mixed.AddVariables(2, -hs::kInf, hs::kInf, 0.5);
  mixed.AddResidualTerm<2, 1>(
      [](const auto* x, auto* r) {
        r[0] = x[0] - x[1];
        return true;
      },
      {0, 1});
  mixed.AddObjectiveTerm<1>(
      [](const auto* x, auto* f) {
        f[0] = x[0] * x[0] * x[0] * x[0];
        return true;
      },
      {0});
  EXPECT_FALSE(mixed.has_residuals());
  SqpSolver(OptionsWith(HessianApproximation::kGaussNewton))
      .Solve(&mixed, WarmStart(), &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_NE(summary.message.find("AddResidualTerm"), std::string::npos)
      << summary.message;
}

// A hand-written NLP around HS028's least-squares form whose declared
// residuals are wrong in one way or another.
class WrongResiduals : public Nlp {
 public:
  enum class Fault { kScaledResiduals, kWrongJacobian, kBadPattern };
  WrongResiduals(Nlp* base, Fault fault) : base_(base), fault_(fault) {}

  int num_variables() const override { return base_->num_variables(); }
  int num_constraints() const override { return base_->num_constraints(); }
  void GetBounds(double* xl, double* xu, double* cl,
                 double* cu) const override {
    base_->GetBounds(xl, xu, cl, cu);
  }
  void GetStartingPoint(double* x) const override {
    base_->GetStartingPoint(x);
  }
  bool EvalObjective(const double* x, double* f) override {
    return base_->EvalObjective(x, f);
  }
  bool EvalGradient(const double* x, double* g) override {
    return base_->EvalGradient(x, g);
  }
  bool EvalConstraints(const double* x, double* c) override {
    return base_->EvalConstraints(x, c);
  }
  int num_jacobian_nonzeros() const override {
    return base_->num_jacobian_nonzeros();
  }
  void GetJacobianStructure(int* rows, int* cols) const override {
    base_->GetJacobianStructure(rows, cols);
  }
  bool EvalJacobian(const double* x, double* values) override {
    return base_->EvalJacobian(x, values);
  }
  bool has_residuals() const override { return true; }
  int num_residuals() const override { return base_->num_residuals(); }
  int num_residual_jacobian_nonzeros() const override {
    return base_->num_residual_jacobian_nonzeros();
  }
  void GetResidualJacobianStructure(int* rows, int* cols) const override {
    base_->GetResidualJacobianStructure(rows, cols);
    if (fault_ == Fault::kBadPattern) cols[0] = num_variables();
  }
  bool EvalResiduals(const double* x, double* r) override {
    if (!base_->EvalResiduals(x, r)) return false;
    if (fault_ == Fault::kScaledResiduals) r[0] *= 2.0;
    return true;
  }
  bool EvalResidualJacobian(const double* x, double* values) override {
    if (!base_->EvalResidualJacobian(x, values)) return false;
    if (fault_ == Fault::kWrongJacobian) values[0] += 1.0;
    return true;
  }

 private:
  Nlp* base_;
  Fault fault_;
};

TEST(SqpSolver, GaussNewtonChecksTheDeclaredResiduals) {
  const hs::TestProblem* problem = nullptr;
  for (const hs::TestProblem& p : hs::LeastSquaresProblems()) {
    if (p.name == "hs028_ls") problem = &p;
  }
  ASSERT_NE(problem, nullptr);
  const std::pair<WrongResiduals::Fault, const char*> cases[] = {
      {WrongResiduals::Fault::kScaledResiduals, "is not 1/2 ||r||^2"},
      {WrongResiduals::Fault::kWrongJacobian, "differs from J_r' r"},
      {WrongResiduals::Fault::kBadPattern, "out of range"},
  };
  for (const auto& [fault, expected] : cases) {
    auto base = problem->make();
    WrongResiduals nlp(base.get(), fault);
    SolverSummary summary;
    SqpSolver(OptionsWith(HessianApproximation::kGaussNewton))
        .Solve(&nlp, WarmStart(), &summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput)
        << summary.message;
    EXPECT_NE(summary.message.find(expected), std::string::npos)
        << summary.message;
  }
}

}  // namespace
}  // namespace walkopt
