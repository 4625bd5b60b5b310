// CheckNlpDerivatives on NLPs whose derivatives are known in closed form:
// correct ones pass, and a planted error is found at its entry, of its size.
#include "walkopt/nlp_derivative_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "walkopt/autodiff_nlp.h"

namespace walkopt {
namespace {

// min x0^2 + x0 x1 + exp(x2)  s.t.  c0 = x0 x1,  c1 = sin(x1) + x2^2,
// with derivatives by hand and errors planted on request: `jacobian_error`
// in dc1/dx2, `hessian_error` in c1's second derivative d2c1/dx2^2, so that
// the Lagrangian's entry (x2, x2) is off by y1 times it.
class HandWrittenNlp : public Nlp {
 public:
  double jacobian_error = 0.0;
  double hessian_error = 0.0;
  bool fails_at_negative_x0 = false;
  bool nan_in_jacobian = false;  // dc0/dx1

  int num_variables() const override { return 3; }
  int num_constraints() const override { return 2; }
  void GetBounds(double* xl, double* xu, double* cl,
                 double* cu) const override {
    const double inf = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 3; ++j) {
      xl[j] = -inf;
      xu[j] = inf;
    }
    cl[0] = cl[1] = 0.0;
    cu[0] = cu[1] = 0.0;
  }
  void GetStartingPoint(double* x) const override {
    x[0] = 0.5;
    x[1] = -1.2;
    x[2] = 0.3;
  }
  bool EvalObjective(const double* x, double* f) override {
    if (fails_at_negative_x0 && x[0] < 0.0) return false;
    *f = x[0] * x[0] + x[0] * x[1] + std::exp(x[2]);
    return true;
  }
  bool EvalGradient(const double* x, double* g) override {
    g[0] = 2 * x[0] + x[1];
    g[1] = x[0];
    g[2] = std::exp(x[2]);
    return true;
  }
  bool EvalConstraints(const double* x, double* c) override {
    c[0] = x[0] * x[1];
    c[1] = std::sin(x[1]) + x[2] * x[2];
    return true;
  }
  int num_jacobian_nonzeros() const override { return 4; }
  void GetJacobianStructure(int* rows, int* cols) const override {
    const int r[] = {0, 0, 1, 1}, c[] = {0, 1, 1, 2};
    for (int k = 0; k < 4; ++k) {
      rows[k] = r[k];
      cols[k] = c[k];
    }
  }
  bool EvalJacobian(const double* x, double* values) override {
    values[0] = x[1];
    values[1] = nan_in_jacobian ? std::nan("") : x[0];
    values[2] = std::cos(x[1]);
    values[3] = 2 * x[2] + jacobian_error;
    return true;
  }
  bool has_hessian() const override { return true; }
  int num_hessian_nonzeros() const override { return 5; }
  void GetHessianStructure(int* rows, int* cols) const override {
    const int r[] = {0, 1, 1, 2, 1}, c[] = {0, 0, 1, 2, 0};
    for (int k = 0; k < 5; ++k) {
      rows[k] = r[k];
      cols[k] = c[k];
    }
  }
  bool EvalHessian(const double* x, double sigma, const double* y,
                   double* values) override {
    values[0] = 2 * sigma;
    values[1] = sigma;
    values[2] = -y[1] * std::sin(x[1]);
    values[3] = sigma * std::exp(x[2]) + y[1] * (2 + hessian_error);
    values[4] = y[0];  // a duplicate of (1, 0): duplicates add
    return true;
  }
  std::string constraint_family(int i) const override {
    return i == 0 ? "product" : "curve";
  }
  std::string variable_name(int j) const override {
    return "x[" + std::to_string(j) + "]";
  }
};

const GradientFamilyError* Family(const GradientCheckReport& report,
                                  const std::string& name) {
  for (const GradientFamilyError& f : report.families) {
    if (f.family == name) return &f;
  }
  return nullptr;
}

const double kX[] = {0.5, -1.2, 0.3};

TEST(NlpDerivativeCheckTest, CorrectDerivativesPassInEveryFamily) {
  HandWrittenNlp nlp;
  GradientCheckReport report;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, kX, nullptr, {}, &report))
      << report.message;
  EXPECT_EQ(report.num_points, 1);
  ASSERT_EQ(report.families.size(), 4u);
  for (const char* name :
       {"product", "curve", "objective", "lagrangian_hessian"}) {
    const GradientFamilyError* f = Family(report, name);
    ASSERT_NE(f, nullptr) << name;
    EXPECT_LT(f->max_relative_error, 1e-8) << name << " " << f->worst_entry;
  }
}

TEST(NlpDerivativeCheckTest, AWrongJacobianEntryIsFoundAtItsRowAndColumn) {
  HandWrittenNlp nlp;
  nlp.jacobian_error = 1e-3;
  GradientCheckReport report;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, kX, nullptr, {}, &report));
  const GradientFamilyError* curve = Family(report, "curve");
  ASSERT_NE(curve, nullptr);
  // The row's largest entry is below 1, so the error is its own size.
  EXPECT_NEAR(curve->max_relative_error, 1e-3, 1e-8);
  EXPECT_EQ(curve->worst_entry, "row 1, x[2]");
  EXPECT_LT(Family(report, "product")->max_relative_error, 1e-8);
}

// A NaN derivative is never a pass, even though NaN compares below every
// error.
TEST(NlpDerivativeCheckTest, ANonFiniteEntryIsAnInfiniteError) {
  HandWrittenNlp nlp;
  nlp.nan_in_jacobian = true;
  GradientCheckReport report;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, kX, nullptr, {}, &report));
  const GradientFamilyError* product = Family(report, "product");
  ASSERT_NE(product, nullptr);
  EXPECT_EQ(product->max_relative_error,
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(product->worst_entry, "row 0, x[1]");
  EXPECT_LT(Family(report, "curve")->max_relative_error, 1e-8);
}

TEST(NlpDerivativeCheckTest, AWrongHessianEntryIsFoundAtItsMultiplier) {
  HandWrittenNlp nlp;
  nlp.hessian_error = 0.01;
  const double y[] = {0.7, -0.5};
  GradientCheckReport report;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, kX, y, {}, &report));
  const GradientFamilyError* hessian = Family(report, "lagrangian_hessian");
  ASSERT_NE(hessian, nullptr);
  // Off by |y1| * 0.01; the row's largest entry, exp(0.3) - 1, is below 1.
  EXPECT_NEAR(hessian->max_relative_error, 0.005, 1e-8);
  EXPECT_EQ(hessian->worst_entry, "entry (x[2], x[2])");
  // Where c1's multiplier is 0 the error does not enter the Lagrangian.
  const double y_without_c1[] = {0.7, 0.0};
  GradientCheckReport unseen;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, kX, y_without_c1, {}, &unseen));
  EXPECT_LT(Family(unseen, "lagrangian_hessian")->max_relative_error, 1e-8);
}

TEST(NlpDerivativeCheckTest, PointsAccumulateAndKeepTheWorst) {
  HandWrittenNlp nlp;
  GradientCheckReport report;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, kX, nullptr, {}, &report));
  nlp.jacobian_error = 1e-4;
  const double other[] = {0.1, 0.4, -0.2};
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, other, nullptr, {}, &report));
  nlp.jacobian_error = 0.0;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, kX, nullptr, {}, &report));
  EXPECT_EQ(report.num_points, 3);
  ASSERT_EQ(report.families.size(), 4u);
  const GradientFamilyError* curve = Family(report, "curve");
  EXPECT_NEAR(curve->max_relative_error, 1e-4, 1e-9);
  EXPECT_EQ(curve->worst_point, 1);
}

// Rosenbrock's residuals r0 = 10 (x1 - x0^2), r1 = 1 - x0 through
// AutoDiffNlp, and the same residuals written by hand with an error.
TEST(NlpDerivativeCheckTest, ChecksTheResidualJacobianOfLeastSquares) {
  AutoDiffNlp nlp;
  const int x = nlp.AddVariables(2, -10.0, 10.0, 0.0);
  nlp.AddResidualTerm<2, 2>(
      [](const auto* u, auto* r) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(u)>>;
        r[0] = Constant<T>(10.0) * (u[1] - u[0] * u[0]);
        r[1] = Constant<T>(1.0) - u[0];
        return true;
      },
      {x, x + 1});
  const double at[] = {-1.2, 1.0};
  GradientCheckReport report;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, at, nullptr, {}, &report))
      << report.message;
  const GradientFamilyError* residuals = Family(report, "residuals");
  ASSERT_NE(residuals, nullptr);
  EXPECT_LT(residuals->max_relative_error, 1e-8);
  EXPECT_LT(Family(report, "residual_objective")->max_relative_error, 1e-15);
  EXPECT_LT(Family(report, "lagrangian_hessian")->max_relative_error, 1e-8);

  // A hand-written Jacobian of the same residuals, dr0/dx0 off by 0.5, on
  // an objective that is not 1/2 |r|^2.
  struct WrongResiduals : HandWrittenNlp {
    bool has_residuals() const override { return true; }
    int num_residuals() const override { return 2; }
    int num_residual_jacobian_nonzeros() const override { return 3; }
    void GetResidualJacobianStructure(int* rows, int* cols) const override {
      rows[0] = 0, cols[0] = 0;
      rows[1] = 0, cols[1] = 1;
      rows[2] = 1, cols[2] = 0;
    }
    bool EvalResiduals(const double* u, double* r) override {
      r[0] = 10.0 * (u[1] - u[0] * u[0]);
      r[1] = 1.0 - u[0];
      return true;
    }
    bool EvalResidualJacobian(const double* u, double* values) override {
      values[0] = -20.0 * u[0] + 0.5;
      values[1] = 10.0;
      values[2] = -1.0;
      return true;
    }
  } wrong;
  GradientCheckReport wrong_report;
  ASSERT_TRUE(CheckNlpDerivatives(&wrong, kX, nullptr, {}, &wrong_report));
  const GradientFamilyError* wrong_residuals =
      Family(wrong_report, "residuals");
  ASSERT_NE(wrong_residuals, nullptr);
  // Relative to the row's largest entry, |dr0/dx0| = 20 x0 = 10 at x0 = 0.5.
  EXPECT_NEAR(wrong_residuals->max_relative_error, 0.05, 1e-8);
  EXPECT_EQ(wrong_residuals->worst_entry, "residual 0, x[0]");
  // f = 0.25 - 0.6 + exp(0.3), 1/2 |r|^2 = (14.5^2 + 0.5^2) / 2 = 105.25.
  const double f = 0.25 - 0.6 + std::exp(0.3);
  EXPECT_NEAR(Family(wrong_report, "residual_objective")->max_relative_error,
              (105.25 - f) / 105.25, 1e-12);
}

TEST(NlpDerivativeCheckTest, FailuresAreReportedAndLeaveTheReportAsItWas) {
  HandWrittenNlp nlp;
  nlp.fails_at_negative_x0 = true;
  GradientCheckReport report;
  ASSERT_TRUE(CheckNlpDerivatives(&nlp, kX, nullptr, {}, &report));
  const std::vector<GradientFamilyError> before = report.families;
  const double at_zero[] = {0.0, 1.0, 1.0};  // x0 - h cannot be evaluated
  EXPECT_FALSE(CheckNlpDerivatives(&nlp, at_zero, nullptr, {}, &report));
  EXPECT_EQ(report.message, "the NLP cannot be evaluated at or near point 1");
  EXPECT_EQ(report.num_points, 1);
  EXPECT_EQ(report.families.size(), before.size());

  const double nan_x[] = {0.5, std::nan(""), 0.3};
  EXPECT_FALSE(CheckNlpDerivatives(&nlp, nan_x, nullptr, {}, &report));
  EXPECT_EQ(report.message,
            "x[1] is not finite: the check needs a finite point");
  const double inf_y[] = {1.0, std::numeric_limits<double>::infinity()};
  EXPECT_FALSE(CheckNlpDerivatives(&nlp, kX, inf_y, {}, &report));
  EXPECT_EQ(report.message,
            "multipliers[1] is not finite: the check needs a finite point");
  EXPECT_EQ(report.num_points, 1);

  DerivativeCheckOptions bad;
  for (double step : {0.0, -1e-6, 0.5, std::nan("")}) {
    bad.relative_step = step;
    EXPECT_FALSE(bad.IsValid(nullptr)) << step;
    EXPECT_FALSE(CheckNlpDerivatives(&nlp, kX, nullptr, bad, &report));
    EXPECT_EQ(report.message, "relative_step must lie in (0, 0.1]");
  }
  EXPECT_FALSE(CheckNlpDerivatives(&nlp, kX, nullptr, {}, nullptr));
  EXPECT_FALSE(CheckNlpDerivatives(nullptr, kX, nullptr, {}, &report));
  EXPECT_FALSE(CheckNlpDerivatives(&nlp, nullptr, nullptr, {}, &report));
}

}  // namespace
}  // namespace walkopt
