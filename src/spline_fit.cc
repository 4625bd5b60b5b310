#include "spline_fit.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace walkopt {

SplineFit::SplineFit(const CubicBSpline& spline, int samples, Method method)
    : duration_(spline.duration()), samples_(samples), method_(method) {
  const int k_count = spline.num_control_points();
  std::string error;
  if (!spline.IsValid(&error) || samples < k_count) {
    throw std::invalid_argument(
        "spline fit: needs a valid spline and at least one sample per "
        "control point (" +
        std::to_string(samples) + " samples, " + std::to_string(k_count) +
        " control points" + (error.empty() ? "" : "; " + error) + ")");
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(4 * (samples + 4));
  double w[4], wd[4];
  for (int s = 0; s < samples; ++s) {
    const double t = SampleTime(s);
    spline.Basis(t, w, wd, nullptr);
    const int first = spline.FirstControlPoint(t);
    for (int k = 0; k < 4; ++k) entries.emplace_back(s, first + k, w[k]);
  }
  for (int end = 0; end < 2; ++end) {
    const double t = end == 0 ? 0.0 : duration_;
    spline.Basis(t, w, wd, nullptr);
    const int first = spline.FirstControlPoint(t);
    for (int k = 0; k < 4; ++k) {
      entries.emplace_back(samples + 2 * end, first + k,
                           kBoundaryWeight * w[k]);
      entries.emplace_back(samples + 2 * end + 1, first + k,
                           kBoundaryWeight * wd[k]);
    }
  }
  a_.resize(samples + 4, k_count);
  a_.setFromTriplets(entries.begin(), entries.end());
  if (method_ == Method::kAutomatic) {
    method_ = k_count <= kDenseMaxControlPoints ? Method::kDenseQr
                                                : Method::kNormalEquations;
  }
  bool full_rank = false;
  if (method_ == Method::kDenseQr) {
    dense_.compute(Eigen::MatrixXd(a_));
    full_rank = dense_.rank() == k_count;
  } else {
    normal_.compute(a_.transpose() * a_);
    full_rank = normal_.info() == Eigen::Success &&
                (normal_.vectorD().array() > 0.0).all();
  }
  if (!full_rank) {
    throw std::invalid_argument(
        "spline fit: the samples do not determine every control point");
  }
}

double SplineFit::SampleTime(int s) const {
  return duration_ * s / (samples_ - 1);
}

Eigen::VectorXd SplineFit::Solve(const Eigen::VectorXd& values,
                                 const std::array<double, 2>& end_values,
                                 const std::array<double, 2>& end_rates) const {
  Eigen::VectorXd b(samples_ + 4);
  b.head(samples_) = values;
  for (int end = 0; end < 2; ++end) {
    b[samples_ + 2 * end] = kBoundaryWeight * end_values[end];
    b[samples_ + 2 * end + 1] = kBoundaryWeight * end_rates[end];
  }
  if (method_ == Method::kDenseQr) return dense_.solve(b);
  return normal_.solve(a_.transpose() * b);
}

}  // namespace walkopt
