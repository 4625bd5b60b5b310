// Central finite differences for tests: the independent reference that Jet
// derivatives are compared with.
//
//   auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { ... };
//   Eigen::MatrixXd J = numdiff::CentralDifferenceJacobian(f, x);
//   double error = numdiff::RowRelativeError(J_ad, J, 1e-8);
//
// The step for coordinate j is h_j = step * max(1, |x_j|), then rounded so
// that x_j + h_j and x_j - h_j are exactly h_j away; step defaults to
// eps^(1/3), which balances truncation error O(h^2 f''') against rounding
// O(eps f / h): expect about 1e-10 relative accuracy for smooth, well-scaled
// functions. Pitfall: a function whose natural length scale is much smaller
// than max(1, |x_j|) (e.g. exp(-1e5 y^2)) needs a smaller step, or inputs
// scaled to O(1).
#ifndef WALKOPT_TESTS_FINITE_DIFFERENCE_H_
#define WALKOPT_TESTS_FINITE_DIFFERENCE_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace walkopt {
namespace numdiff {

inline double DefaultCentralStep() {
  return std::cbrt(std::numeric_limits<double>::epsilon());
}

// f maps an Eigen::VectorXd to an Eigen::VectorXd of fixed size m; the
// result is m x x.size().
template <class F>
Eigen::MatrixXd CentralDifferenceJacobian(F f, const Eigen::VectorXd& x,
                                          double step = DefaultCentralStep()) {
  Eigen::MatrixXd jacobian;
  if (x.size() == 0) return Eigen::MatrixXd(f(x).size(), 0);
  Eigen::VectorXd shifted = x;
  for (int j = 0; j < x.size(); ++j) {
    const double h_wanted = step * std::max(1.0, std::abs(x[j]));
    // Make the step exactly representable around x_j.
    const volatile double plus = x[j] + h_wanted;
    const double h = plus - x[j];
    shifted[j] = x[j] + h;
    const Eigen::VectorXd forward = f(shifted);
    shifted[j] = x[j] - h;
    const Eigen::VectorXd backward = f(shifted);
    shifted[j] = x[j];
    if (j == 0) jacobian.resize(forward.size(), x.size());
    jacobian.col(j) = (forward - backward) / (2.0 * h);
  }
  return jacobian;
}

// Richardson extrapolation of two central differences, (4 D(h/2) - D(h)) / 3:
// truncation error O(h^4), so a larger step (default eps^(1/5)) leaves
// rounding at about 1e-12 relative. Use it where a sharper reference is
// needed, e.g. differences of an exact gradient to check a Hessian.
template <class F>
Eigen::MatrixXd RichardsonDifferenceJacobian(
    F f, const Eigen::VectorXd& x,
    double step = std::pow(std::numeric_limits<double>::epsilon(), 0.2)) {
  const Eigen::MatrixXd coarse = CentralDifferenceJacobian(f, x, step);
  const Eigen::MatrixXd fine = CentralDifferenceJacobian(f, x, 0.5 * step);
  return (4.0 * fine - coarse) / 3.0;
}

// max_ij |a_ij - b_ij| / max(||b_i||_inf, absolute_floor): the error of a
// against the reference b, relative to the size of each row of b (rows of
// one function can differ by orders of magnitude in scale).
inline double RowRelativeError(const Eigen::MatrixXd& a,
                               const Eigen::MatrixXd& b,
                               double absolute_floor) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || !a.allFinite() ||
      !b.allFinite()) {
    return std::numeric_limits<double>::infinity();
  }
  double error = 0.0;
  for (int i = 0; i < b.rows(); ++i) {
    const double scale =
        std::max(b.row(i).cwiseAbs().maxCoeff(), absolute_floor);
    const double row_error = (a.row(i) - b.row(i)).cwiseAbs().maxCoeff();
    error = std::max(error, row_error / scale);
  }
  return error;
}

}  // namespace numdiff
}  // namespace walkopt

#endif  // WALKOPT_TESTS_FINITE_DIFFERENCE_H_
