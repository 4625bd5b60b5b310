// The SQP's KKT system: the inertia correction on matrices whose least
// working delta_w is known in closed form, on both backends.
#include "sqp_kkt_system.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace walkopt {
namespace {

// [H + delta_w I, J'; J, -delta_c] with H = diag(h) and one row J = e_2:
// the inertia is (n, m, 0) exactly when every h_j + delta_w > 0 for j
// off the row's variable (index 1), since J fixes that one.
class InertiaCorrectionTest : public ::testing::TestWithParam<KktBackend> {
 protected:
  // The delta_w Factorize settles on for H = diag(h).
  double Correct(const std::vector<double>& h, int decreases,
                 double initial_delta_w = 0.0) {
    const int n = static_cast<int>(h.size());
    std::vector<int> diagonal;
    for (int j = 0; j < n; ++j) diagonal.push_back(j);
    KktRegularization regularization;
    regularization.decreases = decreases;
    std::string error;
    EXPECT_TRUE(kkt_.Initialize(n, 1, diagonal, diagonal, {0}, {1},
                                regularization, GetParam(), &error))
        << error;
    EXPECT_TRUE(kkt_.Factorize(ValuesOf(h), initial_delta_w)) << kkt_.error();
    return kkt_.hessian_regularization();
  }

  SqpKktSystem::Values ValuesOf(const std::vector<double>& h) const {
    SqpKktSystem::Values values;
    values.hessian = h.data();
    values.jacobian = jacobian_.data();
    return values;
  }

  const std::vector<double> jacobian_ = {1.0};
  SqpKktSystem kkt_;
};

// H = diag(-3, -50, 2): the row fixes the second variable, so the least
// delta_w that works is 3 (the first's curvature), not 50.
const std::vector<double> kIndefinite = {-3.0, -50.0, 2.0};

TEST_P(InertiaCorrectionTest, GrowthAloneOvershootsTheLeastDeltaW) {
  // 1e-4, 1e-2, 1, then 100 works.
  EXPECT_NEAR(Correct(kIndefinite, 0), 100.0, 1e-10);
  EXPECT_EQ(kkt_.num_factorizations(), 5);
}

TEST_P(InertiaCorrectionTest, DecreasesReachWithinAQuarterOfTheLeast) {
  // From 100: 25 and 6.25 work, 1.5625 does not, and the backend goes back
  // to the factorization at 6.25 without a fourth.
  const double delta_w = Correct(kIndefinite, 8);
  EXPECT_NEAR(delta_w, 6.25, 1e-12);
  EXPECT_EQ(kkt_.num_factorizations(), 5 + 3);
  // The factorization kept is the one at that delta_w: a solve with it
  // satisfies the regularized system.
  const std::vector<double> rhs = {1.0, 2.0, 3.0, 4.0};
  std::vector<double> x(4);
  ASSERT_TRUE(kkt_.Solve(rhs.data(), x.data())) << kkt_.error();
  const double delta_c = KktRegularization().constraint;
  EXPECT_NEAR((-3.0 + delta_w) * x[0], 1.0, 1e-12);
  EXPECT_NEAR((-50.0 + delta_w) * x[1] + x[3], 2.0, 1e-9);
  EXPECT_NEAR((2.0 + delta_w) * x[2], 3.0, 1e-12);
  EXPECT_NEAR(x[1] - delta_c * x[3], 4.0, 1e-9);
}

TEST_P(InertiaCorrectionTest, DecreasesStopAtTheCallersDeltaW) {
  // The caller's 2 fails; growth gives 16, a quarter of it 4 works, and a
  // quarter of that lies below the 2 that failed: not tried.
  EXPECT_NEAR(Correct(kIndefinite, 8, 2.0), 4.0, 1e-12);
  EXPECT_EQ(kkt_.num_factorizations(), 3);
}

TEST_P(InertiaCorrectionTest, DecreasesStopAboveTheLastValueThatFailed) {
  // The second system starts from a third of 6.25: 2.083 fails, 16.67
  // works, its quarter 4.167 works, and the next quarter, 1.04, lies below
  // the 2.083 that failed: not factorized.
  Correct(kIndefinite, 8);
  const int before = kkt_.num_factorizations();
  ASSERT_TRUE(kkt_.Factorize(ValuesOf(kIndefinite))) << kkt_.error();
  EXPECT_NEAR(kkt_.hessian_regularization(), 6.25 / 3.0 * 8.0 / 4.0, 1e-12);
  EXPECT_EQ(kkt_.num_factorizations() - before, 4);
}

TEST_P(InertiaCorrectionTest, DecreasesStopAtTheirCount) {
  EXPECT_NEAR(Correct(kIndefinite, 1), 25.0, 1e-10);
  EXPECT_EQ(kkt_.num_factorizations(), 6);
}

TEST_P(InertiaCorrectionTest, ConvexOnTheNullSpaceNeedsNone) {
  EXPECT_EQ(Correct({1.0, -50.0, 2.0}, 8), 0.0);
  EXPECT_EQ(kkt_.num_factorizations(), 1);
}

// An interior point's systems share the blocks and change the diagonals
// (same_blocks): the factorization kept, found by inertia corrections on
// the diagonal path, is the full assembly's at the same delta_w, to the
// bit. The Hessian has three triplets on one diagonal entry (whose sum
// depends on its order), a variable is fixed and a row dropped.
TEST_P(InertiaCorrectionTest, SameBlocksGiveTheFullAssemblysResult) {
  const int n = 4, m = 2;
  const std::vector<int> h_rows = {0, 1, 1, 2, 3, 3, 2, 2},
                         h_cols = {0, 0, 1, 2, 3, 1, 2, 2};
  // In triplet order the three on (2, 2) sum to 1; in reverse, to 0.
  const std::vector<double> h = {-2.3, 0.51, 3.07, 1e16, 2.2, 0.25, -1e16, 1.0};
  const std::vector<int> j_rows = {0, 0, 1, 1}, j_cols = {0, 2, 1, 3};
  const std::vector<double> jac = {1.0, -1.0, 2.0, 0.5};
  const std::vector<char> fixed = {0, 0, 0, 1}, dropped = {0, 1};
  std::string error;
  ASSERT_TRUE(kkt_.Initialize(n, m, h_rows, h_cols, j_rows, j_cols,
                              KktRegularization(), GetParam(), &error));
  SqpKktSystem::Values values;
  values.hessian = h.data();
  values.jacobian = jac.data();
  values.fixed = fixed.data();
  values.dropped = dropped.data();
  std::vector<double> sigma = {0.1, 0.2, 0.3, 0.4}, d = {1e-3, 2e-3};
  values.primal_diagonal = sigma.data();
  values.dual_diagonal = d.data();
  ASSERT_TRUE(kkt_.Factorize(values)) << kkt_.error();
  const std::vector<double> rhs = {1.0, -2.0, 3.0, 0.5, 4.0, -1.0};
  int corrections = 0;
  for (double scale : {0.5, 4.0, 1e-3}) {
    for (double& v : sigma) v *= scale;
    for (double& v : d) v *= scale;
    values.same_blocks = true;
    const int before = kkt_.num_factorizations();
    ASSERT_TRUE(kkt_.Factorize(values, 1e-3)) << kkt_.error();
    corrections += kkt_.num_factorizations() - before - 1;
    // The reference assembles everything, once, at the delta_w found.
    SqpKktSystem reference;
    ASSERT_TRUE(reference.Initialize(n, m, h_rows, h_cols, j_rows, j_cols,
                                     KktRegularization(), GetParam(), &error));
    values.same_blocks = false;
    ASSERT_TRUE(reference.Factorize(values, kkt_.hessian_regularization()))
        << reference.error();
    ASSERT_EQ(reference.num_factorizations(), 1);
    std::vector<double> x(n + m), x_reference(n + m);
    ASSERT_TRUE(kkt_.Solve(rhs.data(), x.data())) << kkt_.error();
    ASSERT_TRUE(reference.Solve(rhs.data(), x_reference.data()));
    EXPECT_EQ(x, x_reference);
  }
  EXPECT_GT(corrections, 0);  // the diagonal path's trials were exercised
}

INSTANTIATE_TEST_SUITE_P(Backends, InertiaCorrectionTest,
                         ::testing::Values(KktBackend::kCholmod,
                                           KktBackend::kDense),
                         [](const ::testing::TestParamInfo<KktBackend>& info) {
                           return info.param == KktBackend::kCholmod ? "Cholmod"
                                                                     : "Dense";
                         });

}  // namespace
}  // namespace walkopt
