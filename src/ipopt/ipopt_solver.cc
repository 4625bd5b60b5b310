// IpoptSolver: a walkopt::Nlp seen by IPOPT as an Ipopt::TNLP, and IPOPT's
// outcome written into walkopt's SolverSummary.
#include "walkopt/ipopt_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptCalculatedQuantities.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpJournalist.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpTimingStatistics.hpp>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "gauss_newton_nlp.h"
#include "nlp_structure.h"
#include "number_format.h"
#include "solve_exception.h"

namespace walkopt {
namespace {

// IPOPT 3.11 with MUMPS 5.5 (sequential, Debian's build) keeps global state:
// two IpoptApplications solving at once in one process crash (a segfault
// in `walkopt run -j3 --set solver.backend=ipopt`). Every IPOPT solve in
// the process holds this lock for the application's whole lifetime.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

using Clock = std::chrono::steady_clock;
using Ipopt::Index;
using Ipopt::Number;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A warm start (given multipliers) is kept this close to its bounds, and
// the barrier starts at this mu: a start near a solution stays near it
// (docs/performance.md, "IPOPT's warm start", has the values measured).
constexpr double kWarmStartPush = 1e-9;
constexpr double kWarmStartMuInit = 1e-6;

// IPOPT treats bounds beyond +-1e19 as absent; infinities are mapped there
// explicitly rather than relying on comparisons with inf inside IPOPT.
constexpr double kIpoptInfinity = 1e20;
double ToIpoptBound(double bound) {
  return std::max(-kIpoptInfinity, std::min(kIpoptInfinity, bound));
}

// max_cpu_time for max_seconds. IPOPT 3.11 takes inf (and even NaN)
// unchecked, but for no limit it gets a finite value past any solve, 1e20
// s (IPOPT 3.14's own default), rather than rely on how it handles inf.
double IpoptTimeLimit(double max_seconds) {
  return std::min(max_seconds, kIpoptInfinity);
}

// The Nlp behind IPOPT's TNLP interface. It counts and times every
// evaluation, records the iteration history, enforces the wall-time limit
// and turns exceptions from the Nlp into a stop request.
class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(Nlp* nlp, const WarmStart& start, bool exact_hessian,
              double max_seconds, Clock::time_point start_time,
              SolverSummary* summary)
      : nlp_(nlp),
        start_(start),
        exact_hessian_(exact_hessian),
        max_seconds_(max_seconds),
        start_time_(start_time),
        summary_(summary),
        n_(nlp->num_variables()),
        m_(nlp->num_constraints()),
        x_lower_(n_),
        x_upper_(n_),
        c_lower_(m_),
        c_upper_(m_) {
    nlp_->GetBounds(x_lower_.data(), x_upper_.data(), c_lower_.data(),
                    c_upper_.data());
  }

  bool time_limit_reached() const { return time_limit_reached_; }
  double max_seconds() const { return max_seconds_; }
  const std::string& exception_message() const { return exception_message_; }
  bool finalized() const { return finalized_; }
  // finalize_solution could evaluate f and c at the returned point.
  bool evaluated() const { return evaluated_; }
  double evaluation_seconds() const { return evaluation_seconds_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = nlp_->num_jacobian_nonzeros();
    nnz_h_lag = exact_hessian_ ? nlp_->num_hessian_nonzeros() : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index /*n*/, Number* x_l, Number* x_u, Index /*m*/,
                       Number* g_l, Number* g_u) override {
    for (int j = 0; j < n_; ++j) {
      x_l[j] = ToIpoptBound(x_lower_[j]);
      x_u[j] = ToIpoptBound(x_upper_[j]);
    }
    for (int i = 0; i < m_; ++i) {
      g_l[i] = ToIpoptBound(c_lower_[i]);
      g_u[i] = ToIpoptBound(c_upper_[i]);
    }
    return true;
  }

  bool get_starting_point(Index /*n*/, bool init_x, Number* x, bool init_z,
                          Number* z_L, Number* z_U, Index /*m*/,
                          bool init_lambda, Number* lambda) override {
    if (init_x) {
      if (start_.x.empty()) {
        nlp_->GetStartingPoint(x);
      } else {
        std::copy(start_.x.begin(), start_.x.end(), x);
      }
    }
    // walkopt's z = z_lower - z_upper; IPOPT keeps both parts nonnegative.
    if (init_z) {
      for (int j = 0; j < n_; ++j) {
        const double z = start_.bound_multipliers.empty()
                             ? 0.0
                             : start_.bound_multipliers[j];
        z_L[j] = std::max(z, 0.0);
        z_U[j] = std::max(-z, 0.0);
      }
    }
    if (init_lambda) {
      for (int i = 0; i < m_; ++i) {
        lambda[i] = start_.constraint_multipliers.empty()
                        ? 0.0
                        : start_.constraint_multipliers[i];
      }
    }
    return true;
  }

  bool eval_f(Index /*n*/, const Number* x, bool /*new_x*/,
              Number& obj_value) override {
    return Evaluate(&summary_->num_objective_evaluations,
                    [&] { return nlp_->EvalObjective(x, &obj_value); });
  }

  bool eval_grad_f(Index /*n*/, const Number* x, bool /*new_x*/,
                   Number* grad_f) override {
    return Evaluate(&summary_->num_gradient_evaluations,
                    [&] { return nlp_->EvalGradient(x, grad_f); });
  }

  bool eval_g(Index /*n*/, const Number* x, bool /*new_x*/, Index /*m*/,
              Number* g) override {
    return Evaluate(&summary_->num_constraint_evaluations,
                    [&] { return nlp_->EvalConstraints(x, g); });
  }

  bool eval_jac_g(Index /*n*/, const Number* x, bool /*new_x*/, Index /*m*/,
                  Index /*nele_jac*/, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      nlp_->GetJacobianStructure(iRow, jCol);
      return true;
    }
    return Evaluate(&summary_->num_jacobian_evaluations,
                    [&] { return nlp_->EvalJacobian(x, values); });
  }

  bool eval_h(Index /*n*/, const Number* x, bool /*new_x*/, Number obj_factor,
              Index /*m*/, const Number* lambda, bool /*new_lambda*/,
              Index /*nele_hess*/, Index* iRow, Index* jCol,
              Number* values) override {
    if (!exact_hessian_) return false;
    if (values == nullptr) {
      nlp_->GetHessianStructure(iRow, jCol);
      return true;
    }
    return Evaluate(&summary_->num_hessian_evaluations, [&] {
      return nlp_->EvalHessian(x, obj_factor, lambda, values);
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter,
                             Number obj_value, Number inf_pr, Number inf_du,
                             Number mu, Number d_norm,
                             Number regularization_size, Number /*alpha_du*/,
                             Number alpha_pr, Index ls_trials,
                             const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    IterationSummary line;
    line.iteration = iter;
    line.objective = obj_value;
    line.primal_infeasibility = inf_pr;
    line.dual_infeasibility = inf_du;
    line.complementarity =
        ip_cq != nullptr ? ip_cq->curr_complementarity(0.0, Ipopt::NORM_MAX)
                         : mu;
    line.step_norm = d_norm;
    line.step_length = alpha_pr;
    line.regularization = regularization_size;
    line.line_search_trials = ls_trials;
    line.factorizations = -1;  // not reported by IPOPT
    line.note = mode == Ipopt::RestorationPhaseMode ? "restore" : "";
    summary_->iterations.push_back(line);
    // Stop cleanly after an exception in the Nlp (IPOPT would otherwise
    // treat it as an evaluation error and keep backtracking).
    if (!exception_message_.empty()) return false;
    if (SecondsSince(start_time_) > max_seconds_) {
      time_limit_reached_ = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Index /*n*/,
                         const Number* x, const Number* z_L, const Number* z_U,
                         Index /*m*/, const Number* /*g*/, const Number* lambda,
                         Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    finalized_ = true;
    summary_->x.assign(x, x + n_);
    summary_->constraint_multipliers.assign(lambda, lambda + m_);
    summary_->bound_multipliers.resize(n_);
    for (int j = 0; j < n_; ++j) {
      summary_->bound_multipliers[j] = z_L[j] - z_U[j];
    }
    // IPOPT's obj_value and g are those of its own last iterate, inside
    // its relaxed bounds, while x is moved back onto the bounds: the
    // summary's values are evaluated at x.
    evaluated_ = EvaluateAt(x);
  }

 private:
  // Counts, times and guards one evaluation; an exception becomes a failed
  // evaluation here and a stop at the next iteration.
  template <class Function>
  bool Evaluate(int* counter, Function function) {
    ++*counter;
    const Clock::time_point begin = Clock::now();
    bool ok = false;
    try {
      ok = function();
    } catch (const std::exception& e) {
      if (exception_message_.empty()) exception_message_ = e.what();
    } catch (...) {
      if (exception_message_.empty()) exception_message_ = "unknown exception";
    }
    evaluation_seconds_ += SecondsSince(begin);
    return ok;
  }

  // The objective and the violation at x into the summary; false when
  // either is not finite there.
  bool EvaluateAt(const Number* x) {
    double f = 0.0;
    std::vector<double> c(m_);
    if (!Evaluate(&summary_->num_objective_evaluations,
                  [&] { return nlp_->EvalObjective(x, &f); }) ||
        !Evaluate(&summary_->num_constraint_evaluations,
                  [&] { return nlp_->EvalConstraints(x, c.data()); })) {
      return false;
    }
    if (!std::isfinite(f)) return false;
    for (double value : c) {
      if (!std::isfinite(value)) return false;
    }
    const double violation = MaxViolation(x, c.data());
    summary_->objective = f;
    summary_->max_constraint_violation = violation;
    return true;
  }

  double MaxViolation(const Number* x, const Number* g) const {
    double violation = 0.0;
    for (int j = 0; j < n_; ++j) {
      violation = std::max({violation, x_lower_[j] - x[j], x[j] - x_upper_[j]});
    }
    for (int i = 0; i < m_; ++i) {
      violation = std::max({violation, c_lower_[i] - g[i], g[i] - c_upper_[i]});
    }
    return violation;
  }

  Nlp* nlp_;
  const WarmStart& start_;
  const bool exact_hessian_;
  const double max_seconds_;
  const Clock::time_point start_time_;
  SolverSummary* summary_;
  const int n_, m_;
  std::vector<double> x_lower_, x_upper_, c_lower_, c_upper_;
  bool time_limit_reached_ = false;
  bool finalized_ = false;
  bool evaluated_ = false;
  std::string exception_message_;
  double evaluation_seconds_ = 0.0;
};

struct StatusMapping {
  Ipopt::ApplicationReturnStatus status;
  TerminationType type;
  const char* text;
};

constexpr StatusMapping kStatusMappings[] = {
    {Ipopt::Solve_Succeeded, TerminationType::kConverged,
     "optimal solution found"},
    {Ipopt::Solved_To_Acceptable_Level, TerminationType::kAcceptable,
     "solved to acceptable level"},
    {Ipopt::Feasible_Point_Found, TerminationType::kAcceptable,
     "feasible point found (square problem)"},
    {Ipopt::Infeasible_Problem_Detected, TerminationType::kLocallyInfeasible,
     "converged to a point of local infeasibility"},
    {Ipopt::Search_Direction_Becomes_Too_Small,
     TerminationType::kNumericalFailure, "search direction becomes too small"},
    {Ipopt::Diverging_Iterates, TerminationType::kDiverging,
     "iterates diverging; problem might be unbounded"},
    {Ipopt::User_Requested_Stop, TerminationType::kNumericalFailure,
     "stopped by the intermediate callback"},
    {Ipopt::Maximum_Iterations_Exceeded, TerminationType::kIterationLimit,
     "maximum number of iterations exceeded"},
    {Ipopt::Maximum_CpuTime_Exceeded, TerminationType::kTimeLimit,
     "maximum CPU time exceeded"},
    {Ipopt::Restoration_Failed, TerminationType::kNumericalFailure,
     "restoration phase failed (degenerate constraints or wrong "
     "derivatives?)"},
    {Ipopt::Error_In_Step_Computation, TerminationType::kNumericalFailure,
     "error in step computation"},
    {Ipopt::Not_Enough_Degrees_Of_Freedom, TerminationType::kInvalidInput,
     "not enough degrees of freedom (more equalities than variables)"},
    {Ipopt::Invalid_Problem_Definition, TerminationType::kInvalidInput,
     "invalid problem definition (e.g. lower bound above upper bound)"},
    {Ipopt::Invalid_Option, TerminationType::kInvalidInput,
     "invalid option (e.g. a linear_solver this IPOPT was not built with; "
     "Debian's has mumps)"},
    {Ipopt::Invalid_Number_Detected, TerminationType::kEvaluationError,
     "invalid number in NLP function or derivative detected"},
    {Ipopt::Unrecoverable_Exception, TerminationType::kNumericalFailure,
     "unrecoverable exception inside IPOPT"},
    {Ipopt::NonIpopt_Exception_Thrown, TerminationType::kEvaluationError,
     "exception thrown outside IPOPT"},
    {Ipopt::Insufficient_Memory, TerminationType::kNumericalFailure,
     "insufficient memory"},
    {Ipopt::Internal_Error, TerminationType::kNumericalFailure,
     "internal error in IPOPT"},
};

void MapStatus(Ipopt::ApplicationReturnStatus status,
               const TnlpAdapter& adapter, SolverSummary* summary) {
  summary->termination_type = TerminationType::kNumericalFailure;
  summary->message = "IPOPT: unknown return status " + std::to_string(status);
  for (const StatusMapping& mapping : kStatusMappings) {
    if (mapping.status == status) {
      summary->termination_type = mapping.type;
      summary->message = std::string("IPOPT: ") + mapping.text;
    }
  }
  if (!adapter.exception_message().empty()) {
    summary->termination_type = TerminationType::kEvaluationError;
    summary->message = "IPOPT stopped: the NLP threw an exception: " +
                       adapter.exception_message();
  } else if (status == Ipopt::User_Requested_Stop &&
             adapter.time_limit_reached()) {
    summary->termination_type = TerminationType::kTimeLimit;
    summary->message = "IPOPT: maximum wall time exceeded";
  }
  if (summary->termination_type == TerminationType::kTimeLimit) {
    summary->message +=
        " (limit " + FormatDouble(adapter.max_seconds()) + " s)";
  }
}

bool Reject(const std::string& message, SolverSummary* summary) {
  summary->termination_type = TerminationType::kInvalidInput;
  summary->message = message;
  return false;
}

// Sets one option; IPOPT rejects unknown names and out-of-range values.
class OptionSetter {
 public:
  explicit OptionSetter(Ipopt::OptionsList* options) : options_(options) {}
  void Numeric(const char* name, double value) {
    Record(name, options_->SetNumericValue(name, value));
  }
  void Integer(const char* name, int value) {
    Record(name, options_->SetIntegerValue(name, value));
  }
  void String(const char* name, const std::string& value) {
    Record(name, options_->SetStringValue(name, value));
  }
  const std::string& first_rejected() const { return first_rejected_; }

 private:
  void Record(const char* name, bool accepted) {
    if (!accepted && first_rejected_.empty()) first_rejected_ = name;
  }
  Ipopt::OptionsList* options_;
  std::string first_rejected_;
};

void ReadTimes(Ipopt::IpoptApplication& app, double total_seconds,
               double evaluation_seconds, SolverSummary* summary) {
  double linear = 0.0;
  Ipopt::SmartPtr<Ipopt::IpoptData> data = app.IpoptDataObject();
  if (Ipopt::IsValid(data)) {
    Ipopt::TimingStatistics& timing = data->TimingStats();
    linear = timing.LinearSystemSymbolicFactorization().TotalWallclockTime() +
             timing.LinearSystemFactorization().TotalWallclockTime() +
             timing.LinearSystemBackSolve().TotalWallclockTime();
  }
  summary->total_seconds = total_seconds;
  summary->evaluation_seconds = std::min(evaluation_seconds, total_seconds);
  summary->linear_solver_seconds =
      std::min(linear, total_seconds - summary->evaluation_seconds);
  summary->other_seconds =
      std::max(0.0, total_seconds - summary->evaluation_seconds -
                        summary->linear_solver_seconds);
}

void ReadStatistics(Ipopt::IpoptApplication& app, SolverSummary* summary) {
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app.Statistics();
  if (!Ipopt::IsValid(stats)) return;
  summary->num_iterations = stats->IterationCount();
  double dual = 0.0, violation = 0.0, compl_ = 0.0, kkt = 0.0;
  stats->ScaledInfeasibilities(dual, violation, compl_, kkt);
  summary->stationarity = dual;
  summary->complementarity = compl_;
  stats->Infeasibilities(dual, violation, compl_, kkt);
  summary->unscaled_stationarity = dual;
  summary->unscaled_complementarity = compl_;
}

// IPOPT 3.11 can report convergence with its own unscaled dual
// infeasibility above dual_inf_tol, which its test requires: seen with the
// limited-memory Hessian on dependent rows, after MUMPS failed and the
// multipliers could not be recomputed. Its statistics then contradict its
// status, and the point is no solution.
void RefuseContradictedConvergence(double dual_inf_tol,
                                   SolverSummary* summary) {
  if (summary->termination_type != TerminationType::kConverged ||
      !(summary->unscaled_stationarity > dual_inf_tol)) {
    return;
  }
  char text[160];
  std::snprintf(text, sizeof(text),
                "IPOPT reported convergence, but its dual infeasibility "
                "%.3g is above dual_inf_tol (%.3g)",
                summary->unscaled_stationarity, dual_inf_tol);
  summary->termination_type = TerminationType::kNumericalFailure;
  summary->message = text;
}

// Where IPOPT returned no point that walkopt could evaluate. Without an
// iteration 0 IPOPT never evaluated its start, and the point it returns is
// its start pushed off the bounds: the start is reported, within its bounds
// (as the SQP reports it). A later point that cannot be evaluated is
// reported as it is, with the evaluation error even where IPOPT claimed
// success. After ReadStatistics, whose values are those of IPOPT's iterate.
void ReportUnevaluatedPoint(const TnlpAdapter& adapter,
                            const std::vector<double>& start, int m,
                            SolverSummary* summary) {
  if (adapter.finalized() && adapter.evaluated()) return;
  const bool at_start = summary->iterations.empty() || summary->x.empty();
  ReportUnevaluated(at_start ? start : summary->x, m, summary);
  if (IsSuccess(summary->termination_type)) {
    summary->termination_type = TerminationType::kEvaluationError;
    summary->message =
        "the point IPOPT returned as its solution could not be evaluated";
  }
}

}  // namespace

bool IpoptSolver::Options::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  auto positive = [](double value) {
    return std::isfinite(value) && value > 0.0;
  };
  if (hessian != HessianApproximation::kExact &&
      hessian != HessianApproximation::kQuasiNewton &&
      hessian != HessianApproximation::kGaussNewton) {
    return fail("hessian must be exact, quasi_newton or gauss_newton");
  }
  if (!positive(tolerance)) return fail("tolerance must be finite and > 0");
  if (!positive(constraint_tolerance)) {
    return fail("constraint_tolerance must be finite and > 0");
  }
  if (!std::isfinite(acceptable_tolerance) ||
      acceptable_tolerance < tolerance) {
    return fail("acceptable_tolerance must be finite and >= tolerance");
  }
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  // +inf is what "no time limit" is; NaN compares false.
  if (!(max_seconds > 0.0)) {
    return fail("max_seconds must be > 0 (+inf: no limit)");
  }
  if (print_level < 0 || print_level > 12) {
    return fail("print_level must be in [0, 12]");
  }
  if (linear_solver.empty()) return fail("linear_solver must be named");
  if (limited_memory_max_history < 1) {
    return fail("limited_memory_max_history must be >= 1");
  }
  if (!positive(dual_inf_tol)) return fail("dual_inf_tol must be > 0");
  if (!positive(compl_inf_tol)) return fail("compl_inf_tol must be > 0");
  if (!std::isfinite(bound_relax_factor) || bound_relax_factor < 0.0) {
    return fail("bound_relax_factor must be finite and >= 0");
  }
  return true;
}

IpoptSolver::IpoptSolver() = default;
IpoptSolver::IpoptSolver(Options options) : options_(std::move(options)) {}

bool IpoptSolver::Solve(Nlp* nlp, const WarmStart& start,
                        SolverSummary* summary) const {
  if (summary == nullptr) return false;
  const Clock::time_point start_time = Clock::now();
  *summary = SolverSummary();
  summary->backend = "ipopt";
  summary->num_factorizations = -1;  // IPOPT does not report it

  std::string error;
  if (!options_.IsValid(&error)) {
    return Reject("invalid IPOPT options: " + error, summary);
  }
  if (nlp == nullptr) return Reject("IpoptSolver: nlp is null", summary);

  // Gauss-Newton: IPOPT gets the same matrix as the SQP, as its "exact"
  // Hessian (positive semidefinite in the objective part; IPOPT's own
  // inertia correction handles the constraint curvature).
  std::unique_ptr<GaussNewtonNlp> gauss_newton;
  // IPOPT reads the patterns unchecked: an index out of range is a crash.
  // The NLP it sees is checked first, as the SQP checks it, and its start.
  NlpStructure structure;
  std::vector<double> x0;
  try {
    if (options_.hessian == HessianApproximation::kGaussNewton) {
      gauss_newton = std::make_unique<GaussNewtonNlp>(nlp);
      if (!gauss_newton->Initialize(&error)) return Reject(error, summary);
      nlp = gauss_newton.get();
    }
    if (!ReadNlpStructure(*nlp, &structure, &error) ||
        !ReadStart(*nlp, structure.x_lower, structure.x_upper, structure.m,
                   start, &x0, &error)) {
      return Reject(error, summary);
    }
    if (gauss_newton != nullptr &&
        !gauss_newton->CheckResiduals(x0.data(), &error)) {
      return Reject(error, summary);
    }
  } catch (...) {
    ReportSolveException(TerminationType::kEvaluationError,
                         "an evaluation threw", summary);
    ReportUnevaluated(x0, structure.m, summary);
    summary->total_seconds = SecondsSince(start_time);
    return false;
  }

  try {
    const bool exact = options_.hessian != HessianApproximation::kQuasiNewton &&
                       nlp->has_hessian();
    // One IPOPT solve at a time in the process: held to the end of this
    // block, so app and adapter (declared after it) are destroyed first.
    // Times and the time limit count from the moment the lock is held, so
    // a solve that waited for another is not charged for the wait.
    std::lock_guard<std::mutex> ipopt_lock(IpoptMutex());
    const Clock::time_point solve_start = Clock::now();
    Ipopt::SmartPtr<TnlpAdapter> adapter = new TnlpAdapter(
        nlp, start, exact, options_.max_seconds, solve_start, summary);

    Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
        new Ipopt::IpoptApplication(/*create_console_out=*/options_.verbose);
    OptionSetter set(Ipopt::GetRawPtr(app->Options()));
    set.String("option_file_name", "");
    set.String("sb", "yes");
    set.Integer("print_level", options_.verbose ? options_.print_level : 0);
    set.Numeric("tol", options_.tolerance);
    set.Numeric("constr_viol_tol", options_.constraint_tolerance);
    set.Numeric("dual_inf_tol", options_.dual_inf_tol);
    set.Numeric("compl_inf_tol", options_.compl_inf_tol);
    set.Numeric("acceptable_tol", options_.acceptable_tolerance);
    set.Numeric(
        "acceptable_constr_viol_tol",
        std::max(options_.acceptable_tolerance, options_.constraint_tolerance));
    set.Numeric("bound_relax_factor", options_.bound_relax_factor);
    set.Integer("max_iter", options_.max_iterations);
    set.Numeric("max_cpu_time", IpoptTimeLimit(options_.max_seconds));
    set.String("linear_solver", options_.linear_solver);
    set.String("hessian_approximation", exact ? "exact" : "limited-memory");
    // A derivative that reports success with a NaN is the NLP's error
    // (Invalid_Number_Detected), as f and c are, not a failed step.
    set.String("check_derivatives_for_naninf", "yes");
    set.Integer("limited_memory_max_history",
                options_.limited_memory_max_history);
    const bool warm = !start.constraint_multipliers.empty() ||
                      !start.bound_multipliers.empty();
    set.String("warm_start_init_point", warm ? "yes" : "no");
    if (warm) {
      // IPOPT's defaults push a warm start 1e-3 into its bounds and restart
      // the barrier at mu = 0.1, which moves a solution's own start away
      // from it: the walking step's case B took 139 iterations to another
      // optimum (docs/performance.md, "IPOPT's warm start").
      for (const char* push :
           {"warm_start_bound_push", "warm_start_bound_frac",
            "warm_start_slack_bound_push", "warm_start_slack_bound_frac",
            "warm_start_mult_bound_push"}) {
        set.Numeric(push, kWarmStartPush);
      }
      set.Numeric("mu_init", kWarmStartMuInit);
    }
    if (!set.first_rejected().empty()) {
      return Reject("IPOPT rejected option " + set.first_rejected(), summary);
    }
    if (options_.log != nullptr) {
      Ipopt::SmartPtr<Ipopt::StreamJournal> journal =
          new Ipopt::StreamJournal("walkopt_log", Ipopt::J_NONE);
      journal->SetOutputStream(options_.log);
      journal->SetAllPrintLevels(
          static_cast<Ipopt::EJournalLevel>(options_.print_level));
      app->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal));
    }

    // Initialize() reads the file named by option_file_name: "" reads none.
    Ipopt::ApplicationReturnStatus status = app->Initialize();
    if (status != Ipopt::Solve_Succeeded) {
      return Reject(
          "IPOPT initialization failed (status " + std::to_string(status) + ")",
          summary);
    }
    status = app->OptimizeTNLP(Ipopt::GetRawPtr(adapter));

    MapStatus(status, *adapter, summary);
    ReadStatistics(*app, summary);
    RefuseContradictedConvergence(options_.dual_inf_tol, summary);
    ReportUnevaluatedPoint(*adapter, x0, structure.m, summary);
    if (!exact && options_.hessian == HessianApproximation::kExact) {
      summary->message += " (the NLP has no Hessian: limited-memory BFGS used)";
    }
    ReadTimes(*app, SecondsSince(solve_start), adapter->evaluation_seconds(),
              summary);
  } catch (...) {
    ReportSolveException(TerminationType::kNumericalFailure,
                         "IPOPT threw an exception", summary);
    summary->total_seconds = SecondsSince(start_time);
  }
  return IsSuccess(summary->termination_type);
}

}  // namespace walkopt
