#include "nlp_structure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "number_format.h"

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
               std::to_string(i) + ": [" + FormatDouble(lower[i]) + ", " +
               FormatDouble(upper[i]) + "]";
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
  *error = std::string("warm start: ") + what + " has " +
           Counted(static_cast<long>(size), "value") + ", the NLP " +
           Counted(expected, of);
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

bool PushOffBounds(const std::vector<double>& x_lower,
                   const std::vector<double>& x_upper, std::vector<double>* x) {
  constexpr double kPush = 1e-2;
  bool moved = false;
  for (size_t j = 0; j < x->size(); ++j) {
    const double lo = x_lower[j], hi = x_upper[j];
    if (!(lo < hi)) continue;
    const double width = hi - lo;  // may be +inf
    double& v = (*x)[j];
    if (std::isfinite(lo) && v <= lo) {
      v = lo + std::min(kPush * std::max(1.0, std::abs(lo)), kPush * width);
      moved = true;
    } else if (std::isfinite(hi) && v >= hi) {
      v = hi - std::min(kPush * std::max(1.0, std::abs(hi)), kPush * width);
      moved = true;
    }
  }
  return moved;
}

bool ReadStart(const Nlp& nlp, const std::vector<double>& x_lower,
               const std::vector<double>& x_upper, int m,
               const WarmStart& start, std::vector<double>* x,
               std::string* error) {
  const int n = static_cast<int>(x_lower.size());
  if (!CheckSize(start.x.size(), n, "x", "variable", error) ||
      !CheckSize(start.constraint_multipliers.size(), m,
                 "constraint_multipliers", "constraint", error) ||
      !CheckSize(start.bound_multipliers.size(), n, "bound_multipliers",
                 "variable", error)) {
    return false;
  }
  *x = start.x;
  if (x->empty()) {
    x->resize(n);
    nlp.GetStartingPoint(x->data());
  }
  const int bad_x = FirstNonFinite(*x);
  if (bad_x >= 0) {
    *error =
        "starting point component " + std::to_string(bad_x) + " is not finite";
    return false;
  }
  const int bad_y = FirstNonFinite(start.constraint_multipliers);
  const int bad_z = FirstNonFinite(start.bound_multipliers);
  if (bad_y >= 0 || bad_z >= 0) {
    *error = "warm-start " + std::string(bad_y >= 0 ? "constraint" : "bound") +
             " multiplier " + std::to_string(bad_y >= 0 ? bad_y : bad_z) +
             " is not finite";
    return false;
  }
  for (int j = 0; j < n; ++j) {
    (*x)[j] = std::min(std::max((*x)[j], x_lower[j]), x_upper[j]);
  }
  return true;
}

void ReportUnevaluated(const std::vector<double>& x, int m,
                       SolverSummary* summary) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  summary->x = x;
  summary->constraint_multipliers.assign(m, 0.0);
  summary->bound_multipliers.assign(x.size(), 0.0);
  summary->objective = nan;
  summary->max_constraint_violation = std::numeric_limits<double>::infinity();
  summary->stationarity = summary->unscaled_stationarity = nan;
  summary->complementarity = summary->unscaled_complementarity = nan;
}

}  // namespace walkopt
