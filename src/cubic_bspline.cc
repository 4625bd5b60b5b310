#include "walkopt/cubic_bspline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace walkopt {
namespace {

constexpr int kDegree = 3;
constexpr int kNumDerivatives = 2;

}  // namespace

bool CubicBSpline::IsValid(std::string* error) const {
  if (num_control_points_ < kOrder) {
    if (error != nullptr) {
      *error = "a cubic B-spline needs at least 4 control points, got " +
               std::to_string(num_control_points_);
    }
    return false;
  }
  if (!std::isfinite(duration_) || !(duration_ > 0.0)) {
    if (error != nullptr) *error = "B-spline duration must be finite and > 0";
    return false;
  }
  return true;
}

double CubicBSpline::Knot(int j) const {
  const int interior = std::clamp(j - kDegree, 0, num_spans());
  // The last knot is exactly duration, not num_spans * h.
  if (interior == num_spans()) return duration_;
  return duration_ * interior / num_spans();
}

double CubicBSpline::Clamp(double t) const {
  return std::clamp(t, 0.0, duration_);
}

int CubicBSpline::FirstControlPoint(double t) const {
  if (!IsValid(nullptr) || std::isnan(t)) return 0;
  const double scaled = Clamp(t) / duration_ * num_spans();
  const int span = static_cast<int>(std::floor(scaled));
  return std::clamp(span, 0, num_spans() - 1);
}

// Cox-de Boor recursion with derivatives on the knot span of t (Piegl and
// Tiller, The NURBS Book, 2nd ed., algorithm A2.3), for degree 3 and
// derivatives up to the second.
void CubicBSpline::Basis(double t, double value[4], double rate[4],
                         double accel[4]) const {
  double ders[kNumDerivatives + 1][kOrder];
  if (!IsValid(nullptr) || std::isnan(t)) {
    for (auto& row : ders) {
      std::fill(row, row + kOrder, std::numeric_limits<double>::quiet_NaN());
    }
  } else {
    const double u = Clamp(t);
    const int span = FirstControlPoint(t) + kDegree;  // u_span <= u < u_span+1
    double ndu[kOrder][kOrder];
    double left[kOrder], right[kOrder];
    ndu[0][0] = 1.0;
    for (int j = 1; j <= kDegree; ++j) {
      left[j] = u - Knot(span + 1 - j);
      right[j] = Knot(span + j) - u;
      double saved = 0.0;
      for (int r = 0; r < j; ++r) {
        ndu[j][r] = right[r + 1] + left[j - r];  // knot differences > 0
        const double temp = ndu[r][j - 1] / ndu[j][r];
        ndu[r][j] = saved + right[r + 1] * temp;
        saved = left[j - r] * temp;
      }
      ndu[j][j] = saved;
    }
    for (int j = 0; j <= kDegree; ++j) ders[0][j] = ndu[j][kDegree];
    double a[2][kOrder];
    for (int r = 0; r <= kDegree; ++r) {
      int s1 = 0, s2 = 1;
      a[0][0] = 1.0;
      for (int k = 1; k <= kNumDerivatives; ++k) {
        double d = 0.0;
        const int rk = r - k;
        const int pk = kDegree - k;
        if (r >= k) {
          a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
          d = a[s2][0] * ndu[rk][pk];
        }
        const int j1 = rk >= -1 ? 1 : -rk;
        const int j2 = r - 1 <= pk ? k - 1 : kDegree - r;
        for (int j = j1; j <= j2; ++j) {
          a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
          d += a[s2][j] * ndu[rk + j][pk];
        }
        if (r <= pk) {
          a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
          d += a[s2][k] * ndu[r][pk];
        }
        ders[k][r] = d;
        std::swap(s1, s2);
      }
    }
    double factor = kDegree;
    for (int k = 1; k <= kNumDerivatives; ++k) {
      for (int j = 0; j <= kDegree; ++j) ders[k][j] *= factor;
      factor *= kDegree - k;
    }
  }
  double* outputs[kNumDerivatives + 1] = {value, rate, accel};
  for (int k = 0; k <= kNumDerivatives; ++k) {
    if (outputs[k] != nullptr) std::copy(ders[k], ders[k] + kOrder, outputs[k]);
  }
}

bool CubicBSpline::SupportInterval(int k, double* begin, double* end) const {
  if (!IsValid(nullptr) || k < 0 || k >= num_control_points_) return false;
  *begin = Knot(k);
  *end = Knot(k + kOrder);
  return true;
}

}  // namespace walkopt
