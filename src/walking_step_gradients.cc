#include "walkopt/walking_step_gradients.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <utility>

#include "walkopt/walking_step_problem.h"

namespace walkopt {
namespace {

// A random point near the initial guess (see the header).
std::vector<double> Perturbed(const WalkingStepProblem& problem,
                              std::vector<double> x, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int j = 0; j < problem.num_joints(); ++j) {
    for (int k = 0; k < problem.options().task.num_control_points; ++k) {
      x[problem.control_point_index(j, k)] += 0.05 * unit(*rng);
    }
  }
  for (int h = 1; h < problem.num_nodes(); ++h) {
    x[problem.lambda_x_index(h)] = 0.3 * unit(*rng);
    x[problem.lambda_y_index(h)] = 0.5 + 0.5 * unit(*rng);
  }
  x[problem.sl_index()] *= 1.0 + 0.1 * unit(*rng);
  return x;
}

class FamilyErrors {
 public:
  void Record(const std::string& family, double error, int point,
              const std::string& entry) {
    for (GradientFamilyError& f : families_) {
      if (f.family != family) continue;
      if (error > f.max_relative_error) {
        f.max_relative_error = error;
        f.worst_point = point;
        f.worst_entry = entry;
      }
      return;
    }
    families_.push_back({family, error, point, entry});
  }
  std::vector<GradientFamilyError> Take() { return std::move(families_); }

 private:
  std::vector<GradientFamilyError> families_;
};

// A vector function of x: false when it cannot be evaluated.
using VectorFunction =
    std::function<bool(const std::vector<double>& x, std::vector<double>*)>;

// Column j of the Jacobian of `function` at x, by Richardson's
// extrapolation of central differences at steps h and h / 2:
// (4 D(h / 2) - D(h)) / 3 cancels the h^2 term, which the sharp smoothing of
// the contact terms makes large (a plain central difference at the default
// step is off by 1e-5 on the friction rows).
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
                        std::vector<std::vector<double>>* columns) {
  columns->resize(x.size());
  for (size_t j = 0; j < x.size(); ++j) {
    const double h = step * std::max(1.0, std::abs(x[j]));
    if (!DifferenceColumn(function, x, j, h, &(*columns)[j])) return false;
  }
  return true;
}

// (c, f): the constraints, then the objective as row m.
bool ConstraintsAndObjective(Nlp* nlp, const std::vector<double>& x,
                             std::vector<double>* values) {
  const int m = nlp->num_constraints();
  values->resize(m + 1);
  return nlp->EvalConstraints(x.data(), values->data()) &&
         nlp->EvalObjective(x.data(), &(*values)[m]);
}

// The gradient of the Lagrangian f + y'c.
bool LagrangianGradient(Nlp* nlp, const std::vector<double>& y,
                        const std::vector<double>& x,
                        std::vector<double>* gradient) {
  const int nnz = nlp->num_jacobian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  nlp->GetJacobianStructure(rows.data(), cols.data());
  gradient->resize(x.size());
  if (!nlp->EvalGradient(x.data(), gradient->data()) ||
      !nlp->EvalJacobian(x.data(), values.data())) {
    return false;
  }
  for (int k = 0; k < nnz; ++k) (*gradient)[cols[k]] += y[rows[k]] * values[k];
  return true;
}

// The worst error of exact[i][.] against reference[.][i], relative to the
// reference row's largest entry (at least 1), and its column.
std::pair<double, int> RowError(
    const std::vector<std::vector<double>>& exact,
    const std::vector<std::vector<double>>& reference, int i) {
  double scale = 1.0, worst = 0.0;
  int worst_column = 0;
  for (size_t j = 0; j < reference.size(); ++j) {
    scale = std::max(scale, std::abs(reference[j][i]));
  }
  for (size_t j = 0; j < reference.size(); ++j) {
    const double error = std::abs(exact[i][j] - reference[j][i]) / scale;
    if (error > worst) {
      worst = error;
      worst_column = j;
    }
  }
  return {worst, worst_column};
}

// The constraint Jacobian and the objective gradient, row by row.
bool CheckFirstDerivatives(WalkingStepProblem* problem,
                           const std::vector<double>& x, double step, int point,
                           FamilyErrors* errors) {
  Nlp& nlp = problem->nlp();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  // The exact Jacobian, dense, with the gradient of f as row m.
  std::vector<std::vector<double>> exact(m + 1, std::vector<double>(n, 0.0));
  const int nnz = nlp.num_jacobian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz), gradient(n);
  nlp.GetJacobianStructure(rows.data(), cols.data());
  if (!nlp.EvalJacobian(x.data(), values.data()) ||
      !nlp.EvalGradient(x.data(), gradient.data())) {
    return false;
  }
  for (int k = 0; k < nnz; ++k) exact[rows[k]][cols[k]] += values[k];
  exact[m] = gradient;
  std::vector<std::vector<double>> reference;
  const VectorFunction function = [&](const std::vector<double>& at,
                                      std::vector<double>* out) {
    return ConstraintsAndObjective(&nlp, at, out);
  };
  if (!DifferenceJacobian(function, x, step, &reference)) return false;
  for (int i = 0; i <= m; ++i) {
    const auto [worst, column] = RowError(exact, reference, i);
    const std::string family = i < m ? problem->row_family(i) : "objective";
    errors->Record(family, worst, point,
                   (i < m ? "row " + std::to_string(i) : std::string("f")) +
                       ", " + nlp.variable_name(column));
  }
  return true;
}

// The Hessian of the Lagrangian f + y'c at the multipliers y, against the
// differences of its gradient, as one family.
bool CheckHessian(WalkingStepProblem* problem, const std::vector<double>& x,
                  const std::vector<double>& y, double step, int point,
                  FamilyErrors* errors) {
  Nlp& nlp = problem->nlp();
  const int n = nlp.num_variables(), nnz = nlp.num_hessian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  nlp.GetHessianStructure(rows.data(), cols.data());
  if (!nlp.EvalHessian(x.data(), 1.0, y.data(), values.data())) return false;
  std::vector<std::vector<double>> exact(n, std::vector<double>(n, 0.0));
  for (int k = 0; k < nnz; ++k) {
    exact[rows[k]][cols[k]] += values[k];
    if (rows[k] != cols[k]) exact[cols[k]][rows[k]] += values[k];
  }
  std::vector<std::vector<double>> reference;
  const VectorFunction gradient = [&](const std::vector<double>& at,
                                      std::vector<double>* out) {
    return LagrangianGradient(&nlp, y, at, out);
  };
  if (!DifferenceJacobian(gradient, x, step, &reference)) return false;
  for (int i = 0; i < n; ++i) {
    const auto [worst, column] = RowError(exact, reference, i);
    errors->Record("lagrangian_hessian", worst, point,
                   "entry (" + nlp.variable_name(i) + ", " +
                       nlp.variable_name(column) + ")");
  }
  return true;
}

}  // namespace

bool CheckWalkingStepGradients(const WalkingStepOptions& options,
                               const GradientCheckOptions& check,
                               GradientCheckReport* report) {
  if (report == nullptr) return false;
  *report = GradientCheckReport();
  if (check.num_random_points < 0 || !(check.relative_step > 0.0)) {
    report->message = "num_random_points must be >= 0 and relative_step > 0";
    return false;
  }
  try {
    WalkingStepProblem problem(options, options.contact.contact_sharpness,
                               options.contact.sliding_sharpness);
    const std::vector<double> guess = problem.InitialGuess();
    std::mt19937 rng(check.seed);
    FamilyErrors errors;
    // The multipliers draw from their own sequence, so that the points do
    // not depend on the number of constraints.
    std::mt19937 multiplier_rng(check.seed + 1);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<double> y(problem.nlp().num_constraints());
    for (int point = 0; point <= check.num_random_points; ++point) {
      const std::vector<double> x =
          point == 0 ? guess : Perturbed(problem, guess, &rng);
      for (double& yi : y) yi = unit(multiplier_rng);
      if (!CheckFirstDerivatives(&problem, x, check.relative_step, point,
                                 &errors) ||
          !CheckHessian(&problem, x, y, check.relative_step, point, &errors)) {
        report->message =
            "the problem cannot be evaluated at point " + std::to_string(point);
        return false;
      }
      ++report->num_points;
    }
    report->families = errors.Take();
  } catch (const std::invalid_argument& e) {
    report->message = e.what();
    return false;
  }
  return true;
}

}  // namespace walkopt
