// walkopt (internal): the least-squares cubic B-spline through samples of a
// curve, with its value and rate at both ends weighted (the automatic
// initial guess fits each joint's control points this way):
//
//   SplineFit fit(spline, samples);   // factorizes once
//   Eigen::VectorXd c = fit.Solve(values, {q0, qT}, {qd0, qdT});
//
// values[s] is the curve at t_s = T s / (samples - 1). Up to
// kDenseMaxControlPoints the fit is a rank-revealing dense QR, the most
// accurate; beyond, the dense QR's samples x K storage and O(K^3) time
// dominate a run (320 MB and seconds at K = 1000), and the normal equations
// A'A, banded (each sample sees 4 basis functions) and positive definite,
// are factorized sparsely instead: linear in K. They square A's condition
// number, which is harmless for a starting point.
//
// Pitfall: the two methods agree only to rounding, and the walking-step
// solves downstream are sensitive to the last bits of their starting point
// (docs/performance.md, "Sensitivity of the iteration count"): moving the
// threshold changes results near it.
#ifndef WALKOPT_SPLINE_FIT_H_
#define WALKOPT_SPLINE_FIT_H_

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>

#include "walkopt/cubic_bspline.h"

namespace walkopt {

class SplineFit {
 public:
  enum class Method { kAutomatic, kDenseQr, kNormalEquations };
  static constexpr int kDenseMaxControlPoints = 100;
  // Weight of the end rows against one sample's.
  static constexpr double kBoundaryWeight = 100.0;

  // Needs a valid spline, samples >= its number of control points and a
  // full-rank fit (std::invalid_argument otherwise).
  SplineFit(const CubicBSpline& spline, int samples,
            Method method = Method::kAutomatic);

  // Control points for the sampled values and the end values and rates
  // ({at 0, at T}).
  Eigen::VectorXd Solve(const Eigen::VectorXd& values,
                        const std::array<double, 2>& end_values,
                        const std::array<double, 2>& end_rates) const;

  Method method() const { return method_; }
  int num_samples() const { return samples_; }
  // t_s of sample s.
  double SampleTime(int s) const;

 private:
  double duration_;
  int samples_;
  Method method_;
  Eigen::SparseMatrix<double> a_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> dense_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> normal_;
};

}  // namespace walkopt

#endif  // WALKOPT_SPLINE_FIT_H_
