// The dense QP of the shortcut's block solves, min 1/2 x'Qx + q'x over
// x >= 0, against the KKT point found by enumerating every free set.
#include "nonnegative_qp.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>
#include <vector>

namespace walkopt {
namespace {

// The minimizer by brute force: the free set whose unconstrained
// minimizer is nonnegative and whose other variables have no descent.
Eigen::VectorXd Enumerate(const Eigen::MatrixXd& q_matrix,
                          const Eigen::VectorXd& q) {
  const int n = q.size();
  for (int mask = 0; mask < (1 << n); ++mask) {
    std::vector<int> set;
    for (int j = 0; j < n; ++j) {
      if (mask & (1 << j)) set.push_back(j);
    }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    if (!set.empty()) {
      const Eigen::VectorXd minimizer =
          q_matrix(set, set).ldlt().solve(-q(set));
      x(set) = minimizer;
    }
    const Eigen::VectorXd gradient = q_matrix * x + q;
    bool kkt = true;
    for (int j = 0; j < n; ++j) {
      const bool free = mask & (1 << j);
      kkt = kkt && (free ? x(j) >= 0.0 : gradient(j) >= -1e-12);
    }
    if (kkt) return x;
  }
  ADD_FAILURE() << "no KKT point";
  return Eigen::VectorXd::Zero(n);
}

TEST(NonnegativeQpTest, MatchesTheEnumeratedKktPoint) {
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  int bounds_active = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 7;
    Eigen::MatrixXd a(n + 2, n);
    for (int i = 0; i < a.size(); ++i) a.data()[i] = normal(random);
    // Nearly singular Q on some trials, as on the block's dependent rows.
    const double floor = trial % 3 == 0 ? 1e-8 : 1e-1;
    const Eigen::MatrixXd q_matrix =
        a.transpose() * a + floor * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd q(n);
    for (int j = 0; j < n; ++j) q(j) = normal(random);

    const Eigen::VectorXd x = MinimizeOverNonnegative(q_matrix, q);
    const Eigen::VectorXd expected = Enumerate(q_matrix, q);
    const double scale = 1.0 + expected.lpNorm<Eigen::Infinity>();
    for (int j = 0; j < n; ++j) {
      EXPECT_GE(x(j), 0.0) << "trial " << trial;
      EXPECT_NEAR(x(j), expected(j), 1e-6 * scale) << "trial " << trial;
      bounds_active += expected(j) == 0.0;
    }
  }
  EXPECT_GT(bounds_active, 20);  // the bounds matter in the battery
}

TEST(NonnegativeQpTest, UnconstrainedMinimizerWhenItIsNonnegative) {
  Eigen::MatrixXd q_matrix(2, 2);
  q_matrix << 2.0, 0.5, 0.5, 1.0;
  const Eigen::VectorXd x =
      MinimizeOverNonnegative(q_matrix, Eigen::Vector2d(-1.0, -1.0));
  const Eigen::VectorXd expected =
      q_matrix.ldlt().solve(Eigen::Vector2d(1.0, 1.0));
  ASSERT_GT(expected.minCoeff(), 0.0);
  EXPECT_NEAR((x - expected).norm(), 0.0, 1e-14);
  EXPECT_EQ(MinimizeOverNonnegative(q_matrix, Eigen::Vector2d(1.0, 2.0)),
            Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace walkopt
