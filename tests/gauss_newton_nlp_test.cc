// GaussNewtonNlp: the Gauss-Newton Hessian sigma J_r' J_r + sum y_i Hess c_i
// against an independent reference built from central differences of the
// residuals and of the constraint Jacobian, on every least-squares problem
// of the shared collection, and its input checks.
#include "gauss_newton_nlp.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "finite_difference.h"
#include "hock_schittkowski.h"

namespace walkopt {
namespace {

Eigen::MatrixXd DenseSymmetric(const std::vector<int>& rows,
                               const std::vector<int>& cols,
                               const std::vector<double>& values, int n) {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (size_t k = 0; k < values.size(); ++k) {
    dense(rows[k], cols[k]) += values[k];
    if (rows[k] != cols[k]) dense(cols[k], rows[k]) += values[k];
  }
  return dense;
}

class GaussNewtonNlpTest : public ::testing::TestWithParam<hs::TestProblem> {};

TEST_P(GaussNewtonNlpTest, HessianIsJacobianProductPlusConstraintCurvature) {
  const hs::TestProblem& problem = GetParam();
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  std::unique_ptr<AutoDiffNlp> reference = problem.make();
  GaussNewtonNlp gauss_newton(nlp.get());
  std::string error;
  ASSERT_TRUE(gauss_newton.Initialize(&error)) << error;
  const int n = nlp->num_variables(), m = nlp->num_constraints();
  const int k = nlp->num_residuals();
  EXPECT_TRUE(gauss_newton.has_hessian());

  const int nnz = gauss_newton.num_hessian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  gauss_newton.GetHessianStructure(rows.data(), cols.data());
  std::set<std::pair<int, int>> seen;
  for (int e = 0; e < nnz; ++e) {
    ASSERT_GE(cols[e], 0);
    ASSERT_LT(rows[e], n);
    ASSERT_GE(rows[e], cols[e]) << "not lower triangular";
    EXPECT_TRUE(seen.insert({rows[e], cols[e]}).second) << "duplicate";
  }

  const int nnz_j = nlp->num_jacobian_nonzeros();
  std::vector<int> j_rows(nnz_j), j_cols(nnz_j);
  nlp->GetJacobianStructure(j_rows.data(), j_cols.data());
  std::mt19937 rng(20240503);
  std::uniform_real_distribution<double> offset(-0.5, 0.5), weight(-2.0, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Eigen::VectorXd x(n);
    nlp->GetStartingPoint(x.data());
    for (int j = 0; j < n; ++j) x[j] += offset(rng);
    const double sigma = weight(rng);
    std::vector<double> y(m);
    for (double& v : y) v = weight(rng);

    std::vector<double> values(nnz);
    ASSERT_TRUE(
        gauss_newton.EvalHessian(x.data(), sigma, y.data(), values.data()));
    const Eigen::MatrixXd actual = DenseSymmetric(rows, cols, values, n);

    const Eigen::MatrixXd jr = numdiff::CentralDifferenceJacobian(
        [&](const Eigen::VectorXd& z) {
          Eigen::VectorXd r(k);
          EXPECT_TRUE(reference->EvalResiduals(z.data(), r.data()));
          return r;
        },
        x);
    Eigen::MatrixXd expected = sigma * jr.transpose() * jr;
    if (m > 0) {
      std::vector<double> jacobian(nnz_j);
      expected += numdiff::RichardsonDifferenceJacobian(
          [&](const Eigen::VectorXd& z) {
            Eigen::VectorXd jty = Eigen::VectorXd::Zero(n);
            EXPECT_TRUE(reference->EvalJacobian(z.data(), jacobian.data()));
            for (int e = 0; e < nnz_j; ++e) {
              jty[j_cols[e]] += y[j_rows[e]] * jacobian[e];
            }
            return jty;
          },
          x);
    }
    EXPECT_LE(numdiff::RowRelativeError(actual, expected, 1.0), 1e-7)
        << "actual\n"
        << actual << "\nexpected\n"
        << expected;
  }
}

INSTANTIATE_TEST_SUITE_P(LeastSquares, GaussNewtonNlpTest,
                         ::testing::ValuesIn(hs::LeastSquaresProblems()),
                         hs::TestProblemName());

TEST(GaussNewtonNlp, AnNlpWithoutResidualsIsRejected) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  GaussNewtonNlp gauss_newton(nlp.get());
  std::string error;
  EXPECT_FALSE(gauss_newton.Initialize(&error));
  EXPECT_NE(error.find("gauss_newton"), std::string::npos) << error;
  EXPECT_NE(error.find("exact or quasi_newton"), std::string::npos) << error;
}

TEST(GaussNewtonNlp, ResidualsAreCheckedAgainstTheObjective) {
  for (const hs::TestProblem& problem : hs::LeastSquaresProblems()) {
    std::unique_ptr<AutoDiffNlp> nlp = problem.make();
    GaussNewtonNlp gauss_newton(nlp.get());
    std::string error;
    ASSERT_TRUE(gauss_newton.Initialize(&error)) << error;
    std::vector<double> x(nlp->num_variables());
    nlp->GetStartingPoint(x.data());
    EXPECT_TRUE(gauss_newton.CheckResiduals(x.data(), &error))
        << problem.name << ": " << error;
  }
}

}  // namespace
}  // namespace walkopt
