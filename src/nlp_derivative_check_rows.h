// CheckNlpDerivatives with the rows' family names given by the caller, for
// problems that name their rows more finely than the NLP's blocks do (the
// walking step's node blocks hold rows of several families).
#ifndef WALKOPT_SRC_NLP_DERIVATIVE_CHECK_ROWS_H_
#define WALKOPT_SRC_NLP_DERIVATIVE_CHECK_ROWS_H_

#include <functional>
#include <string>

#include "walkopt/nlp_derivative_check.h"

namespace walkopt {
namespace internal {

bool CheckNlpDerivatives(Nlp* nlp, const double* x, const double* multipliers,
                         const DerivativeCheckOptions& options,
                         const std::function<std::string(int)>& row_family,
                         GradientCheckReport* report);

}  // namespace internal
}  // namespace walkopt

#endif  // WALKOPT_SRC_NLP_DERIVATIVE_CHECK_ROWS_H_
