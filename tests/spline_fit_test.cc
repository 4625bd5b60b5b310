// The least-squares spline fit behind the automatic initial guess: both
// methods recover a spline from its own samples, agree with each other on
// data no spline fits, and the automatic choice switches where documented.
#include "spline_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace walkopt {
namespace {

using Method = SplineFit::Method;
constexpr double kDuration = 0.5;

class SplineFitTest : public ::testing::TestWithParam<Method> {};

TEST_P(SplineFitTest, RecoversASplineFromItsSamples) {
  for (int k_count : {9, 150, 300}) {
    const CubicBSpline spline(k_count, kDuration);
    std::mt19937 rng(k_count);
    std::uniform_real_distribution<double> angle(-1.5, 1.5);
    std::vector<double> truth(k_count);
    for (double& c : truth) c = angle(rng);
    const SplineFit fit(spline, 20 * k_count, GetParam());
    Eigen::VectorXd values(fit.num_samples());
    for (int s = 0; s < fit.num_samples(); ++s) {
      spline.Evaluate(truth.data(), fit.SampleTime(s), &values[s], nullptr,
                      nullptr);
    }
    std::array<double, 2> end_values, end_rates;
    for (int end = 0; end < 2; ++end) {
      spline.Evaluate(truth.data(), end * kDuration, &end_values[end],
                      &end_rates[end], nullptr);
    }
    const Eigen::VectorXd c = fit.Solve(values, end_values, end_rates);
    for (int k = 0; k < k_count; ++k) {
      EXPECT_NEAR(c[k], truth[k], 1e-9) << k_count << " control points, " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, SplineFitTest,
                         ::testing::Values(Method::kDenseQr,
                                           Method::kNormalEquations));

TEST(SplineFit, MethodsAgreeOnDataNoSplineFits) {
  const CubicBSpline spline(150, kDuration);
  const SplineFit dense(spline, 3000, Method::kDenseQr);
  const SplineFit normal(spline, 3000, Method::kNormalEquations);
  Eigen::VectorXd values(3000);
  for (int s = 0; s < 3000; ++s) values[s] = std::sin(0.37 * s) + 1e-3 * s;
  const Eigen::VectorXd a = dense.Solve(values, {0.2, -0.1}, {1.0, 3.0});
  const Eigen::VectorXd b = normal.Solve(values, {0.2, -0.1}, {1.0, 3.0});
  EXPECT_LT((a - b).lpNorm<Eigen::Infinity>(),
            1e-9 * a.lpNorm<Eigen::Infinity>());
}

TEST(SplineFit, AutomaticIsTheDenseQrUpToItsLimit) {
  const int limit = SplineFit::kDenseMaxControlPoints;
  EXPECT_EQ(SplineFit(CubicBSpline(limit, kDuration), 20 * limit).method(),
            Method::kDenseQr);
  EXPECT_EQ(
      SplineFit(CubicBSpline(limit + 1, kDuration), 20 * (limit + 1)).method(),
      Method::kNormalEquations);
}

TEST(SplineFit, RejectsTooFewSamplesAndInvalidSplines) {
  EXPECT_THROW(SplineFit(CubicBSpline(20, kDuration), 19),
               std::invalid_argument);
  EXPECT_THROW(SplineFit(CubicBSpline(3, kDuration), 100),
               std::invalid_argument);
}

}  // namespace
}  // namespace walkopt
