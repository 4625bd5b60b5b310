// The SQP's QP subproblem solver on small QPs whose solutions are known in
// closed form: its interior point (the shortcut switched off) on dependent
// active rows, where the multipliers are not unique, its inexact solves,
// and its start from the previous QP's active set.
#include "sqp_qp_solver.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "sqp_kkt_system.h"

namespace walkopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// min 1/2 |d|^2 - (d1 + d2)  s.t.  k (d1 + d2) <= k for k = 1 ... m:
// m copies of one row, scaled differently. d* = (1/2, 1/2); the
// multipliers y >= 0 need only sum_k k y_k = 1/2.
class DependentRowsQp : public ::testing::Test {
 protected:
  static constexpr int kRows = 3;

  void SetUp() override {
    std::vector<int> h_rows = {0, 1}, h_cols = {0, 1};
    std::vector<int> j_rows, j_cols;
    for (int k = 0; k < kRows; ++k) {
      for (int j = 0; j < 2; ++j) {
        j_rows.push_back(k);
        j_cols.push_back(j);
        jacobian_.push_back(k + 1.0);
      }
      c_upper_.push_back(k + 1.0);
    }
    std::string error;
    ASSERT_TRUE(kkt_.Initialize(2, kRows, h_rows, h_cols, j_rows, j_cols,
                                KktRegularization(), KktBackend::kCholmod,
                                &error))
        << error;
    QpOptions options;
    options.active_set_shortcut = false;
    solver_.Initialize(options, &kkt_);
  }

  QpProblem Problem(const std::vector<double>& y0) const {
    QpProblem qp;
    qp.g = g_.data();
    qp.c = c_.data();
    qp.jacobian = jacobian_.data();
    qp.hessian = hessian_.data();
    qp.d_lower = d_lower_.data();
    qp.d_upper = d_upper_.data();
    qp.c_lower = c_lower_.data();
    qp.c_upper = c_upper_.data();
    qp.y = y0.data();
    qp.penalty = 10.0;
    return qp;
  }

  std::vector<double> g_ = {-1.0, -1.0}, hessian_ = {1.0, 1.0};
  std::vector<double> c_ = std::vector<double>(kRows, 0.0);
  std::vector<double> c_lower_ = std::vector<double>(kRows, -kInf);
  std::vector<double> c_upper_, jacobian_;
  std::vector<double> d_lower_ = {-kInf, -kInf}, d_upper_ = {kInf, kInf};
  SqpKktSystem kkt_;
  QpSolver solver_;
};

TEST_F(DependentRowsQp, InteriorPointConvergesToTheSolution) {
  const std::vector<double> y0(kRows, 0.0);
  QpSolution solution;
  ASSERT_TRUE(solver_.Solve(Problem(y0), &solution)) << solver_.error();
  EXPECT_TRUE(solution.converged);
  EXPECT_FALSE(solution.shortcut);
  EXPECT_NEAR(solution.d[0], 0.5, 1e-7);
  EXPECT_NEAR(solution.d[1], 0.5, 1e-7);
  double weighted = 0.0;
  for (int k = 0; k < kRows; ++k) {
    EXPECT_GE(solution.y[k], -1e-9);
    weighted += (k + 1.0) * solution.y[k];
  }
  EXPECT_NEAR(weighted, 0.5, 1e-7);
}

// Regularized about the center y0 (the SQP's multipliers), the interior
// point picks, of all optimal multipliers, about the one nearest y0:
// y0 + t (1, 2, 3) with t set by sum_k k y_k = 1/2. "About": the slacks'
// complementarity mu / y at the tolerance, over delta_c = 1e-8, leaves the
// multipliers free by ~1e-2 along the rows' null space. Without the
// center's term the barrier path alone picks them, (0.17, 0.08, 0.06)
// whatever y0.
TEST_F(DependentRowsQp, InteriorPointTakesTheMultipliersNearestTheCenter) {
  const std::vector<double> y0 = {0.3, 0.0, 0.0};
  QpSolution solution;
  ASSERT_TRUE(solver_.Solve(Problem(y0), &solution)) << solver_.error();
  ASSERT_TRUE(solution.converged);
  double weighted = 0.0, norm = 0.0;
  for (int k = 0; k < kRows; ++k) {
    weighted += (k + 1.0) * y0[k];
    norm += (k + 1.0) * (k + 1.0);
  }
  const double t = (0.5 - weighted) / norm;
  for (int k = 0; k < kRows; ++k) {
    EXPECT_NEAR(solution.y[k], y0[k] + t * (k + 1.0), 2e-2) << "row " << k;
  }
}

// A looser tolerance for one QP (the SQP's inexact QPs far from a
// solution) stops the interior point earlier, at a solution accurate to
// about that tolerance. Every solve starts without an active set, so that
// only the tolerance differs.
TEST_F(DependentRowsQp, LooserToleranceStopsTheInteriorPointEarlier) {
  const std::vector<double> y0(kRows, 0.0);
  QpSolution exact, inexact;
  ASSERT_TRUE(solver_.Solve(Problem(y0), &exact)) << solver_.error();
  QpProblem loose = Problem(y0);
  loose.tolerance = 1e-4;
  solver_.ResetActiveSet();
  ASSERT_TRUE(solver_.Solve(loose, &inexact)) << solver_.error();
  ASSERT_TRUE(exact.converged);
  ASSERT_TRUE(inexact.converged);
  EXPECT_LT(inexact.iterations, exact.iterations);
  EXPECT_LT(inexact.factorizations, exact.factorizations);
  EXPECT_NEAR(inexact.d[0], 0.5, 1e-3);
  EXPECT_NEAR(inexact.d[1], 0.5, 1e-3);
  // A tolerance below the solver's own changes nothing.
  QpProblem tight = Problem(y0);
  tight.tolerance = 1e-20;
  QpSolution same;
  solver_.ResetActiveSet();
  ASSERT_TRUE(solver_.Solve(tight, &same)) << solver_.error();
  EXPECT_EQ(same.iterations, exact.iterations);
  EXPECT_EQ(same.d, exact.d);
}

// min 1/2 h d^2 + g d  s.t.  -1 <= d <= 1, one inequality row. With h = -1
// and g = 0.2 the QP is nonconvex: d = 1 is a local minimizer (the row,
// held at its upper bound, leaves no null space), d = -1 the global one.
class HeldRowQp : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_TRUE(kkt_.Initialize(1, 1, {0}, {0}, {0}, {0}, KktRegularization(),
                                KktBackend::kCholmod, &error))
        << error;
    QpOptions options;
    options.active_set_shortcut = false;
    solver_.Initialize(options, &kkt_);
  }

  QpSolution Solve(double h, double g) {
    hessian_ = h;
    g_ = g;
    QpProblem qp;
    qp.g = &g_;
    qp.c = &c_;
    qp.jacobian = &jacobian_;
    qp.hessian = &hessian_;
    qp.d_lower = &d_lower_;
    qp.d_upper = &d_upper_;
    qp.c_lower = &c_lower_;
    qp.c_upper = &c_upper_;
    qp.y = &y0_;
    qp.penalty = 10.0;
    QpSolution solution;
    EXPECT_TRUE(solver_.Solve(qp, &solution)) << solver_.error();
    return solution;
  }

  double hessian_ = 0.0, g_ = 0.0, c_ = 0.0, jacobian_ = 1.0, y0_ = 0.0;
  double d_lower_ = -kInf, d_upper_ = kInf, c_lower_ = -1.0, c_upper_ = 1.0;
  SqpKktSystem kkt_;
  QpSolver solver_;
};

// After a QP that held the row, the interior point starts its slack at that
// bound, where the row's barrier term makes the Newton matrix's inertia
// right without a convexification: the nonconvex QP keeps its local
// minimizer d = 1, with y = -(h d + g) = 0.8.
TEST_F(HeldRowQp, InteriorPointStartsNextToTheRowThePreviousQpHeld) {
  const QpSolution convex = Solve(1.0, -2.0);
  ASSERT_TRUE(convex.converged);
  ASSERT_NEAR(convex.d[0], 1.0, 1e-8);
  const QpSolution solution = Solve(-1.0, 0.2);
  ASSERT_TRUE(solution.converged);
  EXPECT_EQ(solution.regularization, 0.0);
  EXPECT_NEAR(solution.d[0], 1.0, 1e-8);
  EXPECT_NEAR(solution.y[0], 0.8, 1e-7);
}

// Without a held row every slack starts kBoundPush inside its bounds, the
// row's barrier term is weak, and the first iterate's convexification must
// cover most of h = -1 (the row adds 0.2 there).
TEST_F(HeldRowQp, WithoutAHeldRowTheFirstIterateConvexifies) {
  const QpSolution solution = Solve(-1.0, 0.2);
  ASSERT_TRUE(solution.converged);
  EXPECT_GT(solution.regularization, 0.8);
}

}  // namespace
}  // namespace walkopt
