#include "sqp_convergence.h"

#include <algorithm>
#include <cmath>

namespace walkopt {
namespace {

constexpr double kScaleMax = 100.0;  // IPOPT's s_max

double Distance(double value, double lower, double upper) {
  if (value < lower) return lower - value;
  if (value > upper) return value - upper;
  return 0.0;
}

// |multiplier| times the slack of the bound it belongs to (its sign says
// which); a violated bound has no slack, so it adds nothing here.
double Complementarity(double multiplier, double value, double lower,
                       double upper) {
  if (multiplier > 0.0 && std::isfinite(lower)) {
    return multiplier * std::max(value - lower, 0.0);
  }
  if (multiplier < 0.0 && std::isfinite(upper)) {
    return -multiplier * std::max(upper - value, 0.0);
  }
  return 0.0;
}

}  // namespace

double L1Violation(const std::vector<double>& c,
                   const std::vector<double>& c_lower,
                   const std::vector<double>& c_upper) {
  double sum = 0.0;
  for (size_t i = 0; i < c.size(); ++i) {
    sum += Distance(c[i], c_lower[i], c_upper[i]);
  }
  return sum;
}

KktErrors ComputeKktErrors(const SqpProblem& problem, const SqpPoint& point,
                           const std::vector<double>& y,
                           const std::vector<double>& z) {
  const int n = problem.n(), m = problem.m();
  KktErrors e;
  const double sf = problem.objective_scale();
  const std::vector<double>& rs = problem.row_scale();
  for (int i = 0; i < m; ++i) {
    e.max_violation = std::max(
        e.max_violation,
        Distance(point.c[i], problem.c_lower()[i], problem.c_upper()[i]) /
            rs[i]);
  }
  for (int j = 0; j < n; ++j) {
    e.max_violation = std::max(
        e.max_violation,
        Distance(point.x[j], problem.x_lower()[j], problem.x_upper()[j]));
  }
  std::vector<double> grad(n);
  problem.JacobianTransposeTimes(point.jacobian.data(), y.data(), grad.data());
  double norm_grad = 0.0, sum_y = 0.0, sum_z = 0.0;
  for (int j = 0; j < n; ++j) {
    grad[j] += point.g[j] - z[j];
    norm_grad = std::max(norm_grad, std::abs(grad[j]));
    sum_z += std::abs(z[j]);
  }
  for (int i = 0; i < m; ++i) sum_y += std::abs(y[i]);
  const double s_d =
      std::max(kScaleMax, (sum_y + sum_z) / std::max(1, n + m)) / kScaleMax;
  const double s_c = std::max(kScaleMax, sum_z / n) / kScaleMax;
  double comp = 0.0;
  for (int j = 0; j < n; ++j) {
    comp =
        std::max(comp, Complementarity(z[j], point.x[j], problem.x_lower()[j],
                                       problem.x_upper()[j]));
  }
  for (int i = 0; i < m; ++i) {
    // Rows: y < 0 belongs to the lower bound (L = f + y'c).
    comp =
        std::max(comp, Complementarity(-y[i], point.c[i], problem.c_lower()[i],
                                       problem.c_upper()[i]));
  }
  e.stationarity = norm_grad / s_d;
  e.complementarity = comp / s_c;
  e.unscaled_stationarity = norm_grad / sf;
  e.unscaled_complementarity = comp / sf;
  return e;
}

}  // namespace walkopt
