// The SQP minimizer: each iteration reads as its named steps, each stopping
// test is its own predicate. See docs/solver.md for the algorithm.
#include "walkopt/sqp_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

#include "gauss_newton_nlp.h"
#include "nlp_structure.h"
#include "number_format.h"
#include "solve_exception.h"
#include "sqp_convergence.h"
#include "sqp_filter.h"
#include "sqp_hessian.h"
#include "sqp_kkt_system.h"
#include "sqp_log.h"
#include "sqp_merit.h"
#include "sqp_problem.h"
#include "sqp_qp_solver.h"

namespace walkopt {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double NormInf(const std::vector<double>& v) {
  double norm = 0.0;
  for (double x : v) norm = std::max(norm, std::abs(x));
  return norm;
}

double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

std::string FormatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", v);
  return buffer;
}

// Consecutive iterations without predicted progress on the violation, at
// ρ = ρ_max or with a tenfold ρ found futile, after which the point is
// declared locally infeasible.
constexpr int kInfeasibleStallIterations = 5;
// Consecutive steps of relative length below 1e-14 before giving up.
constexpr int kMaxTinySteps = 5;
// A tenfold penalty is kept when it at least halves the linearized
// violation of the QP step (a cheap form of Byrd, Nocedal & Waltz's
// steering rule).
constexpr double kSteeringFraction = 0.5;
// The elastic test's absolute floor, in units of the QP's primal tolerance
// (IsElastic).
constexpr double kElasticFloorOverQpTolerance = 100.0;
// The shortcut may need a penalty up to this factor above rho; beyond it,
// its multipliers signal a (nearly) inconsistent linearization and the
// interior point solves the elastic QP instead. The penalty then becomes
// this margin above max |y|.
constexpr double kShortcutPenaltyGrowth = 10.0;
constexpr double kPenaltyMarginOverMultipliers = 1.5;

// The proximal term mu I on the QP's Hessian, a trust region in disguise
// (Levenberg-Marquardt): raised tenfold after a step the line search had to
// cut short or could not find, lowered tenfold after a full step, and
// dropped below kMinProximal so that Newton's local rate is kept.
constexpr double kFirstProximal = 1e-4;
constexpr double kMinProximal = 1e-8;
constexpr double kMaxProximal = 1e8;
constexpr double kProximalGrowth = 10.0;
// A step the line search cut below this fraction of the QP's step rejects
// the QP's model, its multipliers with it (AcceptStep). Measured against
// 1e-1 on a 30-solve grid of steps (docs/performance.md).
constexpr double kMinStepForMultipliers = 1e-3;

// The time outside evaluation and the linear solver.
void SetOtherSeconds(SolverSummary* summary) {
  summary->other_seconds =
      std::max(0.0, summary->total_seconds - summary->evaluation_seconds -
                        summary->linear_solver_seconds);
}

class Minimizer {
 public:
  // A restart (SqpSolver::Solve) continues the first attempt's clock and
  // iteration count, so that the limits hold for the whole solve.
  Minimizer(const SqpSolver::Options& options, SolverSummary* summary,
            Clock::time_point start_time, int first_iteration)
      : options_(options),
        summary_(summary),
        log_(options.log, options.verbose),
        start_time_(start_time),
        iteration_(first_iteration) {
    // A restart's first row is the starting point again.
    if (first_iteration > 0) current_.note = "restart";
  }

  void Run(Nlp* nlp, const WarmStart& start);

 private:
  bool Iterate();
  void DescribeStep(const QpSolution& qp, double alpha, int trials, bool soc,
                    int factorizations);
  bool HandleLineSearchFailure();
  void AdaptProximal(double alpha);
  bool RaisePenaltyToMaximum();
  bool StopWithoutProgress();
  bool StopOnException();
  void FillSummary();
  bool Setup(Nlp* nlp, const WarmStart& start);
  bool CheckTermination(const KktErrors& errors);
  bool ComputeHessian();
  bool SolveQp(const KktErrors& errors, QpSolution* qp);
  bool SearchStep(const QpSolution& qp, SqpPoint* trial, double* alpha,
                  int* trials, bool* soc);
  bool LineSearch(const QpSolution& qp, SqpPoint* trial, double* alpha,
                  int* trials, bool* soc);
  bool IsElastic(const QpSolution& qp, double violation) const;
  bool TryPoint(const std::vector<double>& d, double alpha, double merit0,
                double pred, SqpPoint* trial, double* merit);
  bool EvalTrialDerivatives(SqpPoint* trial);
  void AcceptStep(const QpSolution& qp, SqpPoint* trial);
  void Record(const KktErrors& errors);
  void Finish(TerminationType type, const std::string& message);
  QpProblem MakeQp();

  const SqpSolver::Options& options_;
  SolverSummary* summary_;
  SqpLog log_;
  Clock::time_point start_time_;

  // The NLP seen through its Gauss-Newton Hessian (kGaussNewton only).
  std::unique_ptr<GaussNewtonNlp> gauss_newton_;
  SqpProblem problem_;
  SqpKktSystem kkt_;
  SqpHessian hessian_;
  QpSolver qp_solver_;
  SqpPoint point_;
  std::vector<double> y_, z_;  // scaled multipliers
  std::vector<double> d_lower_, d_upper_;
  double penalty_ = 1.0;
  double proximal_ = 0.0;      // mu
  double qp_tolerance_ = 0.0;  // of this iteration's QPs (QpProblem)
  SqpFilter filter_;
  // Of the current line search: violation and g'd at point_, and whether
  // the last accepted trial passed the filter's f-type (Armijo) test.
  double theta_ = 0.0;
  double gradient_step_ = 0.0;
  bool f_type_ = false;
  bool filter_active_ = false;  // the filter decides (else the merit function)
  double theta0_ = 0.0;         // violation at the start (the filter's scale)
  int iteration_ = 0;
  int acceptable_count_ = 0;
  int infeasible_stall_ = 0;
  // The last QP, at the previous iterate, relaxed its linearized
  // constraints (IsElastic): evidence that the violation may have a
  // stationary point near here.
  bool last_qp_elastic_ = false;
  // The penalty was raised at such a point (CheckTermination), and no QP
  // has met its linearization since: the multipliers of the relaxed rows
  // are on the box |y| = rho, a measure of rho rather than of the NLP's
  // multipliers (AcceptStep).
  bool elastic_multipliers_ = false;
  int tiny_steps_ = 0;  // consecutive iterations that did not move x
  bool bfgs_reset_ = false;
  // The last line search evaluated the NLP to a finite merit at one trial
  // point at least.
  bool search_evaluated_ = true;
  KktErrors last_errors_;
  bool have_multipliers_ = false;
  bool start_evaluated_ = false;  // point_ holds values, not zero fill
  IterationSummary current_;      // step information of the last iteration
  bool finished_ = false;
  // Unscaled objective at the previous termination test.
  double previous_objective_ = std::numeric_limits<double>::infinity();
};

void Minimizer::Finish(TerminationType type, const std::string& message) {
  finished_ = true;
  summary_->termination_type = type;
  summary_->message = message;
}

bool Minimizer::Setup(Nlp* nlp, const WarmStart& start) {
  std::string error;
  if (!options_.IsValid(&error)) {
    Finish(TerminationType::kInvalidInput, "invalid options: " + error);
    return false;
  }
  if (nlp != nullptr &&
      options_.hessian == HessianApproximation::kGaussNewton) {
    gauss_newton_ = std::make_unique<GaussNewtonNlp>(nlp);
    if (!gauss_newton_->Initialize(&error)) {
      Finish(TerminationType::kInvalidInput, error);
      return false;
    }
    nlp = gauss_newton_.get();
  }
  if (!problem_.Initialize(nlp, &error)) {
    Finish(TerminationType::kInvalidInput, error);
    return false;
  }
  const int n = problem_.n(), m = problem_.m();
  if (!ReadStart(*nlp, problem_.x_lower(), problem_.x_upper(), m, start,
                 &point_.x, &error)) {
    Finish(TerminationType::kInvalidInput, error);
    return false;
  }
  if (gauss_newton_ != nullptr) {
    bool consistent = false;
    try {
      consistent = gauss_newton_->CheckResiduals(point_.x.data(), &error);
    } catch (const std::exception& e) {
      Finish(TerminationType::kEvaluationError,
             std::string("an evaluation threw: ") + e.what());
      return false;
    }
    if (!consistent) {
      Finish(TerminationType::kInvalidInput, error);
      return false;
    }
  }
  const auto evaluate_start = [this] {
    return problem_.ComputeScaling(point_.x.data(), options_.scaling,
                                   options_.scaling_max_gradient) &&
           problem_.EvalPoint(&point_);
  };
  // The start is used as given, on its bounds too; only where its values
  // are not finite there (a derivative of sqrt(x) at x = 0) is it pushed
  // inside them, as IPOPT starts. An evaluation that threw stops the solve,
  // and a failure reports the start as given.
  if (!evaluate_start()) {
    const std::vector<double> given = point_.x;
    if (!(problem_.exception_message().empty() &&
          PushOffBounds(problem_.x_lower(), problem_.x_upper(), &point_.x) &&
          evaluate_start())) {
      point_.x = given;
      Finish(TerminationType::kEvaluationError,
             "the objective, constraints or their derivatives are not finite "
             "at the starting point");
      return false;
    }
  }
  start_evaluated_ = true;
  theta0_ = L1Violation(point_.c, problem_.c_lower(), problem_.c_upper());
  filter_.Reset(theta0_);
  filter_active_ = options_.filter_line_search;
  const double sf = problem_.objective_scale();
  y_.assign(m, 0.0);
  z_.assign(n, 0.0);
  for (int i = 0; i < m && !start.constraint_multipliers.empty(); ++i) {
    y_[i] = start.constraint_multipliers[i] * sf / problem_.row_scale()[i];
  }
  for (int j = 0; j < n && !start.bound_multipliers.empty(); ++j) {
    z_[j] = start.bound_multipliers[j] * sf;
  }
  have_multipliers_ = !start.constraint_multipliers.empty() ||
                      !start.bound_multipliers.empty() || m == 0;
  penalty_ = std::max(options_.initial_penalty, 2.0 * NormInf(y_));
  penalty_ = std::min(penalty_, options_.max_penalty);

  SqpHessian::Kind kind = SqpHessian::Kind::kExact;
  if (options_.hessian == HessianApproximation::kQuasiNewton ||
      !problem_.has_hessian()) {
    kind = n <= options_.dense_bfgs_max_variables
               ? SqpHessian::Kind::kDenseBfgs
               : SqpHessian::Kind::kDiagonalBfgs;
  }
  hessian_.Initialize(kind, n, problem_.hessian_rows(),
                      problem_.hessian_cols());
  KktRegularization reg;
  reg.first = options_.first_hessian_regularization;
  reg.min = options_.min_hessian_regularization;
  reg.max = options_.max_hessian_regularization;
  reg.constraint = options_.constraint_regularization;
  reg.decreases = options_.hessian_regularization_decreases;
  if (!kkt_.Initialize(n, m, hessian_.rows(), hessian_.cols(),
                       problem_.jacobian_rows(), problem_.jacobian_cols(), reg,
                       KktBackend::kCholmod, &error)) {
    Finish(TerminationType::kNumericalFailure, error);
    return false;
  }
  QpOptions qp_options;
  qp_options.max_iterations = options_.qp_max_iterations;
  qp_options.tolerance = options_.qp_tolerance;
  qp_options.primal_tolerance = options_.qp_primal_tolerance;
  qp_options.active_set_shortcut = options_.qp_active_set_shortcut;
  qp_options.max_shortcut_repairs = options_.qp_shortcut_repairs;
  qp_options.shortcut_stall_repairs = options_.qp_shortcut_stall_repairs;
  qp_options.shortcut_block_solves =
      n >= options_.qp_shortcut_block_min_variables
          ? options_.qp_shortcut_block_solves
          : 0;
  qp_solver_.Initialize(qp_options, &kkt_);
  d_lower_.resize(n);
  d_upper_.resize(n);
  if (!start.constraint_multipliers.empty() ||
      !start.bound_multipliers.empty()) {
    qp_solver_.SetActiveSetFromMultipliers(MakeQp(), y_.data(), z_.data());
  }
  std::ostringstream banner;
  banner << "walkopt SQP: " << n << " variables, " << m << " constraints, "
         << problem_.jacobian_rows().size() << " Jacobian and "
         << hessian_.rows().size() << " Hessian nonzeros ("
         << (gauss_newton_ != nullptr               ? "Gauss-Newton Hessian"
             : kind == SqpHessian::Kind::kExact     ? "exact Hessian"
             : kind == SqpHessian::Kind::kDenseBfgs ? "dense damped BFGS"
                                                    : "diagonal damped BFGS")
         << "), objective scale " << sf << "\n";
  log_.Text(banner.str());
  return true;
}

void Minimizer::Record(const KktErrors& errors) {
  IterationSummary it = current_;
  it.iteration = iteration_;
  it.objective = point_.f / problem_.objective_scale();
  it.primal_infeasibility = errors.max_violation;
  it.dual_infeasibility = errors.stationarity;
  it.complementarity = errors.complementarity;
  it.penalty = penalty_;
  summary_->iterations.push_back(it);
  log_.Line(it);
}

bool Minimizer::CheckTermination(const KktErrors& e) {
  const bool feasible = e.max_violation <= options_.constraint_tolerance;
  const bool stationary = have_multipliers_ &&
                          e.stationarity <= options_.tolerance &&
                          e.complementarity <= options_.tolerance;
  if (feasible && stationary) {
    Finish(TerminationType::kConverged,
           "optimal: KKT conditions hold to the requested tolerance");
    return true;
  }
  const double f = point_.f / problem_.objective_scale();
  const bool settled =
      std::abs(f - previous_objective_) <=
      options_.acceptable_objective_change * std::max(1.0, std::abs(f));
  previous_objective_ = f;
  const bool acceptable =
      have_multipliers_ && settled &&
      e.max_violation <= options_.acceptable_constraint_tolerance &&
      e.stationarity <= options_.acceptable_tolerance &&
      e.complementarity <= options_.acceptable_tolerance;
  acceptable_count_ = acceptable ? acceptable_count_ + 1 : 0;
  if (acceptable_count_ >= options_.acceptable_iterations) {
    Finish(TerminationType::kAcceptable,
           "acceptable: KKT conditions hold to the acceptable tolerance for " +
               std::to_string(acceptable_count_) + " iterations");
    return true;
  }
  if (NormInf(point_.x) > options_.diverging_threshold ||
      (point_.f / problem_.objective_scale() < -options_.unbounded_objective &&
       e.max_violation <= options_.acceptable_constraint_tolerance)) {
    Finish(TerminationType::kDiverging,
           "diverging: the iterates or the objective are unbounded");
    return true;
  }
  if (!feasible && stationary && last_qp_elastic_) {
    // A stationary point of f + rho * violation that violates the
    // constraints: raise rho; at its maximum, a stationary point of the
    // violation itself. Only where the last QP could not meet its
    // linearization: a stationary Lagrangian alone is no evidence (with no
    // objective y = 0 makes every point stationary), and while the steps
    // meet their linearizations the violation is still falling.
    if (penalty_ >= options_.max_penalty) {
      if (e.max_violation > options_.acceptable_constraint_tolerance) {
        Finish(TerminationType::kLocallyInfeasible,
               "locally infeasible: stationary point of the constraint "
               "violation (max violation " +
                   FormatNumber(e.max_violation) + ")");
      } else {
        Finish(TerminationType::kNumericalFailure,
               "constraints still violated by " +
                   FormatNumber(e.max_violation) +
                   " at the maximal penalty: the multipliers are unbounded "
                   "(no constraint qualification holds here)");
      }
      return true;
    }
    penalty_ = std::min(10.0 * penalty_, options_.max_penalty);
    elastic_multipliers_ = true;
  }
  if (infeasible_stall_ >= kInfeasibleStallIterations) {
    Finish(TerminationType::kLocallyInfeasible,
           "locally infeasible: the linearized constraints admit no "
           "reduction of the violation (max violation " +
               FormatNumber(e.max_violation) +
               (penalty_ >= options_.max_penalty
                    ? std::string(") at the maximal penalty")
                    : ") at penalty " + FormatNumber(penalty_) +
                          " nor at a tenfold one"));
    return true;
  }
  if (iteration_ >= options_.max_iterations) {
    Finish(TerminationType::kIterationLimit,
           "iteration limit (" + std::to_string(options_.max_iterations) +
               ") reached");
    return true;
  }
  if (Seconds(start_time_) > options_.max_seconds) {
    Finish(TerminationType::kTimeLimit, "wall-time limit (" +
                                            FormatDouble(options_.max_seconds) +
                                            " s) reached");
    return true;
  }
  return false;
}

bool Minimizer::ComputeHessian() {
  if (hessian_.kind() != SqpHessian::Kind::kExact) return true;
  if (!problem_.EvalHessian(point_.x.data(), y_.data(),
                            hessian_.mutable_values()->data())) {
    Finish(TerminationType::kEvaluationError,
           "the Hessian of the Lagrangian is not finite at iteration " +
               std::to_string(iteration_));
    return false;
  }
  return true;
}

QpProblem Minimizer::MakeQp() {
  for (int j = 0; j < problem_.n(); ++j) {
    d_lower_[j] = problem_.x_lower()[j] - point_.x[j];
    d_upper_[j] = problem_.x_upper()[j] - point_.x[j];
  }
  QpProblem qp;
  qp.g = point_.g.data();
  qp.c = point_.c.data();
  qp.jacobian = point_.jacobian.data();
  qp.hessian = hessian_.values().data();
  qp.d_lower = d_lower_.data();
  qp.d_upper = d_upper_.data();
  qp.c_lower = problem_.c_lower().data();
  qp.c_upper = problem_.c_upper().data();
  qp.y = y_.data();
  qp.penalty = penalty_;
  qp.max_shortcut_penalty =
      std::min(kShortcutPenaltyGrowth * penalty_, options_.max_penalty);
  qp.proximal = proximal_;
  qp.tolerance = qp_tolerance_;
  return qp;
}

// One QP, re-solved once with a tenfold penalty when it had to relax the
// linearized constraints (elastic) and the penalty may still grow.
bool Minimizer::SolveQp(const KktErrors& errors, QpSolution* qp) {
  const double violation =
      L1Violation(point_.c, problem_.c_lower(), problem_.c_upper());
  qp_tolerance_ =
      std::min(options_.qp_max_tolerance,
               options_.qp_tolerance_forcing *
                   std::max(errors.stationarity, errors.complementarity));
  if (!qp_solver_.Solve(MakeQp(), qp)) {
    Finish(TerminationType::kNumericalFailure,
           "QP subproblem failed: " + qp_solver_.error());
    return false;
  }
  int factorizations = qp->factorizations;
  if (qp->shortcut && qp->required_penalty > penalty_) {
    // The l1 merit is exact only for rho > max |y|: adopt the penalty the
    // shortcut's step is the elastic QP's solution for.
    penalty_ = std::min(kPenaltyMarginOverMultipliers * qp->required_penalty,
                        options_.max_penalty);
  }
  // Whether a tenfold penalty was tried and bought no smaller linearized
  // violation: then no penalty would (the violation is piecewise linear in
  // the step), and the point counts toward local infeasibility as one at
  // the maximal penalty does.
  bool raise_futile = false;
  if (IsElastic(*qp, violation) && penalty_ < options_.max_penalty) {
    // Steering: a tenfold penalty is kept only when it buys a substantially
    // smaller linearized violation. When the linearization is inconsistent
    // (rank-deficient rows), no penalty makes it consistent, and raising
    // rho would only inflate the multipliers (|y| <= rho), hence the
    // constraint curvature in H and the inertia correction.
    const double old_penalty = penalty_;
    const QpSolver::ActiveSet prediction = qp_solver_.active_set();
    penalty_ = std::min(10.0 * penalty_, options_.max_penalty);
    QpSolution raised;
    if (!qp_solver_.Solve(MakeQp(), &raised)) {
      Finish(TerminationType::kNumericalFailure,
             "QP subproblem failed: " + qp_solver_.error());
      return false;
    }
    factorizations += raised.factorizations;
    if (raised.linearized_violation <=
        kSteeringFraction * qp->linearized_violation) {
      *qp = std::move(raised);
    } else {
      raise_futile = !(raised.linearized_violation < qp->linearized_violation);
      penalty_ = old_penalty;
      qp_solver_.set_active_set(prediction);
    }
  }
  qp->factorizations = factorizations;
  last_qp_elastic_ = IsElastic(*qp, violation);
  const bool no_progress =
      violation - qp->linearized_violation <= 1e-6 * violation;
  const bool infeasible_here =
      errors.max_violation > options_.constraint_tolerance;
  infeasible_stall_ = (penalty_ >= options_.max_penalty || raise_futile) &&
                              no_progress && infeasible_here
                          ? infeasible_stall_ + 1
                          : 0;
  return true;
}

// The QP relaxed the linearized constraints substantially (the shortcut
// never does: it is kept only when no elastic variable would be active).
// Substantially means above a tenth of the violation and of a floor that
// the interior point resolves: below kElasticFloorOverQpTolerance times
// its primal tolerance an elastic remainder is its rounding, and a tight
// constraint_tolerance would otherwise let the steering rule re-solve
// every QP near a solution (docs/performance.md, "The same optimum").
bool Minimizer::IsElastic(const QpSolution& qp, double violation) const {
  const double floor =
      std::max(options_.constraint_tolerance,
               kElasticFloorOverQpTolerance * options_.qp_primal_tolerance);
  return !qp.shortcut && qp.linearized_violation > 0.1 * (violation + floor);
}

bool Minimizer::TryPoint(const std::vector<double>& d, double alpha,
                         double merit0, double pred, SqpPoint* trial,
                         double* merit) {
  const int n = problem_.n();
  trial->x.resize(n);
  for (int j = 0; j < n; ++j) {
    trial->x[j] =
        std::min(std::max(point_.x[j] + alpha * d[j], problem_.x_lower()[j]),
                 problem_.x_upper()[j]);
  }
  trial->c.resize(problem_.m());
  *merit = std::numeric_limits<double>::infinity();
  if (!problem_.EvalValues(trial->x.data(), &trial->f, trial->c.data())) {
    return false;
  }
  const double theta =
      L1Violation(trial->c, problem_.c_lower(), problem_.c_upper());
  *merit = Merit(trial->f, theta, penalty_);
  if (filter_active_) {
    return filter_.Accepts(theta_, point_.f, gradient_step_, alpha, theta,
                           trial->f, options_.armijo, &f_type_);
  }
  const double slack = 10.0 * std::numeric_limits<double>::epsilon() *
                       std::max(1.0, std::abs(merit0));
  return *merit <= merit0 - options_.armijo * alpha * pred + slack;
}

// Backtracking on the l1 merit with a second-order correction after a
// rejected full step; non-finite trial values count as rejections.
bool Minimizer::LineSearch(const QpSolution& qp, SqpPoint* trial, double* alpha,
                           int* trials, bool* soc) {
  MeritModel model;
  model.gradient_step = Dot(point_.g, qp.d);
  model.curvature = qp.curvature;
  model.violation =
      L1Violation(point_.c, problem_.c_lower(), problem_.c_upper());
  model.linearized_violation = qp.linearized_violation;
  if (!filter_active_) {
    penalty_ = UpdatePenalty(model, penalty_, options_.max_penalty);
  }
  const double pred = std::max(PredictedReduction(model, penalty_), 0.0);
  theta_ = model.violation;
  gradient_step_ = model.gradient_step;
  f_type_ = false;
  const double merit0 = Merit(point_.f, model.violation, penalty_);
  // SNOPT's major step limit: the first trial moves x by at most
  // max_relative_step (1 + |x|_inf) in the max-norm.
  const double d_norm = NormInf(qp.d);
  const double limit = options_.max_relative_step * (1.0 + NormInf(point_.x));
  *alpha = d_norm > limit ? limit / d_norm : 1.0;
  *trials = 0;
  *soc = false;
  // A predicted reduction at the rounding level of the merit cannot be
  // verified by comparing merit values: take the step if it does not raise
  // the merit beyond that level either. (pred is clipped at 0, so a
  // non-descent direction lands here too and must not be taken blindly.)
  const double noise = 100.0 * std::numeric_limits<double>::epsilon() *
                       std::max(1.0, std::abs(merit0));
  const bool noise_level = pred <= noise;
  // After a rejected first trial, the second-order correction dc of
  // c(x + alpha_0 d) (the Maratos effect) is tried; if that is rejected
  // too, the backtracking follows the arc x + alpha d + (alpha/alpha_0)^2 dc
  // (Mayne & Polak 1982): the violation that grows like alpha^2 along a
  // curved constraint is corrected at every step length, not only at the
  // first.
  const double alpha0 = *alpha;
  std::vector<double> corrected, correction, arc;
  search_evaluated_ = false;
  while (*alpha >= options_.min_step_length) {
    ++*trials;
    double merit = 0.0;
    const std::vector<double>* direction = &qp.d;
    if (!correction.empty()) {
      const double weight = *alpha / (alpha0 * alpha0);
      arc.resize(qp.d.size());
      for (size_t j = 0; j < arc.size(); ++j) {
        arc[j] = qp.d[j] + weight * correction[j];
      }
      direction = &arc;
    }
    bool accepted = TryPoint(*direction, *alpha, merit0, pred, trial, &merit) ||
                    (noise_level && merit <= merit0 + noise);
    search_evaluated_ = search_evaluated_ || std::isfinite(merit);
    if (!accepted && *trials == 1 && std::isfinite(merit) &&
        options_.second_order_correction &&
        qp_solver_.SecondOrderCorrection(MakeQp(), trial->c.data(), qp.d,
                                         &corrected)) {
      correction.resize(qp.d.size());
      for (size_t j = 0; j < correction.size(); ++j) {
        correction[j] = corrected[j] - qp.d[j];
      }
      arc.assign(qp.d.size(), 0.0);
      for (size_t j = 0; j < arc.size(); ++j) {
        arc[j] = qp.d[j] + correction[j] / alpha0;
      }
      SqpPoint soc_trial;
      double soc_merit = 0.0;
      if (TryPoint(arc, alpha0, merit0, pred, &soc_trial, &soc_merit) &&
          EvalTrialDerivatives(&soc_trial)) {
        *trial = std::move(soc_trial);
        *soc = true;
        return true;
      }
    }
    if (accepted) {
      *soc = !correction.empty();
      if (EvalTrialDerivatives(trial)) return true;
      merit = std::numeric_limits<double>::infinity();
    }
    // Quadratic interpolation of the merit along the step, safeguarded
    // to [0.1, 0.5] alpha; halving when the trial was not finite.
    double next = 0.5 * *alpha;
    if (std::isfinite(merit)) {
      const double slope = -pred;
      const double curvature = merit - merit0 - *alpha * slope;
      if (curvature > 0.0) {
        next = -slope * *alpha * *alpha / (2.0 * curvature);
      }
      next = std::min(std::max(next, 0.1 * *alpha), 0.5 * *alpha);
    }
    *alpha = next;
  }
  return false;
}

bool Minimizer::EvalTrialDerivatives(SqpPoint* trial) {
  trial->g.resize(problem_.n());
  trial->jacobian.resize(problem_.jacobian_rows().size());
  return problem_.EvalDerivatives(trial->x.data(), trial->g.data(),
                                  trial->jacobian.data());
}

// Moves to the trial point with full multiplier steps unless the line
// search all but rejected the step: with y <- y + alpha (y_qp - y) a short
// step leaves y, and so the curvature of the constraints in the Hessian,
// stale, which keeps the next steps long and short again. But the
// multipliers of a model the line search cut below kMinStepForMultipliers
// are as wrong as its step: adopting them made the next Hessian need a
// large inertia correction, whose short step restored them, and the
// iterates alternated between the two for thousands of iterations.
//
// After the penalty was raised at an infeasible stationary point, the
// first QP that meets its linearization ends the elastic phase, and the
// multipliers restart at zero instead (as IPOPT's do after its
// restoration phase): those of the elastic phase grew with rho, and any
// QP solved with their curvature in H returns multipliers of the same
// size, H and y keeping each other inflated (HS116: |y| ~ 1e6 against
// 2e3 at the solution, docs/solver.md).
void Minimizer::AcceptStep(const QpSolution& qp, SqpPoint* trial) {
  const int n = problem_.n();
  const bool keep_multipliers =
      have_multipliers_ && current_.step_length < kMinStepForMultipliers;
  std::vector<double> y_new = keep_multipliers ? y_ : qp.y;
  std::vector<double> z_new = keep_multipliers ? z_ : qp.z;
  if (elastic_multipliers_ && !last_qp_elastic_) {
    elastic_multipliers_ = false;
    std::fill(y_new.begin(), y_new.end(), 0.0);
    std::fill(z_new.begin(), z_new.end(), 0.0);
  }
  if (hessian_.kind() != SqpHessian::Kind::kExact) {
    std::vector<double> s(n), r(n), jty_old(n), jty_new(n);
    problem_.JacobianTransposeTimes(point_.jacobian.data(), y_new.data(),
                                    jty_old.data());
    problem_.JacobianTransposeTimes(trial->jacobian.data(), y_new.data(),
                                    jty_new.data());
    for (int j = 0; j < n; ++j) {
      s[j] = trial->x[j] - point_.x[j];
      r[j] = (trial->g[j] + jty_new[j]) - (point_.g[j] + jty_old[j]);
    }
    hessian_.Update(s, r);
  }
  point_ = std::move(*trial);
  y_ = std::move(y_new);
  z_ = std::move(z_new);
  have_multipliers_ = true;
}

// The filter decides the step when it is on and the QP converged (an
// inexact QP's step is no Newton step it could trust); the l1 merit function
// otherwise, and as the filter's restoration when it finds no step: its
// penalty steers towards feasibility and detects infeasibility. After a
// merit step the filter starts afresh.
bool Minimizer::SearchStep(const QpSolution& qp, SqpPoint* trial, double* alpha,
                           int* trials, bool* soc) {
  filter_active_ = options_.filter_line_search && qp.converged;
  if (filter_active_ && LineSearch(qp, trial, alpha, trials, soc)) {
    if (!f_type_) filter_.Add(theta_, point_.f);
    return true;
  }
  filter_active_ = false;
  const bool moved = LineSearch(qp, trial, alpha, trials, soc);
  if (moved && options_.filter_line_search) filter_.Reset(theta0_);
  return moved;
}

// One major iteration: Hessian, QP, line search, step. False when the
// solve has finished (its status set).
bool Minimizer::Iterate() {
  ++iteration_;
  current_ = IterationSummary();
  // The QP's and the line search's (second-order corrections), so that the
  // iterations' counts add up to the solve's.
  const int factorizations_before = kkt_.num_factorizations();
  if (!ComputeHessian()) return false;
  QpSolution qp;
  if (!SolveQp(last_errors_, &qp)) return false;
  SqpPoint trial;
  double alpha = 0.0;
  int trials = 0;
  bool soc = false;
  const bool moved = SearchStep(qp, &trial, &alpha, &trials, &soc);
  DescribeStep(qp, alpha, trials, soc,
               kkt_.num_factorizations() - factorizations_before);
  if (!moved) return HandleLineSearchFailure();
  AdaptProximal(alpha);
  bfgs_reset_ = false;
  const double moved_by = alpha * current_.step_norm;
  tiny_steps_ =
      moved_by <= 1e-14 * (1.0 + NormInf(point_.x)) ? tiny_steps_ + 1 : 0;
  AcceptStep(qp, &trial);
  return tiny_steps_ < kMaxTinySteps || RaisePenaltyToMaximum() ||
         !StopWithoutProgress();
}

// Steps that vanish at an infeasible point may have found a stationary
// point of the violation, which only the maximal penalty tells apart: the
// penalty goes there before the solve gives up (StopWithoutProgress).
// False when it is there already or the point is feasible.
bool Minimizer::RaisePenaltyToMaximum() {
  if (penalty_ >= options_.max_penalty ||
      last_errors_.max_violation <= options_.constraint_tolerance) {
    return false;
  }
  penalty_ = options_.max_penalty;
  tiny_steps_ = 0;
  return true;
}

void Minimizer::DescribeStep(const QpSolution& qp, double alpha, int trials,
                             bool soc, int factorizations) {
  current_.step_norm = NormInf(qp.d);
  current_.step_length = alpha;
  current_.regularization = qp.regularization;
  current_.line_search_trials = trials;
  current_.factorizations = factorizations;
  current_.note = soc ? "soc" : (qp.shortcut ? "eqp" : "");
  if (qp.shortcut && !soc && qp.repairs > 0) {
    current_.note += "+" + std::to_string(qp.repairs);
  }
  if (IsElastic(
          qp, L1Violation(point_.c, problem_.c_lower(), problem_.c_upper()))) {
    current_.note += " elastic";
  }
  if (!qp.converged) current_.note += " qp-inexact";
}

void Minimizer::AdaptProximal(double alpha) {
  if (alpha < 0.5) {
    proximal_ = std::max(kProximalGrowth * proximal_, kFirstProximal);
  } else if (alpha == 1.0) {
    proximal_ /= kProximalGrowth;
    if (proximal_ < kMinProximal) proximal_ = 0.0;
  }
}

// Acceptable if the point already is; a shorter step (a larger proximal
// term) while it may still grow; one reset of a quasi-Newton model;
// else a numerical failure. False when the solve has finished.
bool Minimizer::HandleLineSearchFailure() {
  if (acceptable_count_ > 0) {
    Finish(TerminationType::kAcceptable,
           "acceptable: the line search cannot improve further at a point "
           "that satisfies the acceptable tolerances");
    return false;
  }
  if (proximal_ < kMaxProximal) {
    proximal_ = std::max(100.0 * proximal_, kFirstProximal);
    return true;
  }
  if (hessian_.kind() != SqpHessian::Kind::kExact && !bfgs_reset_) {
    hessian_.Reset();
    qp_solver_.ResetActiveSet();
    bfgs_reset_ = true;
    return true;
  }
  if (!search_evaluated_) {
    Finish(TerminationType::kEvaluationError,
           "the NLP could not be evaluated (a failed or non-finite "
           "evaluation) at any trial point of the line search, down to "
           "min_step_length");
    return false;
  }
  Finish(TerminationType::kNumericalFailure,
         "line search failed: no acceptable step along the QP direction");
  return false;
}

// After kMaxTinySteps steps that did not change x. Always returns true
// (the solve has finished).
bool Minimizer::StopWithoutProgress() {
  const KktErrors errors = ComputeKktErrors(problem_, point_, y_, z_);
  Record(errors);
  if (acceptable_count_ > 0) {
    Finish(TerminationType::kAcceptable,
           "acceptable: no further progress at a point that satisfies the "
           "acceptable tolerances");
  } else if (infeasible_stall_ > 0 &&
             errors.max_violation > options_.constraint_tolerance) {
    // The stall rule's evidence, at the maximal penalty (RaisePenaltyToMaximum
    // went there), before its count is full.
    Finish(TerminationType::kLocallyInfeasible,
           "locally infeasible: at the maximal penalty the linearized "
           "constraints admit no reduction of the violation (max violation " +
               FormatNumber(errors.max_violation) + "), and no step changes x");
  } else {
    Finish(TerminationType::kNumericalFailure,
           "no progress: " + std::to_string(kMaxTinySteps) +
               " consecutive steps too short to change x");
  }
  return true;
}

// An evaluation that threw ends the solve at the point reached, whatever
// the solve was doing (a line search that backtracked from it, or a stop
// the failed evaluation caused). True when it did.
bool Minimizer::StopOnException() {
  if (problem_.exception_message().empty()) return false;
  Finish(TerminationType::kEvaluationError,
         "an evaluation threw: " + problem_.exception_message());
  return true;
}

void Minimizer::Run(Nlp* nlp, const WarmStart& start) {
  summary_->backend = "sqp";
  if (Setup(nlp, start)) {
    while (true) {
      last_errors_ = ComputeKktErrors(problem_, point_, y_, z_);
      Record(last_errors_);
      if (StopOnException() || CheckTermination(last_errors_) || !Iterate()) {
        break;
      }
    }
  }
  StopOnException();
  FillSummary();
}

void Minimizer::FillSummary() {
  // The returned point, unscaled.
  const double sf = problem_.objective_scale();
  const int n = static_cast<int>(point_.x.size());
  summary_->num_iterations = iteration_;
  if (n > 0 && !start_evaluated_ &&
      summary_->termination_type == TerminationType::kEvaluationError) {
    // Not the values of the evaluation's zero fill.
    ReportUnevaluated(point_.x, problem_.m(), summary_);
  } else if (n > 0 && point_.c.size() == static_cast<size_t>(problem_.m()) &&
             point_.g.size() == static_cast<size_t>(n)) {
    const KktErrors e = ComputeKktErrors(problem_, point_, y_, z_);
    summary_->objective = point_.f / sf;
    summary_->max_constraint_violation = e.max_violation;
    summary_->stationarity = e.stationarity;
    summary_->complementarity = e.complementarity;
    summary_->unscaled_stationarity = e.unscaled_stationarity;
    summary_->unscaled_complementarity = e.unscaled_complementarity;
    summary_->x = point_.x;
    summary_->constraint_multipliers.resize(y_.size());
    for (size_t i = 0; i < y_.size(); ++i) {
      summary_->constraint_multipliers[i] =
          y_[i] * problem_.row_scale()[i] / sf;
    }
    summary_->bound_multipliers.resize(z_.size());
    for (size_t j = 0; j < z_.size(); ++j) {
      summary_->bound_multipliers[j] = z_[j] / sf;
    }
  }
  problem_.AddCountsTo(summary_);
  summary_->num_factorizations = kkt_.num_factorizations();
  summary_->linear_solver_seconds = kkt_.seconds();
  summary_->total_seconds = Seconds(start_time_);
  SetOtherSeconds(summary_);
  if (!finished_) {
    Finish(TerminationType::kNumericalFailure, "stopped without a status");
  }
}

// The first attempt ended locally infeasible below the maximal penalty
// (SqpSolver::Options::restart_when_infeasible), with budget left.
bool ShouldRestart(const SqpSolver::Options& options,
                   const SolverSummary& first, Clock::time_point start_time) {
  return options.restart_when_infeasible &&
         first.termination_type == TerminationType::kLocallyInfeasible &&
         !first.iterations.empty() &&
         first.iterations.front().penalty < options.max_penalty &&
         first.num_iterations < options.max_iterations &&
         Seconds(start_time) < options.max_seconds;
}

// The restart's summary, with the first attempt's work added: its counts,
// times and iterations.
void AddFirstAttempt(const SolverSummary& first, SolverSummary* restart) {
  restart->num_objective_evaluations += first.num_objective_evaluations;
  restart->num_gradient_evaluations += first.num_gradient_evaluations;
  restart->num_constraint_evaluations += first.num_constraint_evaluations;
  restart->num_jacobian_evaluations += first.num_jacobian_evaluations;
  restart->num_hessian_evaluations += first.num_hessian_evaluations;
  restart->num_factorizations += first.num_factorizations;
  restart->evaluation_seconds += first.evaluation_seconds;
  restart->linear_solver_seconds += first.linear_solver_seconds;
  SetOtherSeconds(restart);
  restart->iterations.insert(restart->iterations.begin(),
                             first.iterations.begin(), first.iterations.end());
  restart->message +=
      " (after a restart from the starting point at the maximal penalty; " +
      (first.message == restart->message
           ? std::string("the first attempt ended the same way)")
           : "the first attempt: " + first.message + ")");
}

// The solve, and once more from the start at the maximal penalty when
// the options ask for it (ShouldRestart).
void SolveWithRestart(const SqpSolver::Options& requested, Nlp* nlp,
                      const WarmStart& start, Clock::time_point start_time,
                      SqpLog* log, SolverSummary* summary) {
  SqpSolver::Options options = requested;
  options.acceptable_constraint_tolerance = std::max(
      options.acceptable_constraint_tolerance, options.constraint_tolerance);
  Minimizer(options, summary, start_time, 0).Run(nlp, start);
  if (!ShouldRestart(options, *summary, start_time)) return;
  log->Text("RESTART: " + summary->message +
            "; again from the starting point at the maximal penalty\n");
  SqpSolver::Options at_maximum = options;
  at_maximum.initial_penalty = options.max_penalty;
  SolverSummary restart;
  Minimizer(at_maximum, &restart, start_time, summary->num_iterations)
      .Run(nlp, start);
  AddFirstAttempt(*summary, &restart);
  *summary = std::move(restart);
}

}  // namespace

bool SqpSolver::Options::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (hessian != HessianApproximation::kExact &&
      hessian != HessianApproximation::kQuasiNewton &&
      hessian != HessianApproximation::kGaussNewton) {
    return fail("hessian must be exact, quasi_newton or gauss_newton");
  }
  if (!Positive(tolerance)) return fail("tolerance must be positive");
  if (!Positive(constraint_tolerance)) {
    return fail("constraint_tolerance must be positive");
  }
  if (!Positive(acceptable_tolerance) || acceptable_tolerance < tolerance) {
    return fail("acceptable_tolerance must be positive and >= tolerance");
  }
  if (!Positive(acceptable_constraint_tolerance)) {
    return fail("acceptable_constraint_tolerance must be positive");
  }
  if (!(acceptable_objective_change >= 0.0)) {
    return fail("acceptable_objective_change must be >= 0");
  }
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(max_seconds > 0.0)) {
    return fail("max_seconds must be positive (+inf: no limit)");
  }
  if (acceptable_iterations < 1) {
    return fail("acceptable_iterations must be >= 1");
  }
  if (!Positive(diverging_threshold) || !Positive(unbounded_objective)) {
    return fail("diverging_threshold and unbounded_objective must be positive");
  }
  if (!Positive(scaling_max_gradient)) {
    return fail("scaling_max_gradient must be positive");
  }
  if (qp_max_iterations < 1) return fail("qp_max_iterations must be >= 1");
  if (qp_shortcut_repairs < 0) return fail("qp_shortcut_repairs must be >= 0");
  if (qp_shortcut_stall_repairs < 0) {
    return fail("qp_shortcut_stall_repairs must be >= 0");
  }
  if (qp_shortcut_block_solves < 0) {
    return fail("qp_shortcut_block_solves must be >= 0");
  }
  if (qp_shortcut_block_min_variables < 0) {
    return fail("qp_shortcut_block_min_variables must be >= 0");
  }
  if (!Positive(qp_tolerance) || !Positive(qp_primal_tolerance)) {
    return fail("qp_tolerance and qp_primal_tolerance must be positive");
  }
  if (!(std::isfinite(qp_tolerance_forcing) && qp_tolerance_forcing >= 0.0) ||
      !Positive(qp_max_tolerance)) {
    return fail(
        "qp_tolerance_forcing must be finite and >= 0, qp_max_tolerance "
        "positive");
  }
  if (!Positive(initial_penalty) || !Positive(max_penalty) ||
      initial_penalty > max_penalty) {
    return fail("need 0 < initial_penalty <= max_penalty");
  }
  if (!Positive(max_relative_step)) {
    return fail("max_relative_step must be positive");
  }
  if (!(armijo > 0.0 && armijo < 0.5))
    return fail("armijo must be in (0, 0.5)");
  if (!(min_step_length > 0.0 && min_step_length < 1.0)) {
    return fail("min_step_length must be in (0, 1)");
  }
  if (!Positive(first_hessian_regularization) ||
      !Positive(min_hessian_regularization) ||
      !Positive(max_hessian_regularization) ||
      min_hessian_regularization > first_hessian_regularization ||
      first_hessian_regularization > max_hessian_regularization) {
    return fail(
        "need 0 < min_hessian_regularization <= first_hessian_regularization "
        "<= max_hessian_regularization");
  }
  if (!Positive(constraint_regularization)) {
    return fail("constraint_regularization must be positive");
  }
  if (hessian_regularization_decreases < 0) {
    return fail("hessian_regularization_decreases must be >= 0");
  }
  if (dense_bfgs_max_variables < 0) {
    return fail("dense_bfgs_max_variables must be >= 0");
  }
  return true;
}

SqpSolver::SqpSolver() = default;
SqpSolver::SqpSolver(Options options) : options_(std::move(options)) {}

bool SqpSolver::Solve(Nlp* nlp, const WarmStart& start,
                      SolverSummary* summary) const {
  if (summary == nullptr) return false;
  *summary = SolverSummary();
  const Clock::time_point start_time = Clock::now();
  SqpLog log(options_.log, options_.verbose);
  // The evaluations' exceptions are the Minimizer's outcomes already; what
  // can still escape is an allocation too large for the machine.
  try {
    SolveWithRestart(options_, nlp, start, start_time, &log, summary);
  } catch (...) {
    ReportSolveException(TerminationType::kNumericalFailure,
                         "exception during the solve", summary);
    // Not 0 and 0 for a point that was never evaluated.
    if (summary->iterations.empty()) {
      ReportUnevaluated(
          summary->x, static_cast<int>(summary->constraint_multipliers.size()),
          summary);
    }
    summary->total_seconds = Seconds(start_time);
  }
  log.Text(std::string("EXIT: ") +
           TerminationTypeToString(summary->termination_type) + ": " +
           summary->message + "\n");
  return IsSuccess(summary->termination_type);
}

}  // namespace walkopt
