// IpoptSolver on the shared test collection: known optima from the
// literature, degenerate and failing problems with their status, and the
// adapter's bookkeeping (multiplier signs, counts, warm start, options, log).
// Without IPOPT in the build, only SolveNlp's "unavailable" report is tested.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "hock_schittkowski.h"
#include "walkopt/autodiff_nlp.h"
#include "walkopt/nlp_solver.h"
#include "walkopt/solver_summary.h"
#include "walkopt/sqp_solver.h"
#include "walkopt/walking_step_options.h"
#include "walkopt/walking_step_problem.h"
#ifdef WALKOPT_WITH_IPOPT
#include "walkopt/ipopt_solver.h"
#endif

namespace walkopt {
namespace {

#ifndef WALKOPT_WITH_IPOPT

TEST(IpoptSolverTest, SolveNlpReportsIpoptUnavailable) {
  EXPECT_FALSE(IsBackendAvailable(SolverBackend::kIpopt));
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  NlpSolverOptions options;
  options.backend = SolverBackend::kIpopt;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("ipopt"), std::string::npos) << error;
  SolverSummary summary;
  EXPECT_FALSE(SolveNlp(nlp.get(), options, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_EQ(summary.backend, "ipopt");
  EXPECT_NE(summary.message.find("without"), std::string::npos)
      << summary.message;
}

#else  // WALKOPT_WITH_IPOPT

double kInf() { return std::numeric_limits<double>::infinity(); }

// max-norm of grad f + J' y - z at the solution, walkopt's sign convention
// (L = f + y'c, z = z_lower - z_upper), relative to max(1, max |grad f|):
// IPOPT's tolerance is on its scaled problem (HS015's gradient is 351).
double StationarityResidual(Nlp* nlp, const SolverSummary& summary) {
  const int n = nlp->num_variables();
  std::vector<double> residual(n);
  EXPECT_TRUE(nlp->EvalGradient(summary.x.data(), residual.data()));
  double gradient = 1.0;
  for (double g : residual) gradient = std::max(gradient, std::abs(g));
  const int nnz = nlp->num_jacobian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  nlp->GetJacobianStructure(rows.data(), cols.data());
  EXPECT_TRUE(nlp->EvalJacobian(summary.x.data(), values.data()));
  for (int k = 0; k < nnz; ++k) {
    residual[cols[k]] += summary.constraint_multipliers[rows[k]] * values[k];
  }
  double norm = 0.0;
  for (int j = 0; j < n; ++j) {
    norm = std::max(norm, std::abs(residual[j] - summary.bound_multipliers[j]));
  }
  return norm / gradient;
}

std::vector<hs::TestProblem> Select(bool (*keep)(const hs::TestProblem&)) {
  std::vector<hs::TestProblem> result;
  for (const hs::TestProblem& problem : hs::AllProblems()) {
    if (keep(problem)) result.push_back(problem);
  }
  return result;
}

bool IsRegularOptimum(const hs::TestProblem& p) {
  return p.outcome == hs::Outcome::kOptimum && !p.degenerate;
}
bool IsQuasiNewtonOptimum(const hs::TestProblem& p) {
  return IsRegularOptimum(p) && p.quasi_newton;
}
bool IsDegenerate(const hs::TestProblem& p) { return p.degenerate; }

// The largest bound or constraint violation at x.
double MaxViolationAt(Nlp* nlp, const std::vector<double>& x) {
  const int n = nlp->num_variables(), m = nlp->num_constraints();
  std::vector<double> xl(n), xu(n), cl(m), cu(m), c(m);
  nlp->GetBounds(xl.data(), xu.data(), cl.data(), cu.data());
  EXPECT_TRUE(nlp->EvalConstraints(x.data(), c.data()));
  double violation = 0.0;
  for (int j = 0; j < n; ++j) {
    violation = std::max({violation, xl[j] - x[j], x[j] - xu[j]});
  }
  for (int i = 0; i < m; ++i) {
    violation = std::max({violation, cl[i] - c[i], c[i] - cu[i]});
  }
  return violation;
}

// The largest finite |bound| of a variable or constraint.
double LargestFiniteBound(Nlp* nlp) {
  const int n = nlp->num_variables(), m = nlp->num_constraints();
  std::vector<double> xl(n), xu(n), cl(m), cu(m);
  nlp->GetBounds(xl.data(), xu.data(), cl.data(), cu.data());
  double largest = 0.0;
  for (const std::vector<double>* v : {&xl, &xu, &cl, &cu}) {
    for (double b : *v) {
      if (std::isfinite(b)) largest = std::max(largest, std::abs(b));
    }
  }
  return largest;
}

void ExpectConsistentSummary(Nlp* nlp, const SolverSummary& summary) {
  EXPECT_EQ(summary.backend, "ipopt");
  ASSERT_EQ(static_cast<int>(summary.x.size()), nlp->num_variables());
  // The objective and violation are those of the returned point, not of
  // IPOPT's last iterate inside its relaxed bounds.
  double f = 0.0;
  EXPECT_TRUE(nlp->EvalObjective(summary.x.data(), &f));
  EXPECT_EQ(summary.objective, f);
  EXPECT_EQ(summary.max_constraint_violation, MaxViolationAt(nlp, summary.x));
  EXPECT_EQ(static_cast<int>(summary.constraint_multipliers.size()),
            nlp->num_constraints());
  EXPECT_EQ(static_cast<int>(summary.bound_multipliers.size()),
            nlp->num_variables());
  // IPOPT reports iterate 0 through the last one to the callback.
  EXPECT_EQ(static_cast<int>(summary.iterations.size()),
            summary.num_iterations + 1);
  EXPECT_GT(summary.num_objective_evaluations, 0);
  EXPECT_GT(summary.num_gradient_evaluations, 0);
  if (nlp->num_constraints() > 0) {
    EXPECT_GT(summary.num_constraint_evaluations, 0);
    EXPECT_GT(summary.num_jacobian_evaluations, 0);
  }
  EXPECT_EQ(summary.num_factorizations, -1);
  EXPECT_GE(summary.evaluation_seconds, 0.0);
  EXPECT_GE(summary.linear_solver_seconds, 0.0);
  EXPECT_GE(summary.other_seconds, 0.0);
  EXPECT_NEAR(summary.evaluation_seconds + summary.linear_solver_seconds +
                  summary.other_seconds,
              summary.total_seconds, 1e-9);
}

class IpoptOptimumTest : public ::testing::TestWithParam<hs::TestProblem> {};

TEST_P(IpoptOptimumTest, ExactHessianReachesKnownOptimum) {
  const hs::TestProblem& problem = GetParam();
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  SolverSummary summary;
  IpoptSolver solver;
  ASSERT_TRUE(solver.Solve(nlp.get(), WarmStart(), &summary))
      << summary.FullReport();
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged);
  EXPECT_EQ(hs::OptimumMismatch(problem, summary.x, summary.objective), "");
  // IPOPT relaxes bounds by bound_relax_factor (1e-8) * max(1, |bound|):
  // 2e-5 at HS114's x5 <= 2000.
  EXPECT_LE(summary.max_constraint_violation,
            std::max(1e-6, 1e-8 * LargestFiniteBound(nlp.get())));
  EXPECT_GT(summary.num_hessian_evaluations, 0);
  EXPECT_LE(StationarityResidual(nlp.get(), summary), 1e-6);
  ExpectConsistentSummary(nlp.get(), summary);
}

INSTANTIATE_TEST_SUITE_P(Collection, IpoptOptimumTest,
                         ::testing::ValuesIn(Select(IsRegularOptimum)),
                         hs::TestProblemName());

class IpoptQuasiNewtonTest : public ::testing::TestWithParam<hs::TestProblem> {
};

TEST_P(IpoptQuasiNewtonTest, LimitedMemoryReachesKnownOptimum) {
  const hs::TestProblem& problem = GetParam();
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  IpoptSolver::Options options;
  options.hessian = HessianApproximation::kQuasiNewton;
  SolverSummary summary;
  ASSERT_TRUE(IpoptSolver(options).Solve(nlp.get(), WarmStart(), &summary))
      << summary.FullReport();
  EXPECT_EQ(hs::OptimumMismatch(problem, summary.x, summary.objective), "");
  EXPECT_EQ(summary.num_hessian_evaluations, 0);
  ExpectConsistentSummary(nlp.get(), summary);
}

INSTANTIATE_TEST_SUITE_P(Collection, IpoptQuasiNewtonTest,
                         ::testing::ValuesIn(Select(IsQuasiNewtonOptimum)),
                         hs::TestProblemName());

// Both backends through SolveNlp, same options: the same optimum, to the
// problem's tolerance, on every problem with a known optimum.
class BackendAgreementTest : public ::testing::TestWithParam<hs::TestProblem> {
};

TEST_P(BackendAgreementTest, SqpAndIpoptReachTheSameOptimum) {
  const hs::TestProblem& problem = GetParam();
  SolverSummary results[2];
  const SolverBackend backends[2] = {SolverBackend::kSqp,
                                     SolverBackend::kIpopt};
  for (int b = 0; b < 2; ++b) {
    std::unique_ptr<AutoDiffNlp> nlp = problem.make();
    NlpSolverOptions options;
    options.backend = backends[b];
    options.max_iterations = 500;
    SolveNlp(nlp.get(), options, WarmStart(), &results[b]);
  }
  // A degenerate problem may end in a reported failure instead (issue 4:
  // "convergence to the known point or a clean, reported failure").
  if (problem.degenerate) {
    for (const SolverSummary& result : results) {
      if (!IsSuccess(result.termination_type)) {
        EXPECT_FALSE(result.message.empty());
        return;
      }
    }
  }
  ASSERT_TRUE(IsSuccess(results[0].termination_type))
      << results[0].FullReport();
  ASSERT_TRUE(IsSuccess(results[1].termination_type))
      << results[1].FullReport();
  if (problem.degenerate) {
    // Each may stop anywhere within its tolerance of a degenerate x*: both
    // are held to x* rather than to each other.
    for (const SolverSummary& result : results) {
      EXPECT_EQ(hs::OptimumMismatch(problem, result.x, result.objective), "")
          << result.FullReport();
    }
    return;
  }
  hs::TestProblem at_ipopt = problem;
  at_ipopt.x_star = results[1].x;
  at_ipopt.f_star = results[1].objective;
  EXPECT_EQ(hs::OptimumMismatch(at_ipopt, results[0].x, results[0].objective),
            "");
}

INSTANTIATE_TEST_SUITE_P(Collection, BackendAgreementTest,
                         ::testing::ValuesIn(hs::OptimumProblems()),
                         hs::TestProblemName());

// Degenerate problems: the known optimum, or a reported failure; never a
// wrong "success" and never a hang (the iteration limit bounds the run).
class IpoptDegenerateTest : public ::testing::TestWithParam<hs::TestProblem> {};

TEST_P(IpoptDegenerateTest, ReachesOptimumOrReportsFailure) {
  const hs::TestProblem& problem = GetParam();
  for (HessianApproximation hessian :
       {HessianApproximation::kExact, HessianApproximation::kQuasiNewton}) {
    SCOPED_TRACE(HessianApproximationToString(hessian));
    std::unique_ptr<AutoDiffNlp> nlp = problem.make();
    IpoptSolver::Options options;
    options.hessian = hessian;
    options.max_iterations = 500;
    SolverSummary summary;
    const bool success =
        IpoptSolver(options).Solve(nlp.get(), WarmStart(), &summary);
    EXPECT_EQ(success, IsSuccess(summary.termination_type));
    EXPECT_FALSE(summary.message.empty());
    if (success) {
      EXPECT_EQ(hs::OptimumMismatch(problem, summary.x, summary.objective), "")
          << summary.FullReport();
    }
    std::printf("%s (%s): %s\n", problem.name.c_str(),
                HessianApproximationToString(hessian),
                summary.BriefReport().c_str());
  }
}

INSTANTIATE_TEST_SUITE_P(Collection, IpoptDegenerateTest,
                         ::testing::ValuesIn(Select(IsDegenerate)),
                         hs::TestProblemName());

TEST(IpoptSolverTest, InfeasibleProblemIsReportedLocallyInfeasible) {
  const hs::TestProblem& problem = hs::ProblemNamed("infeasible");
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  SolverSummary summary;
  EXPECT_FALSE(IpoptSolver().Solve(nlp.get(), WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kLocallyInfeasible)
      << summary.FullReport();
  EXPECT_GT(summary.max_constraint_violation, 0.1);
}

TEST(IpoptSolverTest, UnboundedProblemIsReportedDiverging) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("unbounded").make();
  SolverSummary summary;
  EXPECT_FALSE(IpoptSolver().Solve(nlp.get(), WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kDiverging)
      << summary.FullReport();
}

// With every variable fixed IPOPT returns before its iteration 0; the
// summary still holds f and the violation at the fixed point.
TEST(IpoptSolverTest, AllVariablesFixedReportsTheFixedPoint) {
  AutoDiffNlp nlp;
  nlp.AddVariables({1.0, 2.0}, {1.0, 2.0}, {1.0, 2.0}, "x");
  nlp.AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        f[0] = x[0] * x[0] + x[1] * x[1];
        return true;
      },
      {0, 1});
  SolverSummary summary;
  EXPECT_TRUE(IpoptSolver().Solve(&nlp, WarmStart(), &summary))
      << summary.FullReport();
  EXPECT_EQ(summary.x, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(summary.objective, 5.0);
  EXPECT_EQ(summary.max_constraint_violation, 0.0);
}

// IPOPT moves its last iterate back onto the bound x = 1, where f cannot
// be evaluated: no success with an objective it never had there.
TEST(IpoptSolverTest, AReturnedPointThatCannotBeEvaluatedIsNoSuccess) {
  AutoDiffNlp nlp;
  nlp.AddVariables(1, 1.0, 10.0, 5.0);
  nlp.AddObjectiveTerm<1>(
      [](const auto* x, auto* f) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(x)>>;
        f[0] = x[0] == Constant<T>(1.0) ? x[0] / Constant<T>(0.0) : x[0] * x[0];
        return true;
      },
      {0});
  SolverSummary summary;
  EXPECT_FALSE(IpoptSolver().Solve(&nlp, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError)
      << summary.FullReport();
  EXPECT_EQ(summary.x, std::vector<double>{1.0});
  EXPECT_TRUE(std::isnan(summary.objective));
  EXPECT_TRUE(std::isnan(summary.stationarity));
}

// IPOPT's limited-memory run on a row given twice (m = n) reports
// convergence at (3, -1), f = 4, with its own dual infeasibility 3 above
// dual_inf_tol: the adapter reports what its numbers say, not the status.
TEST(IpoptSolverTest, ConvergenceItsNumbersContradictIsRefused) {
  AutoDiffNlp nlp;
  nlp.AddVariables(2, -hs::kInf, hs::kInf, 0.0);
  nlp.AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(x)>>;
        const T a = x[0] - Constant<T>(3.0), b = x[1] - Constant<T>(1.0);
        f[0] = a * a + b * b;
        return true;
      },
      {0, 1});
  for (int copy = 0; copy < 2; ++copy) {
    nlp.AddConstraintBlock<2, 1>("sum",
                                 [](const auto* x, auto* c) {
                                   c[0] = x[0] + x[1];
                                   return true;
                                 },
                                 {0, 1}, {2.0}, {2.0});
  }
  IpoptSolver::Options options;
  options.hessian = HessianApproximation::kQuasiNewton;
  SolverSummary summary;
  const bool success = IpoptSolver(options).Solve(&nlp, WarmStart(), &summary);
  // Converged only where the point is the solution (2, 0), f = 2.
  if (success) {
    EXPECT_NEAR(summary.objective, 2.0, 1e-6) << summary.FullReport();
    EXPECT_LE(summary.unscaled_stationarity, options.dual_inf_tol);
  } else {
    EXPECT_EQ(summary.termination_type, TerminationType::kNumericalFailure);
    EXPECT_NE(summary.message.find("dual_inf_tol"), std::string::npos)
        << summary.message;
  }
}

// ---- Adapter behaviour
// -------------------------------------------------------

// An ipopt.opt in the working directory would be read by a default IPOPT
// application; the solver must ignore it.
TEST(IpoptSolverTest, IgnoresStrayOptionsFile) {
  {
    std::ofstream file("ipopt.opt");
    file << "max_iter 0\nhessian_approximation limited-memory\n";
  }
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  SolverSummary summary;
  const bool success = IpoptSolver().Solve(nlp.get(), WarmStart(), &summary);
  std::remove("ipopt.opt");
  ASSERT_TRUE(success) << summary.FullReport();
  EXPECT_GT(summary.num_iterations, 0);
  EXPECT_GT(summary.num_hessian_evaluations, 0);
}

TEST(IpoptSolverTest, WarmStartFromTheSolutionNeedsFewerIterations) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  SolverSummary cold;
  ASSERT_TRUE(IpoptSolver().Solve(nlp.get(), WarmStart(), &cold));
  WarmStart start;
  start.x = cold.x;
  start.constraint_multipliers = cold.constraint_multipliers;
  start.bound_multipliers = cold.bound_multipliers;
  SolverSummary warm;
  ASSERT_TRUE(IpoptSolver().Solve(nlp.get(), start, &warm))
      << warm.FullReport();
  EXPECT_LT(warm.num_iterations, cold.num_iterations);
  EXPECT_EQ(hs::OptimumMismatch(problem, warm.x, warm.objective), "");
}

// The walking step's case B, where IPOPT's own warm-start defaults (a push
// of 1e-3 into the bounds, the barrier again at mu = 0.1) left its solution
// for another optimum, 139 iterations away.
TEST(IpoptSolverTest, WarmStartFromTheSolutionStaysThere) {
  const WalkingStepOptions options;
  WalkingStepProblem problem(options, options.contact.contact_sharpness,
                             options.contact.sliding_sharpness);
  NlpSolverOptions ipopt = options.solver;
  ipopt.backend = SolverBackend::kIpopt;
  SolverSummary cold, warm;
  ASSERT_TRUE(SolveNlp(&problem.nlp(), ipopt,
                       WarmStart{problem.InitialGuess(), {}, {}}, &cold))
      << cold.FullReport();
  ASSERT_TRUE(SolveNlp(
      &problem.nlp(), ipopt,
      WarmStart{cold.x, cold.constraint_multipliers, cold.bound_multipliers},
      &warm))
      << warm.FullReport();
  EXPECT_LE(warm.num_iterations, 5);
  // At IPOPT's default tolerances its objective is accurate to about 5e-5
  // (docs/performance.md, "IPOPT's objective at its returned point"); the
  // other optima are further apart than that.
  EXPECT_NEAR(warm.objective, cold.objective, 1e-4 * cold.objective);
}

TEST(IpoptSolverTest, IterationLimit) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  IpoptSolver::Options options;
  options.max_iterations = 2;
  SolverSummary summary;
  EXPECT_FALSE(IpoptSolver(options).Solve(nlp.get(), WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kIterationLimit);
  EXPECT_EQ(summary.num_iterations, 2);
  EXPECT_EQ(summary.x.size(), 4u);
}

// The time limit's outcome names the limit, whichever of IPOPT's own CPU
// time test or walkopt's wall-time test stops it first.
TEST(IpoptSolverTest, TimeLimitIsReportedWithTheLimit) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  IpoptSolver::Options options;
  options.max_seconds = 1e-12;
  SolverSummary summary;
  EXPECT_FALSE(IpoptSolver(options).Solve(nlp.get(), WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kTimeLimit)
      << summary.message;
  EXPECT_NE(summary.message.find("exceeded (limit 1e-12 s)"), std::string::npos)
      << summary.message;
}

// +inf is no time limit (IPOPT is given its own "no limit", a finite
// value); NaN, 0 and negatives are refused.
TEST(IpoptSolverTest, InfiniteMaxSecondsIsNoTimeLimit) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  IpoptSolver::Options options;
  options.max_seconds = kInf();
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  SolverSummary summary;
  ASSERT_TRUE(IpoptSolver(options).Solve(nlp.get(), WarmStart(), &summary))
      << summary.message;
  EXPECT_EQ(hs::OptimumMismatch(problem, summary.x, summary.objective), "");
  for (double bad : {0.0, -1.0, -kInf(), std::nan("")}) {
    options.max_seconds = bad;
    EXPECT_FALSE(options.IsValid(&error)) << bad;
    EXPECT_NE(error.find("max_seconds"), std::string::npos) << error;
  }
}

TEST(IpoptSolverTest, InvalidInputIsReportedNotThrown) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  SolverSummary summary;
  IpoptSolver::Options bad;
  bad.tolerance = -1.0;
  EXPECT_FALSE(IpoptSolver(bad).Solve(nlp.get(), WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_NE(summary.message.find("tolerance"), std::string::npos);

  WarmStart wrong_size;
  wrong_size.x = {1.0, 2.0};
  EXPECT_FALSE(IpoptSolver().Solve(nlp.get(), wrong_size, &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_NE(summary.message.find("warm start"), std::string::npos);

  EXPECT_FALSE(IpoptSolver().Solve(nullptr, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);

  IpoptSolver::Options unknown_solver;
  unknown_solver.linear_solver = "no_such_solver";
  EXPECT_FALSE(
      IpoptSolver(unknown_solver).Solve(nlp.get(), WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput)
      << summary.message;
}

TEST(IpoptSolverTest, InconsistentBoundsAreInvalidInput) {
  AutoDiffNlp nlp;
  nlp.AddVariables(2, -1.0, 1.0, 0.0);
  nlp.AddObjectiveTerm<2>(
      [](const auto* x, auto* f) {
        f[0] = x[0] * x[0] + x[1] * x[1];
        return true;
      },
      {0, 1});
  // Three equalities on two variables: IPOPT has too few degrees of freedom.
  nlp.AddConstraintBlock<2, 3>("overdetermined",
                               [](const auto* x, auto* c) {
                                 c[0] = x[0];
                                 c[1] = x[1];
                                 c[2] = x[0] + x[1];
                                 return true;
                               },
                               {0, 1}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  SolverSummary summary;
  EXPECT_FALSE(IpoptSolver().Solve(&nlp, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput)
      << summary.FullReport();
}

TEST(IpoptSolverTest, UnevaluableStartingPointIsAnEvaluationError) {
  AutoDiffNlp nlp;
  nlp.AddVariables(1, -kInf(), kInf(), -1.0);
  nlp.AddObjectiveTerm<1>(
      [](const auto* x, auto* f) {
        using std::log;
        if (!(x[0] >
              Constant<std::remove_cv_t<std::remove_pointer_t<decltype(x)>>>(
                  0.0))) {
          return false;
        }
        f[0] = x[0] - log(x[0]);
        return true;
      },
      {0});
  SolverSummary summary;
  EXPECT_FALSE(IpoptSolver().Solve(&nlp, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError)
      << summary.FullReport();
}

struct ThrowingObjective {
  template <class T>
  bool operator()(const T* x, T* f) const {
    if (x[0] < Constant<T>(0.5)) throw std::runtime_error("model exploded");
    f[0] = (x[0] - Constant<T>(0.25)) * (x[0] - Constant<T>(0.25));
    return true;
  }
};

TEST(IpoptSolverTest, ExceptionInTheNlpBecomesAnEvaluationError) {
  AutoDiffNlp nlp;
  nlp.AddVariables(1, -kInf(), kInf(), 2.0);
  nlp.AddObjectiveTerm<1>(ThrowingObjective(), {0});
  SolverSummary summary;
  EXPECT_FALSE(IpoptSolver().Solve(&nlp, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError);
  EXPECT_NE(summary.message.find("model exploded"), std::string::npos)
      << summary.message;
}

TEST(IpoptSolverTest, LogGoesToTheStreamAndNothingToStdout) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  std::ostringstream log;
  IpoptSolver::Options options;
  options.log = &log;
  SolverSummary summary;
  ::testing::internal::CaptureStdout();
  const bool success =
      IpoptSolver(options).Solve(nlp.get(), WarmStart(), &summary);
  const std::string stdout_text = ::testing::internal::GetCapturedStdout();
  ASSERT_TRUE(success);
  EXPECT_EQ(stdout_text, "");
  EXPECT_NE(log.str().find("iter    objective"), std::string::npos)
      << log.str();
  EXPECT_NE(log.str().find("EXIT: Optimal Solution Found."), std::string::npos);
}

TEST(IpoptSolverTest, QuietByDefault) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  SolverSummary summary;
  ::testing::internal::CaptureStdout();
  const bool success = IpoptSolver().Solve(nlp.get(), WarmStart(), &summary);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_TRUE(success);
}

TEST(IpoptSolverTest, SolveNlpMapsTheCommonOptions) {
  EXPECT_TRUE(IsBackendAvailable(SolverBackend::kIpopt));
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  NlpSolverOptions options;
  options.backend = SolverBackend::kIpopt;
  SolverSummary summary;
  ASSERT_TRUE(SolveNlp(nlp.get(), options, WarmStart(), &summary));
  EXPECT_EQ(summary.backend, "ipopt");
  EXPECT_EQ(hs::OptimumMismatch(problem, summary.x, summary.objective), "");

  options.max_iterations = 1;
  EXPECT_FALSE(SolveNlp(nlp.get(), options, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kIterationLimit);

  options.max_iterations = 3000;
  options.hessian = HessianApproximation::kQuasiNewton;
  ASSERT_TRUE(SolveNlp(nlp.get(), options, WarmStart(), &summary));
  EXPECT_EQ(summary.num_hessian_evaluations, 0);
}

// ---- Gauss-Newton Hessian
// ----------------------------------------------------

// IPOPT runs the Gauss-Newton matrix as its "exact" Hessian: the known
// optimum, and the SQP's point with the same Hessian.
class IpoptGaussNewtonTest : public ::testing::TestWithParam<hs::TestProblem> {
};

TEST_P(IpoptGaussNewtonTest, ReachesKnownOptimumAsTheSqpDoes) {
  const hs::TestProblem& problem = GetParam();
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  IpoptSolver::Options options;
  options.hessian = HessianApproximation::kGaussNewton;
  SolverSummary summary;
  ASSERT_TRUE(IpoptSolver(options).Solve(nlp.get(), WarmStart(), &summary))
      << summary.FullReport();
  EXPECT_EQ(summary.termination_type, TerminationType::kConverged);
  EXPECT_EQ(hs::OptimumMismatch(problem, summary.x, summary.objective), "");
  EXPECT_LE(summary.max_constraint_violation, 1e-6);
  EXPECT_GT(summary.num_hessian_evaluations, 0);
  EXPECT_LE(StationarityResidual(nlp.get(), summary), 1e-6);
  ExpectConsistentSummary(nlp.get(), summary);

  std::unique_ptr<AutoDiffNlp> sqp_nlp = problem.make();
  SqpSolver::Options sqp_options;
  sqp_options.hessian = HessianApproximation::kGaussNewton;
  SolverSummary sqp;
  ASSERT_TRUE(SqpSolver(sqp_options).Solve(sqp_nlp.get(), WarmStart(), &sqp))
      << sqp.FullReport();
  hs::TestProblem at_ipopt = problem;
  at_ipopt.x_star = summary.x;
  at_ipopt.f_star = summary.objective;
  EXPECT_EQ(hs::OptimumMismatch(at_ipopt, sqp.x, sqp.objective), "");
}

INSTANTIATE_TEST_SUITE_P(LeastSquares, IpoptGaussNewtonTest,
                         ::testing::ValuesIn(hs::LeastSquaresProblems()),
                         hs::TestProblemName());

TEST(IpoptSolverTest, GaussNewtonWithoutResidualsIsInvalidInput) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  NlpSolverOptions options;
  options.backend = SolverBackend::kIpopt;
  options.hessian = HessianApproximation::kGaussNewton;
  ASSERT_TRUE(options.IsValid(nullptr));
  SolverSummary summary;
  EXPECT_FALSE(SolveNlp(nlp.get(), options, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_EQ(summary.backend, "ipopt");
  EXPECT_NE(summary.message.find("gauss_newton"), std::string::npos)
      << summary.message;
  EXPECT_EQ(summary.num_iterations, 0);
}

// ---- Threads
// -------------------------------------------------------------------

// IPOPT 3.11 with sequential MUMPS keeps global state: concurrent solves
// crashed (segfault) before the adapter serialized them. Four threads solve
// HS071 at once, several times each; every result must be the optimum.
TEST(IpoptSolverTest, ConcurrentSolvesAreSerializedAndCorrect) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  constexpr int kThreads = 4;
  constexpr int kSolvesPerThread = 5;
  std::vector<SolverSummary> results(kThreads * kSolvesPerThread);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&problem, &results, t] {
      for (int s = 0; s < kSolvesPerThread; ++s) {
        std::unique_ptr<AutoDiffNlp> nlp = problem.make();
        IpoptSolver().Solve(nlp.get(), WarmStart(),
                            &results[t * kSolvesPerThread + s]);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (size_t r = 0; r < results.size(); ++r) {
    SCOPED_TRACE("solve " + std::to_string(r));
    EXPECT_EQ(results[r].termination_type, TerminationType::kConverged)
        << results[r].message;
    EXPECT_EQ(hs::OptimumMismatch(problem, results[r].x, results[r].objective),
              "");
    // Each summary counts only its own solve's iterations.
    EXPECT_EQ(results[r].num_iterations, results[0].num_iterations);
    EXPECT_EQ(results[r].x, results[0].x);
  }
}

#endif  // WALKOPT_WITH_IPOPT

}  // namespace
}  // namespace walkopt
