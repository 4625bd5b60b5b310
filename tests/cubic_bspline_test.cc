#include "walkopt/cubic_bspline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace walkopt {
namespace {

// Sample times: a fine grid plus every knot, both ends and points a hair
// either side of each knot.
std::vector<double> SampleTimes(const CubicBSpline& spline) {
  std::vector<double> times;
  const double T = spline.duration();
  for (int k = 0; k <= 400; ++k) times.push_back(T * k / 400.0);
  for (int j = 0; j <= spline.num_spans(); ++j) {
    const double knot = T * j / spline.num_spans();
    for (double offset : {-1e-9, 0.0, 1e-9}) {
      const double t = knot + offset * T;
      if (t >= 0.0 && t <= T) times.push_back(t);
    }
  }
  return times;
}

std::vector<CubicBSpline> Splines() {
  return {CubicBSpline(), CubicBSpline(4, 1.0), CubicBSpline(5, 0.4),
          CubicBSpline(9, 0.5), CubicBSpline(12, 2.7)};
}

TEST(CubicBSplineTest, DefaultsAndValidation) {
  const CubicBSpline spline;
  EXPECT_EQ(spline.num_control_points(), 9);
  EXPECT_EQ(spline.num_spans(), 6);
  std::string error;
  EXPECT_TRUE(spline.IsValid(&error));
  EXPECT_FALSE(CubicBSpline(3, 1.0).IsValid(&error));
  EXPECT_NE(error.find("at least 4"), std::string::npos);
  EXPECT_FALSE(CubicBSpline(-7, 1.0).IsValid(&error));
  EXPECT_FALSE(CubicBSpline(9, 0.0).IsValid(&error));
  EXPECT_NE(error.find("duration"), std::string::npos);
  EXPECT_FALSE(CubicBSpline(9, -1.0).IsValid(nullptr));
  EXPECT_FALSE(CubicBSpline(9, std::nan("")).IsValid(nullptr));
  EXPECT_FALSE(CubicBSpline(9, std::numeric_limits<double>::infinity())
                   .IsValid(nullptr));
}

TEST(CubicBSplineTest, InvalidSplineOrTimeGivesNaNWithoutReading) {
  for (const CubicBSpline& bad :
       {CubicBSpline(2, 1.0), CubicBSpline(9, -1.0)}) {
    double w[4], wd[4], wdd[4];
    bad.Basis(0.3, w, wd, wdd);
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(std::isnan(w[k]));
    EXPECT_EQ(bad.FirstControlPoint(0.3), 0);
    double q = 0.0, qd = 0.0, qdd = 0.0;
    // A null control-point array: reading it would crash.
    bad.Evaluate<double>(nullptr, 0.3, &q, &qd, &qdd);
    EXPECT_TRUE(std::isnan(q) && std::isnan(qd) && std::isnan(qdd));
    double begin, end;
    EXPECT_FALSE(bad.SupportInterval(0, &begin, &end));
  }
  const CubicBSpline spline(9, 0.5);
  double q = 0.0;
  spline.Evaluate<double>(nullptr, std::nan(""), &q, nullptr, nullptr);
  EXPECT_TRUE(std::isnan(q));
  EXPECT_EQ(spline.FirstControlPoint(std::nan("")), 0);
}

TEST(CubicBSplineTest, PartitionOfUnity) {
  for (const CubicBSpline& spline : Splines()) {
    for (double t : SampleTimes(spline)) {
      double w[4], wd[4], wdd[4];
      spline.Basis(t, w, wd, wdd);
      double sum = 0.0, sum_rate = 0.0, sum_accel = 0.0;
      const double h = spline.knot_spacing();
      for (int k = 0; k < 4; ++k) {
        EXPECT_GE(w[k], -1e-15);
        sum += w[k];
        sum_rate += wd[k];
        sum_accel += wdd[k];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << t;
      EXPECT_NEAR(sum_rate * h, 0.0, 1e-12) << t;
      EXPECT_NEAR(sum_accel * h * h, 0.0, 1e-11) << t;
    }
  }
}

// Marsden's identity: with control point i equal to the blossom of the
// polynomial at knots u_{i+1}, u_{i+2}, u_{i+3}, a cubic B-spline is that
// polynomial exactly.
TEST(CubicBSplineTest, ReproducesPolynomialsUpToDegreeThree) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coefficient(-2.0, 2.0);
  for (const CubicBSpline& spline : Splines()) {
    const int n = spline.num_control_points();
    const double T = spline.duration();
    auto knot = [&](int j) {
      const int i = std::min(std::max(j - 3, 0), n - 3);
      return T * i / (n - 3);
    };
    for (int degree = 0; degree <= 3; ++degree) {
      double c[4] = {0.0, 0.0, 0.0, 0.0};
      for (int k = 0; k <= degree; ++k) c[k] = coefficient(rng);
      std::vector<double> x(n);
      for (int i = 0; i < n; ++i) {
        const double a = knot(i + 1), b = knot(i + 2), d = knot(i + 3);
        x[i] = c[0] + c[1] * (a + b + d) / 3.0 +
               c[2] * (a * b + b * d + d * a) / 3.0 + c[3] * a * b * d;
      }
      for (double t : SampleTimes(spline)) {
        double q, qd, qdd;
        spline.Evaluate(x.data(), t, &q, &qd, &qdd);
        const double p = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
        const double pd = c[1] + t * (2 * c[2] + 3 * c[3] * t);
        const double pdd = 2 * c[2] + 6 * c[3] * t;
        const double scale = 1.0 + T * T * T;
        EXPECT_NEAR(q, p, 1e-13 * scale) << "degree " << degree << " t " << t;
        EXPECT_NEAR(qd, pd, 1e-12 * scale / T) << "degree " << degree;
        EXPECT_NEAR(qdd, pdd, 1e-11 * scale / (T * T)) << "degree " << degree;
      }
    }
  }
}

TEST(CubicBSplineTest, DerivativesMatchFiniteDifferencesInTime) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (const CubicBSpline& spline : Splines()) {
    std::vector<double> x(spline.num_control_points());
    for (double& v : x) v = value(rng);
    const double h = 1e-6 * spline.duration();
    // Inside spans (the curve is C2, so across knots too, but the third
    // derivative jumps there).
    for (int k = 1; k < 200; ++k) {
      const double t = spline.duration() * (k + 0.37) / 200.0;
      double q, qd, qdd, q_minus, qd_minus, q_plus, qd_plus;
      spline.Evaluate(x.data(), t, &q, &qd, &qdd);
      spline.Evaluate(x.data(), t - h, &q_minus, &qd_minus, nullptr);
      spline.Evaluate(x.data(), t + h, &q_plus, &qd_plus, nullptr);
      const double T = spline.duration();
      EXPECT_NEAR(qd, (q_plus - q_minus) / (2 * h), 1e-6 / T);
      EXPECT_NEAR(qdd, (qd_plus - qd_minus) / (2 * h), 1e-5 / (T * T));
    }
  }
}

TEST(CubicBSplineTest, ContinuousUpToSecondDerivativeAcrossKnots) {
  const CubicBSpline spline(9, 0.5);
  const std::vector<double> x = {0.1, -0.4, 0.9,  0.3, -1.2,
                                 0.5, 0.7,  -0.2, 0.4};
  for (int j = 1; j < spline.num_spans(); ++j) {
    const double knot = spline.knot_spacing() * j;
    double before[3], after[3];
    spline.Evaluate(x.data(), knot - 1e-10, &before[0], &before[1], &before[2]);
    spline.Evaluate(x.data(), knot + 1e-10, &after[0], &after[1], &after[2]);
    EXPECT_NEAR(before[0], after[0], 1e-8);
    EXPECT_NEAR(before[1], after[1], 1e-6);
    EXPECT_NEAR(before[2], after[2], 1e-4);
  }
}

TEST(CubicBSplineTest, ClampedEndsInterpolateTheEndControlPoints) {
  const CubicBSpline spline(9, 0.5);
  const std::vector<double> x = {0.1, -0.4, 0.9,  0.3, -1.2,
                                 0.5, 0.7,  -0.2, 0.4};
  const double h = spline.knot_spacing();
  double q, qd, qdd;
  spline.Evaluate(x.data(), 0.0, &q, &qd, &qdd);
  EXPECT_NEAR(q, x[0], 1e-15);
  EXPECT_NEAR(qd, 3.0 * (x[1] - x[0]) / h, 1e-12);
  spline.Evaluate(x.data(), 0.5, &q, &qd, &qdd);
  EXPECT_NEAR(q, x[8], 1e-15);
  EXPECT_NEAR(qd, 3.0 * (x[8] - x[7]) / h, 1e-12);
  // Outside [0, T], t is clamped.
  double q_before, q_after;
  spline.Evaluate(x.data(), -0.1, &q_before, nullptr, nullptr);
  spline.Evaluate(x.data(), 0.7, &q_after, nullptr, nullptr);
  EXPECT_EQ(q_before, x[0]);
  EXPECT_NEAR(q_after, x[8], 1e-15);
}

TEST(CubicBSplineTest, FirstControlPointFollowsTheSpans) {
  const CubicBSpline spline(9, 0.6);  // spans of 0.1 s
  EXPECT_EQ(spline.FirstControlPoint(0.0), 0);
  EXPECT_EQ(spline.FirstControlPoint(0.05), 0);
  EXPECT_EQ(spline.FirstControlPoint(0.15), 1);
  EXPECT_EQ(spline.FirstControlPoint(0.55), 5);
  // t = duration belongs to the last span; beyond it, too.
  EXPECT_EQ(spline.FirstControlPoint(0.6), 5);
  EXPECT_EQ(spline.FirstControlPoint(1e9), 5);
  EXPECT_EQ(spline.FirstControlPoint(-3.0), 0);
}

// Perturbing control point k changes the curve exactly on the support of its
// basis function, and FirstControlPoint names it there.
TEST(CubicBSplineTest, LocalSupport) {
  for (const CubicBSpline& spline : Splines()) {
    const int n = spline.num_control_points();
    std::vector<double> x(n, 0.0);
    for (int i = 0; i < n; ++i) x[i] = std::sin(1.7 * i);
    for (int k = 0; k < n; ++k) {
      double begin, end;
      ASSERT_TRUE(spline.SupportInterval(k, &begin, &end));
      std::vector<double> perturbed = x;
      perturbed[k] += 1.0;
      for (double t : SampleTimes(spline)) {
        double q, q_perturbed;
        spline.Evaluate(x.data(), t, &q, nullptr, nullptr);
        spline.Evaluate(perturbed.data(), t, &q_perturbed, nullptr, nullptr);
        const double change = std::abs(q_perturbed - q);
        const int first = spline.FirstControlPoint(t);
        const bool listed = first <= k && k < first + 4;
        // Within a span's 1e-3 of the support's ends the basis is below
        // 1e-9 and its effect may round away; only its sign is known there.
        const double margin = 1e-3 * spline.knot_spacing();
        const bool inside = begin + margin < t && t < end - margin;
        const bool outside = t <= begin || t >= end;
        const bool clamped_end =
            (k == 0 && t == 0.0) || (k == n - 1 && t == spline.duration());
        if (inside || clamped_end) {
          EXPECT_GT(change, 0.0) << "k " << k << " t " << t;
          EXPECT_TRUE(listed) << "k " << k << " t " << t;
        } else if (outside) {
          EXPECT_EQ(change, 0.0) << "k " << k << " t " << t;
        }
      }
    }
    double begin, end;
    EXPECT_FALSE(spline.SupportInterval(-1, &begin, &end));
    EXPECT_FALSE(spline.SupportInterval(n, &begin, &end));
  }
}

TEST(CubicBSplineTest, BasisGivesTheWeightsThatEvaluateUses) {
  const CubicBSpline spline(7, 1.3);
  std::vector<double> x = {0.3, -0.1, 0.8, 1.1, -0.6, 0.2, 0.9};
  for (double t : SampleTimes(spline)) {
    double w[4], wd[4], wdd[4];
    spline.Basis(t, w, wd, wdd);
    const int first = spline.FirstControlPoint(t);
    ASSERT_GE(first, 0);
    ASSERT_LE(first + 3, spline.num_control_points() - 1);
    double q = 0.0, qd = 0.0, qdd = 0.0;
    for (int k = 0; k < 4; ++k) {
      q += w[k] * x[first + k];
      qd += wd[k] * x[first + k];
      qdd += wdd[k] * x[first + k];
    }
    double eq, eqd, eqdd;
    spline.Evaluate(x.data(), t, &eq, &eqd, &eqdd);
    EXPECT_NEAR(eq, q, 1e-15);
    EXPECT_NEAR(eqd, qd, 1e-13);
    EXPECT_NEAR(eqdd, qdd, 1e-12);
  }
}

}  // namespace
}  // namespace walkopt
