// walkopt: uniform clamped cubic B-splines on [0, duration], the seed's
// joint trajectories (9 control points per joint by default).
//
//   CubicBSpline spline(9, 0.5);            // 9 control points on [0, 0.5] s
//   std::string error;
//   if (!spline.IsValid(&error)) { ... }    // n >= 4, duration > 0, finite
//   double q, qd, qdd;
//   spline.Evaluate(control_points, t, &q, &qd, &qdd);   // any scalar T
//
// The knots are 0, 0, 0, 0, h, 2h, ..., duration, duration, duration,
// duration with h = duration / (n - 3): n - 3 spans, the curve starts at the
// first control point and ends at the last, with rate 3 (x1 - x0) / h and
// 3 (x_{n-1} - x_{n-2}) / h there.
//
// Local support, for sparse Jacobians: at time t only the 4 control points
// FirstControlPoint(t) .. FirstControlPoint(t) + 3 have non-zero weight, and
// Basis(t, ...) gives those weights for q, dq/dt and d2q/dt2. Since the
// weights depend on t only, d(q(t))/d(x_k) is exactly value[k - first]:
//
//   const int first = spline.FirstControlPoint(t);
//   double w[4], wd[4], wdd[4];
//   spline.Basis(t, w, wd, wdd);
//   // q(t) = sum_{k<4} w[k] * x[first + k]
//
// Pitfalls: t outside [0, duration] is clamped to it (a node time a rounding
// error past T stays on the curve); t = duration belongs to the last span.
// A NaN t, or an invalid spline, gives NaN weights and values (never reads
// control points), so the error reaches the solver instead of crashing.
#ifndef WALKOPT_CUBIC_BSPLINE_H_
#define WALKOPT_CUBIC_BSPLINE_H_

#include <cmath>
#include <string>

#include "walkopt/scalar.h"

namespace walkopt {

class CubicBSpline {
  template <typename T>
  struct Identity {
    using type = T;
  };
  template <typename T>
  using NonDeduced = typename Identity<T>::type;

 public:
  static constexpr int kOrder = 4;  // control points touching any t
  static constexpr int kDefaultNumControlPoints = 9;

  explicit CubicBSpline(int num_control_points = kDefaultNumControlPoints,
                        double duration = 1.0)
      : num_control_points_(num_control_points), duration_(duration) {}

  // False, with a message, unless num_control_points >= 4 and duration is
  // finite and > 0.
  bool IsValid(std::string* error) const;

  int num_control_points() const { return num_control_points_; }
  double duration() const { return duration_; }
  int num_spans() const { return num_control_points_ - 3; }
  // Width h of each span, s.
  double knot_spacing() const { return duration_ / num_spans(); }

  // Index of the first of the 4 control points whose basis is non-zero at
  // t, in [0, n - 4]. 0 for a NaN t or an invalid spline.
  int FirstControlPoint(double t) const;

  // Weights of control points FirstControlPoint(t) + k, k = 0..3, for the
  // value, first and second time derivative at t. Any output may be null.
  void Basis(double t, double value[4], double rate[4], double accel[4]) const;

  // Support [begin, end] of control point k's basis function (it is zero
  // outside; n - 1 must hold k in [0, n - 1]). False for k out of range.
  bool SupportInterval(int k, double* begin, double* end) const;

  // q(t), dq/dt and d2q/dt2 of the curve with num_control_points() control
  // points starting at control_points. Any output may be null (T is deduced
  // from control_points alone, so a bare nullptr works).
  template <typename T>
  void Evaluate(const T* control_points, double t, NonDeduced<T>* value,
                NonDeduced<T>* rate, NonDeduced<T>* accel) const {
    double w[kOrder], wd[kOrder], wdd[kOrder];
    Basis(t, w, wd, wdd);
    if (!std::isfinite(w[0])) {
      const T nan = Constant<T>(std::nan(""));
      if (value != nullptr) *value = nan;
      if (rate != nullptr) *rate = nan;
      if (accel != nullptr) *accel = nan;
      return;
    }
    const T* x = control_points + FirstControlPoint(t);
    if (value != nullptr) *value = Combine(w, x);
    if (rate != nullptr) *rate = Combine(wd, x);
    if (accel != nullptr) *accel = Combine(wdd, x);
  }

 private:
  template <typename T>
  static T Combine(const double weights[kOrder], const T* x) {
    T sum = Scale(weights[0], x[0]);
    for (int k = 1; k < kOrder; ++k) sum += Scale(weights[k], x[k]);
    return sum;
  }

  // Knot u_j, j in [0, n + 3].
  double Knot(int j) const;
  double Clamp(double t) const;

  int num_control_points_;
  double duration_;
};

}  // namespace walkopt

#endif  // WALKOPT_CUBIC_BSPLINE_H_
