#include "walkopt/walking_step_gradients.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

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

// Central differences of c (rows 0..m-1) and f (row m) at x.
bool DifferenceJacobian(Nlp* nlp, std::vector<double> x, double step,
                        std::vector<std::vector<double>>* columns) {
  const int n = nlp->num_variables(), m = nlp->num_constraints();
  std::vector<double> plus(m + 1), minus(m + 1);
  columns->assign(n, std::vector<double>(m + 1));
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    const double h = step * std::max(1.0, std::abs(xj));
    x[j] = xj + h;
    if (!nlp->EvalConstraints(x.data(), plus.data()) ||
        !nlp->EvalObjective(x.data(), &plus[m])) {
      return false;
    }
    x[j] = xj - h;
    if (!nlp->EvalConstraints(x.data(), minus.data()) ||
        !nlp->EvalObjective(x.data(), &minus[m])) {
      return false;
    }
    x[j] = xj;
    for (int i = 0; i <= m; ++i) {
      (*columns)[j][i] = (plus[i] - minus[i]) / (2.0 * h);
    }
  }
  return true;
}

bool CheckPoint(WalkingStepProblem* problem, const std::vector<double>& x,
                double step, int point, FamilyErrors* errors) {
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
  if (!DifferenceJacobian(&nlp, x, step, &reference)) return false;
  for (int i = 0; i <= m; ++i) {
    double scale = 1.0, worst = 0.0;
    int worst_column = 0;
    for (int j = 0; j < n; ++j)
      scale = std::max(scale, std::abs(reference[j][i]));
    for (int j = 0; j < n; ++j) {
      const double error = std::abs(exact[i][j] - reference[j][i]) / scale;
      if (error > worst) {
        worst = error;
        worst_column = j;
      }
    }
    const std::string family = i < m ? problem->row_family(i) : "objective";
    errors->Record(family, worst, point,
                   (i < m ? "row " + std::to_string(i) : std::string("f")) +
                       ", " + nlp.variable_name(worst_column));
  }
  return true;
}

}  // namespace

bool CheckWalkingStepGradients(const WalkingStepOptions& options,
                               const GradientCheckOptions& check,
                               GradientCheckReport* report) {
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
    for (int point = 0; point <= check.num_random_points; ++point) {
      const std::vector<double> x =
          point == 0 ? guess : Perturbed(problem, guess, &rng);
      if (!CheckPoint(&problem, x, check.relative_step, point, &errors)) {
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
