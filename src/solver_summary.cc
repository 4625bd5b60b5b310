#include "walkopt/solver_summary.h"

#include <cstdio>
#include <string>

namespace walkopt {
namespace {

struct TerminationName {
  TerminationType type;
  const char* name;
  // The EXIT line, worded as IPOPT's where an equivalent exists, so users
  // who read IPOPT logs recognise it.
  const char* exit_line;
};

constexpr TerminationName kTerminationNames[] = {
    {TerminationType::kConverged, "converged", "Optimal Solution Found."},
    {TerminationType::kAcceptable, "acceptable", "Solved To Acceptable Level."},
    {TerminationType::kLocallyInfeasible, "locally_infeasible",
     "Converged to a point of local infeasibility. Problem may be "
     "infeasible."},
    {TerminationType::kIterationLimit, "iteration_limit",
     "Maximum Number of Iterations Exceeded."},
    {TerminationType::kTimeLimit, "time_limit", "Maximum Time Exceeded."},
    {TerminationType::kEvaluationError, "evaluation_error",
     "Invalid number in NLP function or derivative detected."},
    {TerminationType::kNumericalFailure, "numerical_failure",
     "Numerical failure in the linear algebra or the line search."},
    {TerminationType::kInvalidInput, "invalid_input",
     "Invalid problem definition or options."},
    {TerminationType::kDiverging, "diverging",
     "Iterates diverging; problem might be unbounded."},
};

const TerminationName* Find(TerminationType type) {
  for (const TerminationName& entry : kTerminationNames) {
    if (entry.type == type) return &entry;
  }
  return nullptr;
}

// printf into a std::string; every line of the reports goes through here so
// the number formats stay in one place.
template <class... Args>
std::string Format(const char* format, Args... args) {
  const int size = std::snprintf(nullptr, 0, format, args...);
  if (size <= 0) return std::string();
  std::string out(static_cast<size_t>(size) + 1, '\0');
  std::snprintf(&out[0], out.size(), format, args...);
  out.resize(static_cast<size_t>(size));
  return out;
}

// A count the backend could not report is stored as a negative number.
std::string CountOrNa(int count) {
  return count < 0 ? std::string("n/a") : std::to_string(count);
}

}  // namespace

const char* TerminationTypeToString(TerminationType type) {
  const TerminationName* entry = Find(type);
  return entry != nullptr ? entry->name : "unknown";
}

bool StringToTerminationType(const std::string& name, TerminationType* type) {
  for (const TerminationName& entry : kTerminationNames) {
    if (name == entry.name) {
      *type = entry.type;
      return true;
    }
  }
  return false;
}

bool IsSuccess(TerminationType type) {
  return type == TerminationType::kConverged ||
         type == TerminationType::kAcceptable;
}

std::string SolverSummary::BriefReport() const {
  const std::string name = backend.empty() ? "solver" : backend;
  if (termination_type == TerminationType::kInvalidInput) {
    // Refused before any evaluation: there is no objective or violation.
    return Format("walkopt %s: invalid_input: %s", name.c_str(),
                  message.c_str());
  }
  const std::string factorizations =
      num_factorizations < 0
          ? std::string("factorizations n/a")
          : std::to_string(num_factorizations) + " factorizations";
  return Format(
      "walkopt %s: %s, objective %.10e, max violation %.2e, %d iterations, "
      "%s, %.3f s",
      name.c_str(), TerminationTypeToString(termination_type), objective,
      max_constraint_violation, num_iterations, factorizations.c_str(),
      total_seconds);
}

std::string SolverSummary::FullReport() const {
  const std::string name = backend.empty() ? "unknown" : backend;
  std::string out;
  out += Format("walkopt solver summary (backend: %s)\n\n", name.c_str());
  out += Format("Number of Iterations....: %d\n\n", num_iterations);
  out +=
      "                                   (scaled)                 "
      "(unscaled)\n";
  out += Format(
      "Objective...............:                         "
      "%24.16e\n",
      objective);
  out += Format("Dual infeasibility......: %24.16e  %24.16e\n", stationarity,
                unscaled_stationarity);
  out += Format(
      "Constraint violation....:                         "
      "%24.16e\n",
      max_constraint_violation);
  out += Format("Complementarity.........: %24.16e  %24.16e\n\n",
                complementarity, unscaled_complementarity);

  out += Format("Number of objective function evaluations             = %s\n",
                CountOrNa(num_objective_evaluations).c_str());
  out += Format("Number of objective gradient evaluations             = %s\n",
                CountOrNa(num_gradient_evaluations).c_str());
  out += Format("Number of constraint evaluations                     = %s\n",
                CountOrNa(num_constraint_evaluations).c_str());
  out += Format("Number of constraint Jacobian evaluations            = %s\n",
                CountOrNa(num_jacobian_evaluations).c_str());
  out += Format("Number of Lagrangian Hessian evaluations             = %s\n",
                CountOrNa(num_hessian_evaluations).c_str());
  out += Format("Number of KKT factorizations                         = %s\n\n",
                CountOrNa(num_factorizations).c_str());

  out += Format("Time in function and derivative evaluations (s)      = %.3f\n",
                evaluation_seconds);
  out += Format("Time in KKT factorizations and solves (s)            = %.3f\n",
                linear_solver_seconds);
  out += Format("Time elsewhere in the solver (s)                     = %.3f\n",
                other_seconds);
  out +=
      Format("Total time (s)                                       = %.3f\n\n",
             total_seconds);

  const TerminationName* entry = Find(termination_type);
  out += Format("EXIT: %s (%s)\n",
                entry != nullptr ? entry->exit_line : "Unknown status.",
                TerminationTypeToString(termination_type));
  if (!message.empty()) out += message + "\n";
  return out;
}

}  // namespace walkopt
