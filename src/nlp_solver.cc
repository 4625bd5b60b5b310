#include "walkopt/nlp_solver.h"

#include <cmath>
#include <string>

#include "nlp_structure.h"
#include "number_format.h"
#include "solve_exception.h"
#include "walkopt/sqp_solver.h"
#ifdef WALKOPT_WITH_IPOPT
#include "walkopt/ipopt_solver.h"
#endif

namespace walkopt {
namespace {

bool Fail(const std::string& text, std::string* error) {
  if (error != nullptr) *error = text;
  return false;
}

bool IsPositiveFinite(double value) {
  return std::isfinite(value) && value > 0.0;
}

// A backend's own Options with the common fields taken from `options`.
template <class BackendOptions>
BackendOptions MapCommonOptions(const NlpSolverOptions& options) {
  BackendOptions mapped;
  static_cast<CommonSolverOptions&>(mapped) = options;
  return mapped;
}

void ReportInvalidInput(SolverBackend backend, const std::string& message,
                        SolverSummary* summary) {
  *summary = SolverSummary();
  summary->backend = SolverBackendToString(backend);
  // As IpoptSolver reports it: IPOPT counts no factorizations.
  if (backend == SolverBackend::kIpopt) summary->num_factorizations = -1;
  summary->termination_type = TerminationType::kInvalidInput;
  summary->message = message;
}

bool RunBackend(Nlp* nlp, const NlpSolverOptions& options,
                const WarmStart& start, SolverSummary* summary) {
  switch (options.backend) {
    case SolverBackend::kSqp: {
      SqpSolver::Options sqp = MapCommonOptions<SqpSolver::Options>(options);
      sqp.qp_tolerance_forcing = options.qp_tolerance_forcing;
      sqp.qp_shortcut_stall_repairs = options.qp_shortcut_stall_repairs;
      sqp.qp_shortcut_block_solves = options.qp_shortcut_block_solves;
      sqp.qp_shortcut_block_min_variables =
          options.qp_shortcut_block_min_variables;
      sqp.hessian_regularization_decreases =
          options.hessian_regularization_decreases;
      sqp.restart_when_infeasible = options.restart_when_infeasible;
      return SqpSolver(sqp).Solve(nlp, start, summary);
    }
    case SolverBackend::kIpopt:
#ifdef WALKOPT_WITH_IPOPT
    {
      IpoptSolver::Options ipopt =
          MapCommonOptions<IpoptSolver::Options>(options);
      ipopt.bound_relax_factor = options.ipopt_bound_relax_factor;
      return IpoptSolver(ipopt).Solve(nlp, start, summary);
    }
#else
      break;
#endif
  }
  ReportInvalidInput(options.backend,
                     "solver backend unavailable in this build", summary);
  return false;
}

}  // namespace

const char* SolverBackendToString(SolverBackend backend) {
  switch (backend) {
    case SolverBackend::kSqp:
      return "sqp";
    case SolverBackend::kIpopt:
      return "ipopt";
  }
  return "unknown";
}

bool StringToSolverBackend(const std::string& name, SolverBackend* backend) {
  if (name == "sqp") {
    *backend = SolverBackend::kSqp;
  } else if (name == "ipopt") {
    *backend = SolverBackend::kIpopt;
  } else {
    return false;
  }
  return true;
}

bool IsBackendAvailable(SolverBackend backend) {
  switch (backend) {
    case SolverBackend::kSqp:
      return true;
    case SolverBackend::kIpopt:
#ifdef WALKOPT_WITH_IPOPT
      return true;
#else
      return false;
#endif
  }
  return false;
}

const char* HessianApproximationToString(HessianApproximation h) {
  switch (h) {
    case HessianApproximation::kExact:
      return "exact";
    case HessianApproximation::kQuasiNewton:
      return "quasi_newton";
    case HessianApproximation::kGaussNewton:
      return "gauss_newton";
  }
  return "unknown";
}

bool StringToHessianApproximation(const std::string& name,
                                  HessianApproximation* h) {
  if (name == "exact") {
    *h = HessianApproximation::kExact;
  } else if (name == "quasi_newton") {
    *h = HessianApproximation::kQuasiNewton;
  } else if (name == "gauss_newton") {
    *h = HessianApproximation::kGaussNewton;
  } else {
    return false;
  }
  return true;
}

bool NlpSolverOptions::IsValid(std::string* error) const {
  if (backend != SolverBackend::kSqp && backend != SolverBackend::kIpopt) {
    return Fail("solver.backend must be sqp or ipopt", error);
  }
  if (!IsBackendAvailable(backend)) {
    return Fail(std::string("solver.backend is ") +
                    SolverBackendToString(backend) +
                    ", but walkopt was built without it (rebuild with "
                    "WALKOPT_WITH_IPOPT=ON and IPOPT installed, e.g. Debian's "
                    "coinor-libipopt-dev, or use solver.backend: sqp)",
                error);
  }
  if (hessian != HessianApproximation::kExact &&
      hessian != HessianApproximation::kQuasiNewton &&
      hessian != HessianApproximation::kGaussNewton) {
    return Fail("solver.hessian must be exact, quasi_newton or gauss_newton",
                error);
  }
  if (!IsPositiveFinite(tolerance)) {
    return Fail("solver.tolerance must be finite and > 0, got " +
                    FormatDouble(tolerance),
                error);
  }
  if (!IsPositiveFinite(constraint_tolerance)) {
    return Fail("solver.constraint_tolerance must be finite and > 0, got " +
                    FormatDouble(constraint_tolerance),
                error);
  }
  if (!std::isfinite(acceptable_tolerance) ||
      acceptable_tolerance < tolerance) {
    return Fail(
        "solver.acceptable_tolerance must be finite and >= "
        "solver.tolerance, got " +
            FormatDouble(acceptable_tolerance),
        error);
  }
  if (max_iterations < 0) {
    return Fail("solver.max_iterations must be >= 0, got " +
                    std::to_string(max_iterations),
                error);
  }
  // +inf is what "no time limit" is; NaN compares false.
  if (!(max_seconds > 0.0)) {
    return Fail("solver.max_seconds must be > 0 (+inf: no limit), got " +
                    FormatDouble(max_seconds),
                error);
  }
  if (!std::isfinite(qp_tolerance_forcing) || qp_tolerance_forcing < 0.0) {
    return Fail("solver.qp_tolerance_forcing must be finite and >= 0, got " +
                    FormatDouble(qp_tolerance_forcing),
                error);
  }
  if (qp_shortcut_stall_repairs < 0) {
    return Fail("solver.qp_shortcut_stall_repairs must be >= 0, got " +
                    std::to_string(qp_shortcut_stall_repairs),
                error);
  }
  if (qp_shortcut_block_solves < 0) {
    return Fail("solver.qp_shortcut_block_solves must be >= 0, got " +
                    std::to_string(qp_shortcut_block_solves),
                error);
  }
  if (qp_shortcut_block_min_variables < 0) {
    return Fail("solver.qp_shortcut_block_min_variables must be >= 0, got " +
                    std::to_string(qp_shortcut_block_min_variables),
                error);
  }
  if (!std::isfinite(ipopt_bound_relax_factor) ||
      ipopt_bound_relax_factor < 0.0) {
    return Fail(
        "solver.ipopt_bound_relax_factor must be finite and >= 0, got " +
            FormatDouble(ipopt_bound_relax_factor),
        error);
  }
  if (hessian_regularization_decreases < 0) {
    return Fail("solver.hessian_regularization_decreases must be >= 0, got " +
                    std::to_string(hessian_regularization_decreases),
                error);
  }
  return true;
}

bool SolveNlp(Nlp* nlp, const NlpSolverOptions& options, const WarmStart& start,
              SolverSummary* summary) {
  if (summary == nullptr) return false;
  std::string error;
  if (!options.IsValid(&error)) {
    ReportInvalidInput(options.backend, "invalid solver options: " + error,
                       summary);
    return false;
  }
  if (nlp == nullptr) {
    ReportInvalidInput(options.backend, "SolveNlp: nlp is null", summary);
    return false;
  }
  // The backends report failed optimizations in the summary; an exception
  // can still escape from a user's NLP callbacks or from an allocation, and
  // SolveNlp promises never to throw.
  try {
    return RunBackend(nlp, options, start, summary);
  } catch (...) {
    *summary = SolverSummary();
    summary->backend = SolverBackendToString(options.backend);
    ReportSolveException(TerminationType::kEvaluationError,
                         "exception during the solve", summary);
    ReportUnevaluated({}, 0, summary);
  }
  return false;
}

}  // namespace walkopt
