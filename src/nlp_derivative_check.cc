#include "walkopt/nlp_derivative_check.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

#include "nlp_derivative_check_rows.h"

namespace walkopt {
namespace {

using Columns = std::vector<std::vector<double>>;

// Keeps each family's worst error, merged into an existing report.
void Record(const std::string& family, double error, int point,
            const std::string& entry,
            std::vector<GradientFamilyError>* families) {
  for (GradientFamilyError& f : *families) {
    if (f.family != family) continue;
    if (error > f.max_relative_error) {
      f.max_relative_error = error;
      f.worst_point = point;
      f.worst_entry = entry;
    }
    return;
  }
  families->push_back({family, error, point, entry});
}

// A vector function of x: false when it cannot be evaluated.
using VectorFunction =
    std::function<bool(const std::vector<double>& x, std::vector<double>*)>;

// Column j of the Jacobian of `function` at x, by Richardson's
// extrapolation of central differences at steps h and h / 2:
// (4 D(h / 2) - D(h)) / 3 cancels the h^2 term, which sharp smoothings make
// large (a plain central difference at the default step is off by 1e-5 on
// the walking step's friction rows).
bool DifferenceColumn(const VectorFunction& function, std::vector<double> x,
                      int j, double h, std::vector<double>* column) {
  const double xj = x[j];
  std::vector<double> plus, minus;
  auto central = [&](double step, std::vector<double>* d) {
    x[j] = xj + step;
    if (!function(x, &plus)) return false;
    x[j] = xj - step;
    if (!function(x, &minus)) return false;
    d->resize(plus.size());
    for (size_t i = 0; i < plus.size(); ++i) {
      (*d)[i] = (plus[i] - minus[i]) / (2 * step);
    }
    return true;
  };
  std::vector<double> half;
  if (!central(h, column) || !central(h / 2, &half)) return false;
  for (size_t i = 0; i < half.size(); ++i) {
    (*column)[i] = (4 * half[i] - (*column)[i]) / 3;
  }
  return true;
}

// The columns of the difference Jacobian of `function` at x.
bool DifferenceJacobian(const VectorFunction& function,
                        const std::vector<double>& x, double step,
                        Columns* columns) {
  columns->resize(x.size());
  for (size_t j = 0; j < x.size(); ++j) {
    const double h = step * std::max(1.0, std::abs(x[j]));
    if (!DifferenceColumn(function, x, j, h, &(*columns)[j])) return false;
  }
  return true;
}

// Triplets summed into a dense rows x n matrix, from row `first_row` on.
void AddTriplets(const std::vector<int>& rows, const std::vector<int>& cols,
                 const std::vector<double>& values, int first_row,
                 Columns* dense) {
  for (size_t k = 0; k < values.size(); ++k) {
    (*dense)[first_row + rows[k]][cols[k]] += values[k];
  }
}

// The worst error of exact[i][.] against reference[.][i], relative to the
// reference row's largest finite entry (at least 1), and its column. A
// non-finite entry on either side is an infinite error: never a pass.
std::pair<double, int> RowError(const Columns& exact, const Columns& reference,
                                int i) {
  double scale = 1.0, worst = 0.0;
  int worst_column = 0;
  for (size_t j = 0; j < reference.size(); ++j) {
    if (std::isfinite(reference[j][i])) {
      scale = std::max(scale, std::abs(reference[j][i]));
    }
  }
  for (size_t j = 0; j < reference.size(); ++j) {
    const bool finite =
        std::isfinite(exact[i][j]) && std::isfinite(reference[j][i]);
    const double error = finite
                             ? std::abs(exact[i][j] - reference[j][i]) / scale
                             : std::numeric_limits<double>::infinity();
    if (error > worst) {
      worst = error;
      worst_column = static_cast<int>(j);
    }
  }
  return {worst, worst_column};
}

class PointCheck {
 public:
  PointCheck(Nlp* nlp, const std::vector<double>& x, double step, int point,
             const std::function<std::string(int)>& row_family)
      : nlp_(*nlp),
        x_(x),
        step_(step),
        point_(point),
        row_family_(row_family),
        n_(nlp->num_variables()),
        m_(nlp->num_constraints()) {}

  // The constraint Jacobian and, as row m, the objective gradient.
  bool FirstDerivatives() {
    Columns exact(m_ + 1, std::vector<double>(n_, 0.0));
    std::vector<int> rows, cols;
    std::vector<double> values(nlp_.num_jacobian_nonzeros());
    JacobianStructure(&rows, &cols);
    if (!nlp_.EvalJacobian(x_.data(), values.data()) ||
        !nlp_.EvalGradient(x_.data(), exact[m_].data())) {
      return false;
    }
    AddTriplets(rows, cols, values, 0, &exact);
    Columns reference;
    const VectorFunction function = [this](const std::vector<double>& at,
                                           std::vector<double>* out) {
      out->resize(m_ + 1);
      return nlp_.EvalConstraints(at.data(), out->data()) &&
             nlp_.EvalObjective(at.data(), &(*out)[m_]);
    };
    if (!DifferenceJacobian(function, x_, step_, &reference)) return false;
    for (int i = 0; i <= m_; ++i) {
      const auto [worst, column] = RowError(exact, reference, i);
      const bool objective = i == m_;
      Record(objective ? "objective" : row_family_(i), worst,
             (objective ? std::string("f") : "row " + std::to_string(i)) +
                 ", " + nlp_.variable_name(column));
    }
    return true;
  }

  // The residual Jacobian of a least-squares objective, and the objective
  // against 1/2 |r|^2 (the Gauss-Newton Hessian relies on both).
  bool Residuals() {
    const int r = nlp_.num_residuals();
    Columns exact(r, std::vector<double>(n_, 0.0));
    const int nnz = nlp_.num_residual_jacobian_nonzeros();
    std::vector<int> rows(nnz), cols(nnz);
    std::vector<double> values(nnz);
    nlp_.GetResidualJacobianStructure(rows.data(), cols.data());
    if (!nlp_.EvalResidualJacobian(x_.data(), values.data())) return false;
    AddTriplets(rows, cols, values, 0, &exact);
    Columns reference;
    const VectorFunction function = [this, r](const std::vector<double>& at,
                                              std::vector<double>* out) {
      out->resize(r);
      return nlp_.EvalResiduals(at.data(), out->data());
    };
    if (!DifferenceJacobian(function, x_, step_, &reference)) return false;
    for (int i = 0; i < r; ++i) {
      const auto [worst, column] = RowError(exact, reference, i);
      Record(
          "residuals", worst,
          "residual " + std::to_string(i) + ", " + nlp_.variable_name(column));
    }
    std::vector<double> residuals(r);
    double f = 0.0, half_square = 0.0;
    if (!nlp_.EvalResiduals(x_.data(), residuals.data()) ||
        !nlp_.EvalObjective(x_.data(), &f)) {
      return false;
    }
    for (double value : residuals) half_square += 0.5 * value * value;
    // Relative to the larger side, not to 1: near a solution both are tiny.
    const double scale = std::max(std::abs(f), half_square);
    const double error = scale > 0.0 ? std::abs(f - half_square) / scale : 0.0;
    Record(
        "residual_objective",
        std::isfinite(error) ? error : std::numeric_limits<double>::infinity(),
        "f against 1/2 |r|^2");
    return true;
  }

  // The Hessian of f + y'c against the differences of its gradient.
  bool Hessian(const std::vector<double>& y) {
    const int nnz = nlp_.num_hessian_nonzeros();
    std::vector<int> rows(nnz), cols(nnz);
    std::vector<double> values(nnz);
    nlp_.GetHessianStructure(rows.data(), cols.data());
    if (!nlp_.EvalHessian(x_.data(), 1.0, y.data(), values.data())) {
      return false;
    }
    Columns exact(n_, std::vector<double>(n_, 0.0));
    for (int k = 0; k < nnz; ++k) {
      exact[rows[k]][cols[k]] += values[k];
      if (rows[k] != cols[k]) exact[cols[k]][rows[k]] += values[k];
    }
    std::vector<int> jacobian_rows, jacobian_cols;
    JacobianStructure(&jacobian_rows, &jacobian_cols);
    std::vector<double> jacobian(jacobian_rows.size());
    const VectorFunction gradient = [&](const std::vector<double>& at,
                                        std::vector<double>* out) {
      out->resize(n_);
      if (!nlp_.EvalGradient(at.data(), out->data()) ||
          !nlp_.EvalJacobian(at.data(), jacobian.data())) {
        return false;
      }
      for (size_t k = 0; k < jacobian.size(); ++k) {
        (*out)[jacobian_cols[k]] += y[jacobian_rows[k]] * jacobian[k];
      }
      return true;
    };
    Columns reference;
    if (!DifferenceJacobian(gradient, x_, step_, &reference)) return false;
    for (int i = 0; i < n_; ++i) {
      const auto [worst, column] = RowError(exact, reference, i);
      Record("lagrangian_hessian", worst,
             "entry (" + nlp_.variable_name(i) + ", " +
                 nlp_.variable_name(column) + ")");
    }
    return true;
  }

  std::vector<GradientFamilyError> Take() { return std::move(families_); }

 private:
  void JacobianStructure(std::vector<int>* rows, std::vector<int>* cols) {
    rows->resize(nlp_.num_jacobian_nonzeros());
    cols->resize(rows->size());
    nlp_.GetJacobianStructure(rows->data(), cols->data());
  }
  void Record(const std::string& family, double error,
              const std::string& entry) {
    walkopt::Record(family, error, point_, entry, &families_);
  }

  Nlp& nlp_;
  const std::vector<double>& x_;
  const double step_;
  const int point_;
  const std::function<std::string(int)>& row_family_;
  const int n_, m_;
  std::vector<GradientFamilyError> families_;
};

}  // namespace

bool DerivativeCheckOptions::IsValid(std::string* error) const {
  if (relative_step > 0.0 && relative_step <= 0.1) return true;
  if (error != nullptr) *error = "relative_step must lie in (0, 0.1]";
  return false;
}

namespace internal {

bool CheckNlpDerivatives(Nlp* nlp, const double* x, const double* multipliers,
                         const DerivativeCheckOptions& options,
                         const std::function<std::string(int)>& row_family,
                         GradientCheckReport* report) {
  if (report == nullptr) return false;
  if (nlp == nullptr || x == nullptr) {
    report->message = "no NLP or no point to check";
    return false;
  }
  if (!options.IsValid(&report->message)) return false;
  const std::vector<double> at(x, x + nlp->num_variables());
  std::vector<double> y(nlp->num_constraints(), 1.0);
  if (multipliers != nullptr) y.assign(multipliers, multipliers + y.size());
  for (const auto& [name, values] :
       {std::pair{"x", &at}, {"multipliers", &y}}) {
    for (size_t k = 0; k < values->size(); ++k) {
      if (std::isfinite((*values)[k])) continue;
      report->message = std::string(name) + "[" + std::to_string(k) +
                        "] is not finite: the check needs a finite point";
      return false;
    }
  }
  if (at.empty()) {  // no derivative to check
    ++report->num_points;
    report->message.clear();
    return true;
  }
  PointCheck check(nlp, at, options.relative_step, report->num_points,
                   row_family);
  if (!check.FirstDerivatives() ||
      (nlp->has_residuals() && !check.Residuals()) ||
      (nlp->has_hessian() && !check.Hessian(y))) {
    report->message = "the NLP cannot be evaluated at or near point " +
                      std::to_string(report->num_points);
    return false;
  }
  for (const GradientFamilyError& f : check.Take()) {
    Record(f.family, f.max_relative_error, f.worst_point, f.worst_entry,
           &report->families);
  }
  ++report->num_points;
  report->message.clear();
  return true;
}

}  // namespace internal

bool CheckNlpDerivatives(Nlp* nlp, const double* x, const double* multipliers,
                         const DerivativeCheckOptions& options,
                         GradientCheckReport* report) {
  const auto family = [nlp](int i) { return nlp->constraint_family(i); };
  return internal::CheckNlpDerivatives(nlp, x, multipliers, options, family,
                                       report);
}

}  // namespace walkopt
