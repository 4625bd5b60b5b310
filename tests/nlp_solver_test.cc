// The backend-neutral layer: enum names, NlpSolverOptions validation,
// SolveNlp's input checks and exception safety, and the summary reports.
#include "walkopt/nlp_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "hock_schittkowski.h"
#include "walkopt/autodiff_nlp.h"
#include "walkopt/solver_summary.h"
#include "walkopt/sqp_solver.h"
#include "walkopt/walking_step_options.h"

namespace walkopt {
namespace {

const TerminationType kAllTerminationTypes[] = {
    TerminationType::kConverged,         TerminationType::kAcceptable,
    TerminationType::kLocallyInfeasible, TerminationType::kIterationLimit,
    TerminationType::kTimeLimit,         TerminationType::kEvaluationError,
    TerminationType::kNumericalFailure,  TerminationType::kInvalidInput,
    TerminationType::kDiverging,
};

TEST(TerminationTypeTest, NamesRoundTripAndAreDistinct) {
  std::set<std::string> names;
  for (TerminationType type : kAllTerminationTypes) {
    const std::string name = TerminationTypeToString(type);
    EXPECT_TRUE(names.insert(name).second) << name;
    TerminationType parsed = TerminationType::kDiverging;
    if (type == TerminationType::kDiverging) {
      parsed = TerminationType::kConverged;
    }
    ASSERT_TRUE(StringToTerminationType(name, &parsed)) << name;
    EXPECT_EQ(parsed, type);
  }
  EXPECT_STREQ(TerminationTypeToString(TerminationType::kLocallyInfeasible),
               "locally_infeasible");
  TerminationType unchanged = TerminationType::kTimeLimit;
  EXPECT_FALSE(StringToTerminationType("Converged", &unchanged));
  EXPECT_FALSE(StringToTerminationType("", &unchanged));
  EXPECT_EQ(unchanged, TerminationType::kTimeLimit);
}

TEST(TerminationTypeTest, OnlyConvergedAndAcceptableAreSuccesses) {
  for (TerminationType type : kAllTerminationTypes) {
    EXPECT_EQ(IsSuccess(type), type == TerminationType::kConverged ||
                                   type == TerminationType::kAcceptable)
        << TerminationTypeToString(type);
  }
}

TEST(SolverBackendTest, NamesRoundTrip) {
  for (SolverBackend backend : {SolverBackend::kSqp, SolverBackend::kIpopt}) {
    SolverBackend parsed = backend == SolverBackend::kSqp
                               ? SolverBackend::kIpopt
                               : SolverBackend::kSqp;
    ASSERT_TRUE(StringToSolverBackend(SolverBackendToString(backend), &parsed));
    EXPECT_EQ(parsed, backend);
  }
  SolverBackend unchanged = SolverBackend::kIpopt;
  EXPECT_FALSE(StringToSolverBackend("snopt", &unchanged));
  EXPECT_EQ(unchanged, SolverBackend::kIpopt);
  EXPECT_TRUE(IsBackendAvailable(SolverBackend::kSqp));
#ifdef WALKOPT_WITH_IPOPT
  EXPECT_TRUE(IsBackendAvailable(SolverBackend::kIpopt));
#else
  EXPECT_FALSE(IsBackendAvailable(SolverBackend::kIpopt));
#endif
}

TEST(HessianApproximationTest, NamesRoundTrip) {
  HessianApproximation h = HessianApproximation::kExact;
  ASSERT_TRUE(StringToHessianApproximation("quasi_newton", &h));
  EXPECT_EQ(h, HessianApproximation::kQuasiNewton);
  ASSERT_TRUE(StringToHessianApproximation("exact", &h));
  EXPECT_EQ(h, HessianApproximation::kExact);
  EXPECT_STREQ(HessianApproximationToString(HessianApproximation::kQuasiNewton),
               "quasi_newton");
  ASSERT_TRUE(StringToHessianApproximation("gauss_newton", &h));
  EXPECT_EQ(h, HessianApproximation::kGaussNewton);
  EXPECT_STREQ(HessianApproximationToString(HessianApproximation::kGaussNewton),
               "gauss_newton");
  ASSERT_TRUE(StringToHessianApproximation("exact", &h));
  EXPECT_FALSE(StringToHessianApproximation("bfgs", &h));
  EXPECT_EQ(h, HessianApproximation::kExact);
}

TEST(NlpSolverOptionsTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(NlpSolverOptions().IsValid(&error)) << error;
  EXPECT_TRUE(NlpSolverOptions().IsValid(nullptr));
}

TEST(NlpSolverOptionsTest, EachBadFieldIsNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    void (*spoil)(NlpSolverOptions*, double, double);
  };
  const Case cases[] = {
      {"tolerance",
       [](NlpSolverOptions* o, double, double) { o->tolerance = 0; }},
      {"tolerance",
       [](NlpSolverOptions* o, double n, double) { o->tolerance = n; }},
      {"constraint_tolerance", [](NlpSolverOptions* o, double,
                                  double) { o->constraint_tolerance = -1; }},
      {"acceptable_tolerance",
       [](NlpSolverOptions* o, double, double) {
         o->acceptable_tolerance = 1e-10;  // below tolerance
       }},
      {"max_iterations",
       [](NlpSolverOptions* o, double, double) { o->max_iterations = -1; }},
      {"max_seconds",
       [](NlpSolverOptions* o, double, double) { o->max_seconds = 0; }},
      {"max_seconds",
       [](NlpSolverOptions* o, double, double) { o->max_seconds = -1; }},
      {"max_seconds",
       [](NlpSolverOptions* o, double n, double) { o->max_seconds = n; }},
      {"max_seconds",
       [](NlpSolverOptions* o, double, double i) { o->max_seconds = -i; }},
      {"qp_tolerance_forcing", [](NlpSolverOptions* o, double,
                                  double) { o->qp_tolerance_forcing = -1; }},
      {"qp_tolerance_forcing", [](NlpSolverOptions* o, double n,
                                  double) { o->qp_tolerance_forcing = n; }},
      {"qp_shortcut_stall_repairs",
       [](NlpSolverOptions* o, double, double) {
         o->qp_shortcut_stall_repairs = -1;
       }},
      {"qp_shortcut_block_solves",
       [](NlpSolverOptions* o, double, double) {
         o->qp_shortcut_block_solves = -1;
       }},
      {"qp_shortcut_block_min_variables",
       [](NlpSolverOptions* o, double, double) {
         o->qp_shortcut_block_min_variables = -1;
       }},
      {"ipopt_bound_relax_factor",
       [](NlpSolverOptions* o, double, double) {
         o->ipopt_bound_relax_factor = -1;
       }},
      {"ipopt_bound_relax_factor",
       [](NlpSolverOptions* o, double n, double) {
         o->ipopt_bound_relax_factor = n;
       }},
      {"hessian_regularization_decreases",
       [](NlpSolverOptions* o, double, double) {
         o->hessian_regularization_decreases = -1;
       }},
  };
  for (const Case& c : cases) {
    NlpSolverOptions options;
    c.spoil(&options, nan, inf);
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << c.field;
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
  }
}

// qp_tolerance_forcing reaches the SQP backend: on hs071 its inexact QPs
// save interior-point factorizations, and the known optimum is reached.
TEST(SolveNlpTest, QpToleranceForcingReachesTheSqpBackend) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  SolverSummary exact, inexact;
  for (SolverSummary* summary : {&exact, &inexact}) {
    std::unique_ptr<AutoDiffNlp> nlp = problem.make();
    NlpSolverOptions options;
    options.qp_tolerance_forcing = summary == &inexact ? 1e-6 : 0.0;
    ASSERT_TRUE(SolveNlp(nlp.get(), options, WarmStart(), summary))
        << summary->message;
    EXPECT_NEAR(summary->objective, problem.f_star, 1e-6 * problem.f_star);
  }
  EXPECT_LT(inexact.num_factorizations, exact.num_factorizations);
}

// On for SolveNlp, off for the walking step, whose continuation restarts
// its failed stages itself.
TEST(SolveNlpTest, TheRestartWhenInfeasibleReachesTheSqpBackend) {
  const hs::TestProblem problem = hs::Hs106Problem();
  NlpSolverOptions options;
  ASSERT_TRUE(options.restart_when_infeasible);
  SolverSummary restarted, not_restarted;
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  EXPECT_TRUE(SolveNlp(nlp.get(), options, WarmStart(), &restarted))
      << restarted.message;
  EXPECT_NEAR(restarted.objective, problem.f_star, 1e-6 * problem.f_star);
  options.restart_when_infeasible = false;
  nlp = problem.make();
  EXPECT_FALSE(SolveNlp(nlp.get(), options, WarmStart(), &not_restarted));
  EXPECT_EQ(not_restarted.termination_type,
            TerminationType::kLocallyInfeasible);
  EXPECT_FALSE(WalkingStepOptions().solver.restart_when_infeasible);
}

// max_seconds = +inf is no time limit, on every backend.
TEST(SolveNlpTest, InfiniteMaxSecondsIsNoTimeLimit) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  for (SolverBackend backend : {SolverBackend::kSqp, SolverBackend::kIpopt}) {
    if (!IsBackendAvailable(backend)) continue;
    NlpSolverOptions options;
    options.backend = backend;
    options.max_seconds = std::numeric_limits<double>::infinity();
    std::string error;
    EXPECT_TRUE(options.IsValid(&error)) << error;
    std::unique_ptr<AutoDiffNlp> nlp = problem.make();
    SolverSummary summary;
    EXPECT_TRUE(SolveNlp(nlp.get(), options, WarmStart(), &summary))
        << SolverBackendToString(backend) << ": " << summary.message;
    EXPECT_EQ(summary.termination_type, TerminationType::kConverged)
        << SolverBackendToString(backend);
  }
}

TEST(SolveNlpTest, InvalidInputIsReported) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  NlpSolverOptions options;
  options.tolerance = -1.0;
  SolverSummary summary;
  EXPECT_FALSE(SolveNlp(nlp.get(), options, WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_EQ(summary.backend, "sqp");
  EXPECT_NE(summary.message.find("solver.tolerance"), std::string::npos)
      << summary.message;

  EXPECT_FALSE(SolveNlp(nullptr, NlpSolverOptions(), WarmStart(), &summary));
  EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
  EXPECT_FALSE(SolveNlp(nlp.get(), NlpSolverOptions(), WarmStart(), nullptr));
}

// min x0^2 + x1^2 s.t. x0 + x1 = 1 (optimum x = (0.5, 0.5)), written
// directly against Nlp so that its sizes, bounds and patterns can be wrong.
class MalformedNlp : public Nlp {
 public:
  enum class Fault {
    kNone,
    kJacobianRowOutOfRange,
    kJacobianColumnOutOfRange,
    kHessianAboveDiagonal,
    kHessianOutOfRange,
    kCrossedVariableBounds,
    kNanVariableBound,
    kCrossedConstraintBounds,
    kNanGradient,  // derivatives that report success with a NaN
    kNanJacobian,
    kNanHessian,
    kOutOfMemory,  // an allocation fails where the pattern is read
  };
  explicit MalformedNlp(Fault fault) : fault_(fault) {}

  int num_variables() const override { return 2; }
  int num_constraints() const override { return 1; }
  void GetBounds(double* xl, double* xu, double* cl,
                 double* cu) const override {
    const double inf = std::numeric_limits<double>::infinity();
    xl[0] = xl[1] = -inf;
    xu[0] = xu[1] = inf;
    cl[0] = cu[0] = 1.0;
    // Crossed by less than "%f" prints: the message must show it.
    if (fault_ == Fault::kCrossedVariableBounds) xl[0] = 2e-9, xu[0] = 1e-9;
    if (fault_ == Fault::kNanVariableBound) xl[1] = std::nan("");
    if (fault_ == Fault::kCrossedConstraintBounds) cl[0] = 2.0;
  }
  void GetStartingPoint(double* x) const override { x[0] = x[1] = 0.0; }
  bool EvalObjective(const double* x, double* f) override {
    *f = x[0] * x[0] + x[1] * x[1];
    return true;
  }
  bool EvalGradient(const double* x, double* g) override {
    g[0] = 2.0 * x[0];
    g[1] = fault_ == Fault::kNanGradient ? std::nan("") : 2.0 * x[1];
    return true;
  }
  bool EvalConstraints(const double* x, double* c) override {
    c[0] = x[0] + x[1];
    return true;
  }
  int num_jacobian_nonzeros() const override { return 2; }
  void GetJacobianStructure(int* rows, int* cols) const override {
    if (fault_ == Fault::kOutOfMemory) throw std::bad_alloc();
    rows[0] = rows[1] = 0;
    cols[0] = 0;
    cols[1] = 1;
    if (fault_ == Fault::kJacobianRowOutOfRange) rows[1] = 1;
    if (fault_ == Fault::kJacobianColumnOutOfRange) cols[1] = 2;
  }
  bool EvalJacobian(const double* /*x*/, double* values) override {
    values[0] = 1.0;
    values[1] = fault_ == Fault::kNanJacobian ? std::nan("") : 1.0;
    return true;
  }
  bool has_hessian() const override { return true; }
  int num_hessian_nonzeros() const override { return 2; }
  void GetHessianStructure(int* rows, int* cols) const override {
    rows[0] = cols[0] = 0;
    rows[1] = cols[1] = 1;
    if (fault_ == Fault::kHessianAboveDiagonal) rows[1] = 0;
    if (fault_ == Fault::kHessianOutOfRange) rows[1] = cols[1] = 5;
  }
  bool EvalHessian(const double* /*x*/, double objective_factor,
                   const double* /*multipliers*/, double* values) override {
    values[0] = 2.0 * objective_factor;
    values[1] =
        fault_ == Fault::kNanHessian ? std::nan("") : 2.0 * objective_factor;
    return true;
  }

 private:
  Fault fault_;
};

std::vector<SolverBackend> AvailableBackends() {
  std::vector<SolverBackend> backends = {SolverBackend::kSqp};
  if (IsBackendAvailable(SolverBackend::kIpopt)) {
    backends.push_back(SolverBackend::kIpopt);
  }
  return backends;
}

// A derivative that reports success with a NaN at the start is an
// evaluation error on every backend, not a numerical failure of the step.
TEST(SolveNlpTest, ANonFiniteDerivativeIsAnEvaluationErrorOnEveryBackend) {
  using Fault = MalformedNlp::Fault;
  for (SolverBackend backend : AvailableBackends()) {
    for (Fault fault :
         {Fault::kNanGradient, Fault::kNanJacobian, Fault::kNanHessian}) {
      SCOPED_TRACE(std::string(SolverBackendToString(backend)) + ", fault " +
                   std::to_string(static_cast<int>(fault)));
      MalformedNlp nlp(fault);
      NlpSolverOptions options;
      options.backend = backend;
      SolverSummary summary;
      EXPECT_FALSE(SolveNlp(&nlp, options, WarmStart(), &summary));
      EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError)
          << summary.message;
      // What docs/solver.md, section 1, says each backend reports.
      const bool sqp = backend == SolverBackend::kSqp;
      if (fault == Fault::kNanHessian) {
        EXPECT_EQ(summary.num_iterations, sqp ? 1 : 0);
      }
      if (sqp && fault != Fault::kNanHessian) {
        EXPECT_TRUE(std::isnan(summary.objective)) << summary.objective;
        EXPECT_EQ(summary.max_constraint_violation,
                  std::numeric_limits<double>::infinity());
      } else {
        EXPECT_TRUE(std::isfinite(summary.objective)) << summary.objective;
        EXPECT_TRUE(std::isfinite(summary.max_constraint_violation));
      }
    }
  }
}

// Every backend reads the same checks: IPOPT, handed these patterns,
// reads out of bounds (a crash) or solves the wrong problem.
TEST(SolveNlpTest, MalformedNlpsAreInvalidInputOnEveryBackend) {
  using Fault = MalformedNlp::Fault;
  const std::pair<Fault, const char*> faults[] = {
      {Fault::kJacobianRowOutOfRange, "Jacobian structure entry 1 (1, 1)"},
      {Fault::kJacobianColumnOutOfRange, "Jacobian structure entry 1 (0, 2)"},
      {Fault::kHessianAboveDiagonal, "Hessian structure entry 1 (0, 1)"},
      {Fault::kHessianOutOfRange, "Hessian structure entry 1 (5, 5)"},
      {Fault::kCrossedVariableBounds,
       "inconsistent variable bounds at index 0: [2e-09, 1e-09]"},
      {Fault::kNanVariableBound, "inconsistent variable bounds at index 1"},
      {Fault::kCrossedConstraintBounds,
       "inconsistent constraint bounds at index 0"},
  };
  for (SolverBackend backend : AvailableBackends()) {
    NlpSolverOptions options;
    options.backend = backend;
    SCOPED_TRACE(SolverBackendToString(backend));
    MalformedNlp healthy(Fault::kNone);
    SolverSummary summary;
    ASSERT_TRUE(SolveNlp(&healthy, options, WarmStart(), &summary))
        << summary.FullReport();
    EXPECT_NEAR(summary.x[0], 0.5, 1e-8);
    for (const auto& [fault, expected] : faults) {
      SCOPED_TRACE(expected);
      MalformedNlp nlp(fault);
      EXPECT_FALSE(SolveNlp(&nlp, options, WarmStart(), &summary));
      EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
      EXPECT_NE(summary.message.find(expected), std::string::npos)
          << summary.message;
    }
  }
}

// Memory that runs out while the solve sets up (the allocation is the
// NLP's own here; a problem too large for the machine fails alike in the
// solvers' allocations) is a reported numerical failure, not an exception,
// on every backend and from SqpSolver itself.
TEST(SolveNlpTest, RunningOutOfMemoryIsReportedOnEveryBackend) {
  MalformedNlp nlp(MalformedNlp::Fault::kOutOfMemory);
  const std::string memory =
      "out of memory: the problem's data, derivatives "
      "or KKT factorization need more memory than is "
      "available";
  for (SolverBackend backend : AvailableBackends()) {
    NlpSolverOptions options;
    options.backend = backend;
    SolverSummary summary;
    bool success = true;
    EXPECT_NO_THROW(success = SolveNlp(&nlp, options, WarmStart(), &summary));
    EXPECT_FALSE(success);
    EXPECT_EQ(summary.termination_type, TerminationType::kNumericalFailure)
        << SolverBackendToString(backend);
    EXPECT_EQ(summary.message, memory) << SolverBackendToString(backend);
    // Nothing was evaluated: no objective, no violation of 0.
    EXPECT_TRUE(std::isnan(summary.objective));
    EXPECT_EQ(summary.max_constraint_violation,
              std::numeric_limits<double>::infinity());
  }
  SolverSummary summary;
  bool success = true;
  EXPECT_NO_THROW(success = SqpSolver().Solve(&nlp, WarmStart(), &summary));
  EXPECT_FALSE(success);
  EXPECT_EQ(summary.termination_type, TerminationType::kNumericalFailure);
  EXPECT_EQ(summary.message, memory);
  EXPECT_TRUE(std::isnan(summary.objective));
}

TEST(SolveNlpTest, DefaultBackendSolvesHs071) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  SolverSummary summary;
  ASSERT_TRUE(SolveNlp(nlp.get(), NlpSolverOptions(), WarmStart(), &summary))
      << summary.FullReport();
  EXPECT_EQ(summary.backend, "sqp");
  EXPECT_EQ(hs::OptimumMismatch(problem, summary.x, summary.objective), "");
}

// A constraint tolerance looser than the SQP's acceptable one (1e-6)
// raises that one: HS071 converges instead of ending as invalid input.
TEST(SolveNlpTest, LooseConstraintToleranceIsValidForTheSqp) {
  const hs::TestProblem& problem = hs::ProblemNamed("hs071");
  NlpSolverOptions options;
  options.constraint_tolerance = 1e-4;
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  SolverSummary summary;
  ASSERT_TRUE(SolveNlp(nlp.get(), options, WarmStart(), &summary))
      << summary.FullReport();
  EXPECT_LE(summary.max_constraint_violation, 1e-4);
  EXPECT_NEAR(summary.objective, problem.f_star, 1e-3);
}

#ifdef WALKOPT_WITH_IPOPT
// The bound relaxation reaches IPOPT: HS071's product row x1 x2 x3 x4 >= 25
// is active, and IPOPT ends on the relaxed bound.
TEST(SolveNlpTest, BoundRelaxationReachesIpopt) {
  NlpSolverOptions options;
  options.backend = SolverBackend::kIpopt;
  double violation[2] = {0.0, 0.0};
  const double factors[2] = {1e-4, 0.0};
  for (int k = 0; k < 2; ++k) {
    options.ipopt_bound_relax_factor = factors[k];
    std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
    SolverSummary summary;
    ASSERT_TRUE(SolveNlp(nlp.get(), options, WarmStart(), &summary))
        << summary.FullReport();
    violation[k] = summary.max_constraint_violation;
  }
  EXPECT_GT(violation[0], 1e-4);  // 25 relaxed by 1e-4 x 25
  EXPECT_LT(violation[1], 1e-8);
}
#endif  // WALKOPT_WITH_IPOPT

// The Hessian choice reaches every backend: Gauss-Newton on HS042's
// least-squares form reaches the published optimum (28 - 10 sqrt 2) and
// evaluates its Gauss-Newton matrix; on HS071 it is invalid input.
TEST(SolveNlpTest, GaussNewtonReachesEveryBackend) {
  const std::vector<SolverBackend> backends = AvailableBackends();
  const hs::TestProblem* problem = nullptr;
  for (const hs::TestProblem& p : hs::LeastSquaresProblems()) {
    if (p.name == "hs042_ls") problem = &p;
  }
  ASSERT_NE(problem, nullptr);
  for (SolverBackend backend : backends) {
    SCOPED_TRACE(SolverBackendToString(backend));
    NlpSolverOptions options;
    options.backend = backend;
    options.hessian = HessianApproximation::kGaussNewton;
    std::unique_ptr<AutoDiffNlp> nlp = problem->make();
    SolverSummary summary;
    ASSERT_TRUE(SolveNlp(nlp.get(), options, WarmStart(), &summary))
        << summary.FullReport();
    EXPECT_EQ(hs::OptimumMismatch(*problem, summary.x, summary.objective), "");
    EXPECT_GT(summary.num_hessian_evaluations, 0);

    std::unique_ptr<AutoDiffNlp> hs071 = hs::ProblemNamed("hs071").make();
    EXPECT_FALSE(SolveNlp(hs071.get(), options, WarmStart(), &summary));
    EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput);
    EXPECT_NE(summary.message.find("residuals"), std::string::npos)
        << summary.message;
  }
}

// Gauss-Newton checks the declared residuals at the start: an exception
// there is an evaluation error of the backend, reported at the start,
// unevaluated, not thrown (SolveNlp's own catch would return no x).
TEST(SolveNlpTest, AResidualThatThrowsIsReportedAtTheUnevaluatedStart) {
  for (SolverBackend backend : AvailableBackends()) {
    SCOPED_TRACE(SolverBackendToString(backend));
    const std::unique_ptr<AutoDiffNlp> nlp = hs::ThrowingResidual();
    NlpSolverOptions options;
    options.backend = backend;
    options.hessian = HessianApproximation::kGaussNewton;
    SolverSummary summary;
    EXPECT_FALSE(SolveNlp(nlp.get(), options, WarmStart(), &summary));
    EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError)
        << summary.message;
    EXPECT_EQ(summary.message, "an evaluation threw: model exploded");
    EXPECT_EQ(summary.x, std::vector<double>{3.0});
    EXPECT_TRUE(std::isnan(summary.objective));
    EXPECT_EQ(summary.max_constraint_violation,
              std::numeric_limits<double>::infinity());
  }
}

// A functor that throws: SolveNlp reports it, whichever backend runs.
struct Throwing {
  template <class T>
  bool operator()(const T* x, T* f) const {
    if (x[0] < Constant<T>(1.0)) throw std::runtime_error("model exploded");
    f[0] = x[0] * x[0];
    return true;
  }
};

TEST(SolveNlpTest, ExceptionsFromTheNlpNeverEscape) {
  for (SolverBackend backend : AvailableBackends()) {
    AutoDiffNlp nlp;
    nlp.AddVariables(1, -10.0, 10.0, 3.0);
    nlp.AddObjectiveTerm<1>(Throwing(), {0});
    NlpSolverOptions options;
    options.backend = backend;
    SolverSummary summary;
    bool success = true;
    EXPECT_NO_THROW(success = SolveNlp(&nlp, options, WarmStart(), &summary));
    EXPECT_FALSE(success);
    EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError)
        << SolverBackendToString(backend) << ": " << summary.message;
    EXPECT_NE(summary.message.find("model exploded"), std::string::npos)
        << summary.message;
    // The solve ends where it was, with what it reached: the step from 3
    // towards 0 throws, its shortened step does not.
    ASSERT_EQ(summary.x.size(), 1u) << SolverBackendToString(backend);
    EXPECT_GE(summary.x[0], 1.0);
    EXPECT_LT(summary.x[0], 3.0);
    EXPECT_DOUBLE_EQ(summary.objective, summary.x[0] * summary.x[0]);
    EXPECT_GE(summary.num_iterations, 1);
  }
}

// A start that cannot be evaluated, by a throw or by a non-finite value,
// is returned as given (within its bounds [-10, 10]) and unevaluated: no
// objective, no violation from the evaluation's zero fill. IPOPT would
// return its start pushed off the bounds (9.95 as 9.9).
struct NotFiniteOutsideOneToNine {
  template <class T>
  bool operator()(const T* x, T* f) const {
    const bool outside = x[0] < Constant<T>(1.0) || x[0] > Constant<T>(9.0);
    f[0] = outside ? x[0] / Constant<T>(0.0) : x[0] * x[0];
    return true;
  }
};

// The same by a throw.
struct ThrowingOutsideOneToNine {
  template <class T>
  bool operator()(const T* x, T* f) const {
    if (x[0] < Constant<T>(1.0) || x[0] > Constant<T>(9.0)) {
      throw std::runtime_error("model exploded");
    }
    f[0] = x[0] * x[0];
    return true;
  }
};

template <class Functor>
void ExpectUnevaluatedStart(const Functor& functor) {
  for (SolverBackend backend : AvailableBackends()) {
    for (const double start : {0.5, 9.95, 20.0}) {
      SCOPED_TRACE(std::string(SolverBackendToString(backend)) + " from " +
                   std::to_string(start));
      AutoDiffNlp nlp;
      nlp.AddVariables(1, -10.0, 10.0, start);
      nlp.AddObjectiveTerm<1>(functor, {0});
      NlpSolverOptions options;
      options.backend = backend;
      SolverSummary summary;
      EXPECT_FALSE(SolveNlp(&nlp, options, WarmStart(), &summary));
      EXPECT_EQ(summary.termination_type, TerminationType::kEvaluationError)
          << summary.message;
      EXPECT_EQ(summary.x, std::vector<double>{std::min(start, 10.0)});
      EXPECT_TRUE(std::isnan(summary.objective)) << summary.objective;
      EXPECT_EQ(summary.max_constraint_violation,
                std::numeric_limits<double>::infinity());
      EXPECT_NE(summary.BriefReport().find("objective nan, max violation inf"),
                std::string::npos)
          << summary.BriefReport();
    }
  }
}

TEST(SolveNlpTest, AStartThatThrowsIsReportedUnevaluated) {
  ExpectUnevaluatedStart(ThrowingOutsideOneToNine());
}

TEST(SolveNlpTest, AStartThatIsNotFiniteIsReportedUnevaluated) {
  ExpectUnevaluatedStart(NotFiniteOutsideOneToNine());
}

// c = x^power.
struct Power {
  int power;
  template <class T>
  bool operator()(const T* x, T* c) const {
    c[0] = x[0];
    for (int k = 1; k < power; ++k) c[0] *= x[0];
    return true;
  }
};

// A stationary Lagrangian at an infeasible point is no local
// infeasibility while the steps still meet their linearizations: with no
// objective every point is stationary (y = 0), and Newton's steps on x^2 =
// 1 from far away halve the violation for a dozen iterations.
TEST(SolveNlpTest, AFeasibilityProblemStartedFarAwayConverges) {
  struct Case {
    int power;
    double start, value, root;
  };
  for (const Case& q : {Case{2, 1000.0, 1.0, 1.0}, Case{2, 100.0, 1.0, 1.0},
                        Case{3, 0.5, 1e-6, 0.01}}) {
    for (SolverBackend backend : AvailableBackends()) {
      SCOPED_TRACE(std::string(SolverBackendToString(backend)) + ", x^" +
                   std::to_string(q.power) + " from " +
                   std::to_string(q.start));
      AutoDiffNlp nlp;
      nlp.AddVariables(1, -hs::kInf, hs::kInf, q.start);
      nlp.AddConstraintBlock<1, 1>("power", Power{q.power}, {0}, {q.value},
                                   {q.value});
      NlpSolverOptions options;
      options.backend = backend;
      SolverSummary summary;
      EXPECT_TRUE(SolveNlp(&nlp, options, WarmStart(), &summary))
          << summary.BriefReport();
      ASSERT_EQ(summary.x.size(), 1u);
      EXPECT_LE(summary.max_constraint_violation, options.constraint_tolerance);
      EXPECT_NEAR(summary.x[0], q.root, 1e-3 * q.root);  // x^3's root is flat
    }
  }
}

TEST(SolveNlpTest, ANonFiniteStartIsInvalidInputOnEveryBackend) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<WarmStart> starts = {
      WarmStart{{kNan, 0.0}, {}, {}},
      WarmStart{{0.0, hs::kInf}, {}, {}},
      WarmStart{{}, {kNan}, {}},
      WarmStart{{}, {}, {0.0, -hs::kInf}},
  };
  for (SolverBackend backend : AvailableBackends()) {
    for (size_t k = 0; k < starts.size(); ++k) {
      SCOPED_TRACE(std::string(SolverBackendToString(backend)) + ", start " +
                   std::to_string(k));
      std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs021").make();
      ASSERT_EQ(nlp->num_variables(), 2);
      ASSERT_EQ(nlp->num_constraints(), 1);
      NlpSolverOptions options;
      options.backend = backend;
      SolverSummary summary;
      EXPECT_FALSE(SolveNlp(nlp.get(), options, starts[k], &summary));
      EXPECT_EQ(summary.termination_type, TerminationType::kInvalidInput)
          << summary.message;
      EXPECT_NE(summary.message.find(" is not finite"), std::string::npos)
          << summary.message;
    }
  }
}

// f = x1 - 2 sqrt(x1) + x2^2, its gradient infinite at x1 = 0.
struct SqrtValley {
  template <class T>
  bool operator()(const T* x, T* f) const {
    using std::sqrt;
    f[0] = x[0] - Constant<T>(2.0) * sqrt(x[0]) + x[1] * x[1];
    return true;
  }
};

// Whatever the outcome, the summary's objective is f at the point it
// returns. IPOPT's step from (4, 1) reaches x1 = 0, where the gradient of
// -2 sqrt(x1) is infinite, and it stops there with an evaluation error.
TEST(SolveNlpTest, TheSummaryObjectiveIsThatOfTheReturnedPoint) {
  for (SolverBackend backend : AvailableBackends()) {
    SCOPED_TRACE(SolverBackendToString(backend));
    AutoDiffNlp nlp;
    nlp.AddVariables({-hs::kInf, -hs::kInf}, {hs::kInf, hs::kInf}, {4.0, 1.0},
                     "x");
    nlp.AddObjectiveTerm<2>(SqrtValley(), {0, 1});
    NlpSolverOptions options;
    options.backend = backend;
    SolverSummary summary;
    SolveNlp(&nlp, options, WarmStart(), &summary);
    ASSERT_EQ(summary.x.size(), 2u) << summary.BriefReport();
    double f = 0.0;
    ASSERT_TRUE(nlp.EvalObjective(summary.x.data(), &f));
    EXPECT_DOUBLE_EQ(summary.objective, f) << summary.BriefReport();
  }
}

// ---- Reports
// ------------------------------------------------------------------

SolverSummary ExampleSummary() {
  SolverSummary summary;
  summary.backend = "sqp";
  summary.termination_type = TerminationType::kConverged;
  summary.message = "KKT conditions hold";
  summary.objective = 17.014017140224134;
  summary.max_constraint_violation = 3e-12;
  summary.num_iterations = 8;
  summary.num_objective_evaluations = 9;
  summary.num_gradient_evaluations = 9;
  summary.num_constraint_evaluations = 9;
  summary.num_jacobian_evaluations = 9;
  summary.num_hessian_evaluations = 8;
  summary.num_factorizations = 11;
  summary.evaluation_seconds = 0.25;
  summary.linear_solver_seconds = 0.5;
  summary.other_seconds = 0.25;
  summary.total_seconds = 1.0;
  return summary;
}

TEST(SolverSummaryTest, BriefReportIsOneLineWithTheEssentials) {
  const std::string brief = ExampleSummary().BriefReport();
  EXPECT_EQ(brief.find('\n'), std::string::npos);
  EXPECT_NE(brief.find("sqp"), std::string::npos);
  EXPECT_NE(brief.find("converged"), std::string::npos);
  EXPECT_NE(brief.find("1.7014017140e+01"), std::string::npos) << brief;
  EXPECT_NE(brief.find("8 iterations"), std::string::npos);
  EXPECT_NE(brief.find("11 factorizations"), std::string::npos) << brief;

  SolverSummary refused;
  refused.backend = "sqp";
  refused.termination_type = TerminationType::kInvalidInput;
  refused.message = "inconsistent variable bounds at index 0: [1, 0]";
  EXPECT_EQ(refused.BriefReport(),
            "walkopt sqp: invalid_input: inconsistent variable bounds at index "
            "0: [1, 0]");
}

TEST(SolverSummaryTest, FullReportHasCountsTimesAndExitLine) {
  const std::string full = ExampleSummary().FullReport();
  for (const char* expected :
       {"backend: sqp", "Number of Iterations....: 8", "1.7014017140224134e+01",
        "Number of KKT factorizations                         = 11",
        "Number of Lagrangian Hessian evaluations             = 8",
        "Total time (s)                                       = 1.000",
        "EXIT: Optimal Solution Found. (converged)", "KKT conditions hold"}) {
    EXPECT_NE(full.find(expected), std::string::npos)
        << "missing \"" << expected << "\" in\n"
        << full;
  }
}

TEST(SolverSummaryTest, EveryTerminationHasItsOwnExitLine) {
  std::set<std::string> exit_lines;
  for (TerminationType type : kAllTerminationTypes) {
    SolverSummary summary = ExampleSummary();
    summary.termination_type = type;
    const std::string full = summary.FullReport();
    const size_t exit = full.find("EXIT: ");
    ASSERT_NE(exit, std::string::npos);
    const std::string line = full.substr(exit, full.find('\n', exit) - exit);
    EXPECT_NE(line.find(TerminationTypeToString(type)), std::string::npos);
    EXPECT_TRUE(exit_lines.insert(line).second) << line;
  }
}

TEST(SolverSummaryTest, UnreportedCountsShowAsNotAvailable) {
  SolverSummary summary = ExampleSummary();
  summary.num_factorizations = -1;
  const std::string full = summary.FullReport();
  EXPECT_NE(
      full.find("Number of KKT factorizations                         = n/a"),
      std::string::npos);
  EXPECT_EQ(full.find("= -1"), std::string::npos) << full;
  const std::string brief = summary.BriefReport();
  EXPECT_NE(brief.find("factorizations n/a"), std::string::npos) << brief;
  EXPECT_EQ(brief.find("-1 factorizations"), std::string::npos) << brief;
}

}  // namespace
}  // namespace walkopt
