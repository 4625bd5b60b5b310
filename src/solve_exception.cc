#include "solve_exception.h"

#include <exception>
#include <new>
#include <stdexcept>

namespace walkopt {

void ReportSolveException(TerminationType other, const std::string& prefix,
                          SolverSummary* summary) {
  const std::string memory =
      "out of memory: the problem's data, derivatives or KKT factorization "
      "need more memory than is available";
  try {
    throw;
  } catch (const std::bad_alloc&) {
    summary->termination_type = TerminationType::kNumericalFailure;
    summary->message = memory;
  } catch (const std::length_error& e) {
    summary->termination_type = TerminationType::kNumericalFailure;
    summary->message = memory + " (" + e.what() + ")";
  } catch (const std::exception& e) {
    summary->termination_type = other;
    summary->message = prefix + ": " + e.what();
  } catch (...) {
    summary->termination_type = other;
    summary->message = prefix + ": an unknown exception";
  }
}

}  // namespace walkopt
