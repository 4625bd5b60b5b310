#include "nlp_structure.h"

#include <cmath>
#include <limits>
#include <string>

namespace walkopt {
namespace {

bool CheckBounds(const std::vector<double>& lower,
                 const std::vector<double>& upper, const char* what,
                 std::string* error) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i] ||
        lower[i] == kInf || upper[i] == -kInf) {
      *error = std::string("inconsistent ") + what + " bounds at index " +
               std::to_string(i) + ": [" + std::to_string(lower[i]) + ", " +
               std::to_string(upper[i]) + "]";
      return false;
    }
  }
  return true;
}

bool CheckPattern(const std::vector<int>& rows, const std::vector<int>& cols,
                  int num_rows, int num_cols, bool lower, const char* what,
                  std::string* error) {
  for (size_t k = 0; k < rows.size(); ++k) {
    if (rows[k] < 0 || rows[k] >= num_rows || cols[k] < 0 ||
        cols[k] >= num_cols || (lower && rows[k] < cols[k])) {
      *error = std::string(what) + " structure entry " + std::to_string(k) +
               " (" + std::to_string(rows[k]) + ", " + std::to_string(cols[k]) +
               ") is out of range" + (lower ? " or above the diagonal" : "");
      return false;
    }
  }
  return true;
}

// The index of the first entry of v that is not finite, or -1.
int FirstNonFinite(const std::vector<double>& v) {
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return static_cast<int>(i);
  }
  return -1;
}

bool CheckSize(size_t size, int expected, const char* what, const char* of,
               std::string* error) {
  if (size == 0 || size == static_cast<size_t>(expected)) return true;
  *error = std::string("warm start has ") + std::to_string(size) + " " + what +
           ", the NLP " + std::to_string(expected) + " " + of;
  return false;
}

}  // namespace

bool ReadNlpStructure(const Nlp& nlp, NlpStructure* s, std::string* error) {
  const int n = nlp.num_variables();
  const int m = nlp.num_constraints();
  const int nnz_j = nlp.num_jacobian_nonzeros();
  const int nnz_h = nlp.has_hessian() ? nlp.num_hessian_nonzeros() : 0;
  if (n <= 0 || m < 0 || nnz_j < 0 || nnz_h < 0) {
    *error = "the NLP has " + std::to_string(n) + " variables, " +
             std::to_string(m) + " constraints, " + std::to_string(nnz_j) +
             " Jacobian and " + std::to_string(nnz_h) +
             " Hessian nonzeros: need n > 0 and no negative counts";
    return false;
  }
  s->n = n;
  s->m = m;
  s->x_lower.resize(n);
  s->x_upper.resize(n);
  s->c_lower.resize(m);
  s->c_upper.resize(m);
  nlp.GetBounds(s->x_lower.data(), s->x_upper.data(), s->c_lower.data(),
                s->c_upper.data());
  s->jacobian_rows.resize(nnz_j);
  s->jacobian_cols.resize(nnz_j);
  if (nnz_j > 0) {
    nlp.GetJacobianStructure(s->jacobian_rows.data(), s->jacobian_cols.data());
  }
  s->hessian_rows.resize(nnz_h);
  s->hessian_cols.resize(nnz_h);
  if (nnz_h > 0) {
    nlp.GetHessianStructure(s->hessian_rows.data(), s->hessian_cols.data());
  }
  return CheckBounds(s->x_lower, s->x_upper, "variable", error) &&
         CheckBounds(s->c_lower, s->c_upper, "constraint", error) &&
         CheckPattern(s->jacobian_rows, s->jacobian_cols, m, n, false,
                      "Jacobian", error) &&
         CheckPattern(s->hessian_rows, s->hessian_cols, n, n, true, "Hessian",
                      error);
}

bool CheckStart(const Nlp& nlp, const WarmStart& start, std::string* error) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  if (!CheckSize(start.x.size(), n, "x entries", "variables", error) ||
      !CheckSize(start.constraint_multipliers.size(), m,
                 "constraint multipliers", "constraints", error) ||
      !CheckSize(start.bound_multipliers.size(), n, "bound multipliers",
                 "variables", error)) {
    return false;
  }
  std::vector<double> x = start.x;
  if (x.empty()) {
    x.resize(n);
    nlp.GetStartingPoint(x.data());
  }
  const int bad_x = FirstNonFinite(x);
  if (bad_x >= 0) {
    *error =
        "starting point component " + std::to_string(bad_x) + " is not finite";
    return false;
  }
  if (FirstNonFinite(start.constraint_multipliers) >= 0 ||
      FirstNonFinite(start.bound_multipliers) >= 0) {
    *error = "warm-start multipliers are not all finite";
    return false;
  }
  return true;
}

}  // namespace walkopt
