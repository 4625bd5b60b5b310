// AutoDiffNlp: derivatives of every problem of the shared test collection
// against central finite differences, the fixed sparsity patterns, linear
// blocks against the same functors as ordinary blocks, the building errors,
// evaluation failures and the evaluation cache.
#include "walkopt/autodiff_nlp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hock_schittkowski.h"
#include "walking_step_functors.h"
#include "walkopt/cubic_bspline.h"
#include "walkopt/planar_model.h"

namespace walkopt {
namespace {

using Matrix = std::vector<std::vector<double>>;

double kInfinity() { return std::numeric_limits<double>::infinity(); }

auto Identity() {
  return [](const auto* u, auto* y) {
    y[0] = u[0];
    return true;
  };
}

Matrix Zeros(int rows, int cols) {
  return Matrix(rows, std::vector<double>(cols, 0.0));
}

// Central differences of a vector function with `m` outputs; column j is
// d/dx_j. The step is scaled with |x_j| so that rounding and truncation
// errors stay near 1e-10 relative.
template <class Function>
Matrix CentralDifferences(Function function, std::vector<double> x, int m) {
  const int n = static_cast<int>(x.size());
  Matrix result = Zeros(m, n);
  std::vector<double> plus(m), minus(m);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-5 * std::max(1.0, std::abs(x[j]));
    const double saved = x[j];
    x[j] = saved + h;
    EXPECT_TRUE(function(x.data(), plus.data()));
    x[j] = saved - h;
    EXPECT_TRUE(function(x.data(), minus.data()));
    x[j] = saved;
    for (int i = 0; i < m; ++i) result[i][j] = (plus[i] - minus[i]) / (2 * h);
  }
  return result;
}

void ExpectMatricesNear(const Matrix& actual, const Matrix& expected,
                        double tolerance, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (size_t i = 0; i < actual.size(); ++i) {
    for (size_t j = 0; j < actual[i].size(); ++j) {
      EXPECT_NEAR(actual[i][j], expected[i][j],
                  tolerance * std::max(1.0, std::abs(expected[i][j])))
          << what << " entry (" << i << ", " << j << ")";
    }
  }
}

// Both triplet patterns, checked for range, triangle and duplicates.
struct Patterns {
  std::vector<int> jacobian_rows, jacobian_cols, hessian_rows, hessian_cols;
};

Patterns GetCheckedPatterns(const Nlp& nlp) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  Patterns p;
  p.jacobian_rows.resize(nlp.num_jacobian_nonzeros());
  p.jacobian_cols.resize(nlp.num_jacobian_nonzeros());
  nlp.GetJacobianStructure(p.jacobian_rows.data(), p.jacobian_cols.data());
  p.hessian_rows.resize(nlp.num_hessian_nonzeros());
  p.hessian_cols.resize(nlp.num_hessian_nonzeros());
  nlp.GetHessianStructure(p.hessian_rows.data(), p.hessian_cols.data());

  std::set<std::pair<int, int>> seen;
  for (size_t k = 0; k < p.jacobian_rows.size(); ++k) {
    EXPECT_GE(p.jacobian_rows[k], 0);
    EXPECT_LT(p.jacobian_rows[k], m);
    EXPECT_GE(p.jacobian_cols[k], 0);
    EXPECT_LT(p.jacobian_cols[k], n);
    EXPECT_TRUE(seen.insert({p.jacobian_rows[k], p.jacobian_cols[k]}).second)
        << "duplicate Jacobian entry (" << p.jacobian_rows[k] << ", "
        << p.jacobian_cols[k] << ")";
  }
  seen.clear();
  for (size_t k = 0; k < p.hessian_rows.size(); ++k) {
    EXPECT_GE(p.hessian_cols[k], 0);
    EXPECT_LT(p.hessian_rows[k], n);
    EXPECT_GE(p.hessian_rows[k], p.hessian_cols[k]) << "not lower triangular";
    EXPECT_TRUE(seen.insert({p.hessian_rows[k], p.hessian_cols[k]}).second)
        << "duplicate Hessian entry (" << p.hessian_rows[k] << ", "
        << p.hessian_cols[k] << ")";
  }
  return p;
}

Matrix Densify(const std::vector<int>& rows, const std::vector<int>& cols,
               const std::vector<double>& values, int num_rows, int num_cols,
               bool symmetric) {
  Matrix dense = Zeros(num_rows, num_cols);
  for (size_t k = 0; k < values.size(); ++k) {
    dense[rows[k]][cols[k]] += values[k];
    if (symmetric && rows[k] != cols[k]) dense[cols[k]][rows[k]] += values[k];
  }
  return dense;
}

// The Hessian of the Lagrangian sigma f + y'c by central differences of its
// gradient sigma grad f + J' y, from `nlp`'s own gradient and Jacobian.
Matrix LagrangianHessianByDifferences(Nlp* nlp, const Patterns& p, double sigma,
                                      const std::vector<double>& y,
                                      const std::vector<double>& x) {
  const int n = nlp->num_variables();
  std::vector<double> values(p.jacobian_rows.size());
  return CentralDifferences(
      [&](const double* z, double* lagrangian_gradient) {
        if (!nlp->EvalGradient(z, lagrangian_gradient) ||
            !nlp->EvalJacobian(z, values.data())) {
          return false;
        }
        for (int i = 0; i < n; ++i) lagrangian_gradient[i] *= sigma;
        for (size_t k = 0; k < values.size(); ++k) {
          lagrangian_gradient[p.jacobian_cols[k]] +=
              y[p.jacobian_rows[k]] * values[k];
        }
        return true;
      },
      x, n);
}

// Values written into a buffer one entry longer than the pattern: the last
// entry must stay untouched, so the evaluation writes exactly nnz values.
constexpr double kSentinel = -12345.678;

// A random point near the standard start, inside every problem's domain
// (nan_objective needs x1 > 0; its start is 3).
std::vector<double> RandomPointNearStart(const Nlp& nlp, std::mt19937* rng) {
  std::vector<double> x(nlp.num_variables());
  nlp.GetStartingPoint(x.data());
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  for (double& value : x) value += offset(*rng);
  return x;
}

class CollectionDerivativeTest
    : public ::testing::TestWithParam<hs::TestProblem> {};

TEST_P(CollectionDerivativeTest, MatchFiniteDifferencesAtRandomPoints) {
  const hs::TestProblem& problem = GetParam();
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  // An independent instance for the finite differences, so that the cache of
  // the one under test plays no part in the reference values.
  std::unique_ptr<AutoDiffNlp> reference = problem.make();
  const int n = nlp->num_variables(), m = nlp->num_constraints();
  const Patterns p = GetCheckedPatterns(*nlp);
  const int nnz_j = static_cast<int>(p.jacobian_rows.size());
  const int nnz_h = static_cast<int>(p.hessian_rows.size());

  std::mt19937 rng(20240501);
  std::uniform_real_distribution<double> weight(-2.0, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::vector<double> x = RandomPointNearStart(*nlp, &rng);

    // Gradient against differences of f.
    std::vector<double> gradient(n);
    ASSERT_TRUE(nlp->EvalGradient(x.data(), gradient.data()));
    const Matrix fd_gradient = CentralDifferences(
        [&](const double* z, double* f) {
          return reference->EvalObjective(z, f);
        },
        x, 1);
    ExpectMatricesNear({gradient}, fd_gradient, 1e-6, "gradient");

    // Jacobian against differences of c; a dense comparison, so an entry
    // missing from the pattern shows as a mismatch.
    std::vector<double> jacobian(nnz_j + 1, kSentinel);
    ASSERT_TRUE(nlp->EvalJacobian(x.data(), jacobian.data()));
    EXPECT_EQ(jacobian[nnz_j], kSentinel);
    jacobian.pop_back();
    if (m > 0) {
      const Matrix fd_jacobian = CentralDifferences(
          [&](const double* z, double* c) {
            return reference->EvalConstraints(z, c);
          },
          x, m);
      ExpectMatricesNear(
          Densify(p.jacobian_rows, p.jacobian_cols, jacobian, m, n, false),
          fd_jacobian, 1e-6, "Jacobian");
    }

    // Hessian of the Lagrangian against differences of its gradient
    // sigma grad f + J' y (itself checked above).
    const double sigma = weight(rng);
    std::vector<double> y(m);
    for (double& value : y) value = weight(rng);
    std::vector<double> hessian(nnz_h + 1, kSentinel);
    ASSERT_TRUE(nlp->EvalHessian(x.data(), sigma, y.data(), hessian.data()));
    EXPECT_EQ(hessian[nnz_h], kSentinel);
    hessian.pop_back();
    const Matrix fd_hessian =
        LagrangianHessianByDifferences(reference.get(), p, sigma, y, x);
    ExpectMatricesNear(
        Densify(p.hessian_rows, p.hessian_cols, hessian, n, n, true),
        fd_hessian, 1e-5, "Hessian of the Lagrangian");

    // The values the derivative evaluations cached agree with fresh ones.
    double f = 0.0, f_reference = 0.0;
    std::vector<double> c(m), c_reference(m);
    ASSERT_TRUE(nlp->EvalObjective(x.data(), &f));
    ASSERT_TRUE(reference->EvalObjective(x.data(), &f_reference));
    EXPECT_DOUBLE_EQ(f, f_reference);
    ASSERT_TRUE(nlp->EvalConstraints(x.data(), c.data()));
    ASSERT_TRUE(reference->EvalConstraints(x.data(), c_reference.data()));
    for (int i = 0; i < m; ++i) EXPECT_DOUBLE_EQ(c[i], c_reference[i]);
  }
}

TEST_P(CollectionDerivativeTest, ProblemDataIsConsistent) {
  const hs::TestProblem& problem = GetParam();
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  const int n = nlp->num_variables(), m = nlp->num_constraints();
  EXPECT_GT(n, 0);
  EXPECT_FALSE(problem.note.empty());
  std::vector<double> xl(n), xu(n), cl(m), cu(m);
  nlp->GetBounds(xl.data(), xu.data(), cl.data(), cu.data());
  for (int j = 0; j < n; ++j) EXPECT_LE(xl[j], xu[j]);
  for (int i = 0; i < m; ++i) EXPECT_LE(cl[i], cu[i]);
  if (problem.outcome == hs::Outcome::kUnbounded) return;
  // The published optimum is feasible and has the published objective.
  ASSERT_EQ(static_cast<int>(problem.x_star.size()), n);
  if (problem.outcome == hs::Outcome::kOptimum) {
    double f = 0.0;
    ASSERT_TRUE(nlp->EvalObjective(problem.x_star.data(), &f));
    EXPECT_NEAR(f, problem.f_star, 1e-6 * std::max(1.0, std::abs(f)));
    std::vector<double> c(m);
    ASSERT_TRUE(nlp->EvalConstraints(problem.x_star.data(), c.data()));
    for (int i = 0; i < m; ++i) {
      EXPECT_GE(c[i], cl[i] - 1e-5) << "row " << i;
      EXPECT_LE(c[i], cu[i] + 1e-5) << "row " << i;
    }
    for (int j = 0; j < n; ++j) {
      EXPECT_GE(problem.x_star[j], xl[j]);
      EXPECT_LE(problem.x_star[j], xu[j]);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllProblems, CollectionDerivativeTest,
                         ::testing::ValuesIn(hs::AllProblems()),
                         hs::TestProblemName());
// Residual terms: f = 1/2 ||r||^2, its gradient and exact Hessian.
INSTANTIATE_TEST_SUITE_P(LeastSquares, CollectionDerivativeTest,
                         ::testing::ValuesIn(hs::LeastSquaresProblems()),
                         hs::TestProblemName());

// The declared residuals: r against f, the residual Jacobian against
// differences of r, in a fixed pattern.
class ResidualTest : public ::testing::TestWithParam<hs::TestProblem> {};

TEST_P(ResidualTest, ResidualsAndTheirJacobianMatchTheObjective) {
  const hs::TestProblem& problem = GetParam();
  std::unique_ptr<AutoDiffNlp> nlp = problem.make();
  std::unique_ptr<AutoDiffNlp> reference = problem.make();
  ASSERT_TRUE(nlp->has_residuals());
  EXPECT_GT(nlp->num_residual_terms(), 0);
  const int n = nlp->num_variables(), k = nlp->num_residuals();
  ASSERT_GT(k, 0);
  const int nnz = nlp->num_residual_jacobian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  nlp->GetResidualJacobianStructure(rows.data(), cols.data());
  std::set<std::pair<int, int>> seen;
  for (int e = 0; e < nnz; ++e) {
    ASSERT_GE(rows[e], 0);
    ASSERT_LT(rows[e], k);
    ASSERT_GE(cols[e], 0);
    ASSERT_LT(cols[e], n);
    EXPECT_TRUE(seen.insert({rows[e], cols[e]}).second) << "duplicate";
  }
  std::mt19937 rng(20240502);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::vector<double> x = RandomPointNearStart(*nlp, &rng);
    std::vector<double> r(k + 1, kSentinel);
    ASSERT_TRUE(nlp->EvalResiduals(x.data(), r.data()));
    EXPECT_EQ(r[k], kSentinel);
    r.pop_back();
    double f = 0.0, half_rr = 0.0;
    ASSERT_TRUE(reference->EvalObjective(x.data(), &f));
    for (double v : r) half_rr += 0.5 * v * v;
    EXPECT_NEAR(f, half_rr, 1e-12 * std::max(1.0, std::abs(f)));

    std::vector<double> values(nnz + 1, kSentinel);
    ASSERT_TRUE(nlp->EvalResidualJacobian(x.data(), values.data()));
    EXPECT_EQ(values[nnz], kSentinel);
    values.pop_back();
    const Matrix fd = CentralDifferences(
        [&](const double* z, double* out) {
          return reference->EvalResiduals(z, out);
        },
        x, k);
    ExpectMatricesNear(Densify(rows, cols, values, k, n, false), fd, 1e-6,
                       "residual Jacobian");
    // The residuals cached by the Jacobian evaluation are the fresh ones.
    std::vector<double> again(k), fresh(k);
    ASSERT_TRUE(nlp->EvalResiduals(x.data(), again.data()));
    ASSERT_TRUE(reference->EvalResiduals(x.data(), fresh.data()));
    for (int i = 0; i < k; ++i) EXPECT_DOUBLE_EQ(again[i], fresh[i]);
  }
}

INSTANTIATE_TEST_SUITE_P(LeastSquares, ResidualTest,
                         ::testing::ValuesIn(hs::LeastSquaresProblems()),
                         hs::TestProblemName());

TEST(AutoDiffNlpTest, ResidualsAreDeclaredOnlyWithoutOtherObjectiveTerms) {
  AutoDiffNlp plain;
  plain.AddVariables(1, -kInfinity(), kInfinity(), 0.0);
  plain.AddObjectiveTerm<1>(Identity(), {0});
  EXPECT_FALSE(plain.has_residuals());

  // A residual term (x1) and a term of two residuals (x0 x1, x0).
  auto product_and_first = [](const auto* u, auto* r) {
    r[0] = u[0] * u[1];
    r[1] = u[0];
    return true;
  };
  AutoDiffNlp residuals;
  residuals.AddVariables(2, -kInfinity(), kInfinity(), 3.0);
  const int first = residuals.AddResidualTerm<1, 1>(Identity(), {1});
  const int second = residuals.AddResidualTerm<2, 2>(product_and_first, {0, 1});
  EXPECT_EQ(first, 0);
  EXPECT_EQ(second, 1);
  EXPECT_TRUE((residuals.has_residuals()));
  EXPECT_EQ(residuals.num_residuals(), 3);
  EXPECT_EQ(residuals.num_residual_terms(), 2);
  EXPECT_THROW((residuals.AddResidualTerm<1, 1>(Identity(), {2})),
               std::invalid_argument);
  const std::vector<double> x = {2.0, 3.0};
  std::vector<double> r(3);
  ASSERT_TRUE(residuals.EvalResiduals(x.data(), r.data()));
  EXPECT_EQ(r, (std::vector<double>{3.0, 6.0, 2.0}));
  double f = 0.0;
  ASSERT_TRUE(residuals.EvalObjective(x.data(), &f));
  EXPECT_DOUBLE_EQ(f, 0.5 * (9.0 + 36.0 + 4.0));
  EXPECT_THROW((residuals.AddResidualTerm<1, 1>(Identity(), {0})),
               std::logic_error);

  // One ordinary term makes the objective no longer a sum of squares.
  AutoDiffNlp mixed;
  mixed.AddVariables(2, -kInfinity(), kInfinity(), 3.0);
  mixed.AddResidualTerm<2, 2>(product_and_first, {0, 1});
  mixed.AddObjectiveTerm<1>(Identity(), {0});
  EXPECT_FALSE(mixed.has_residuals());
  ASSERT_TRUE(mixed.EvalObjective(x.data(), &f));
  EXPECT_DOUBLE_EQ(f, 0.5 * (36.0 + 4.0) + 2.0);
}

// ---- Assembly details
// --------------------------------------------------------

// u0 * u1 * u1 over inputs {v, v} is v^3.
TEST(AutoDiffNlpTest, RepeatedInputsInABlockAreOneVariable) {
  AutoDiffNlp nlp;
  const int v = nlp.AddVariables(1, -10.0, 10.0, 2.0, "v");
  nlp.AddObjectiveTerm<3>(
      [](const auto* u, auto* f) {
        f[0] = u[0] * u[1] * u[2];
        return true;
      },
      {v, v, v});
  nlp.AddConstraintBlock<2, 1>("square",
                               [](const auto* u, auto* c) {
                                 c[0] = u[0] * u[1];
                                 return true;
                               },
                               {v, v}, {0.0}, {5.0});
  ASSERT_EQ(nlp.num_jacobian_nonzeros(), 1);
  ASSERT_EQ(nlp.num_hessian_nonzeros(), 1);
  const double x = 1.5, y = 0.7, sigma = 0.3;
  double gradient = 0.0, jacobian = 0.0, hessian = 0.0;
  ASSERT_TRUE(nlp.EvalGradient(&x, &gradient));
  ASSERT_TRUE(nlp.EvalJacobian(&x, &jacobian));
  ASSERT_TRUE(nlp.EvalHessian(&x, sigma, &y, &hessian));
  EXPECT_DOUBLE_EQ(gradient, 3 * x * x);
  EXPECT_DOUBLE_EQ(jacobian, 2 * x);
  EXPECT_DOUBLE_EQ(hessian, sigma * 6 * x + y * 2);
}

// The walking problem's block size: 40 inputs, 15 outputs, coupled
// nonlinearly, every input in every output.
struct WideBlock {
  template <class T>
  bool operator()(const T* u, T* y) const {
    using std::cos;
    using std::sin;
    for (int r = 0; r < 15; ++r) {
      T sum = Constant<T>(0.0);
      for (int k = 0; k < 40; ++k) {
        sum += Constant<T>(0.01 * (r + 1)) * sin(u[k]) * u[(k + r + 1) % 40];
      }
      y[r] = sum + cos(u[r] * u[r + 20]);
    }
    return true;
  }
};

TEST(AutoDiffNlpTest, WideBlockMatchesFiniteDifferences) {
  AutoDiffNlp nlp;
  nlp.AddVariables(45, -kInfinity(), kInfinity(), 0.0, "x");
  std::vector<int> inputs(40);
  for (int k = 0; k < 40; ++k) inputs[k] = (7 * k + 3) % 45;  // scattered
  nlp.AddConstraintBlock<40, 15>("wide", WideBlock(), inputs,
                                 std::vector<double>(15, 0.0),
                                 std::vector<double>(15, 0.0));
  AutoDiffNlp reference;
  reference.AddVariables(45, -kInfinity(), kInfinity(), 0.0, "x");
  reference.AddConstraintBlock<40, 15>("wide", WideBlock(), inputs,
                                       std::vector<double>(15, 0.0),
                                       std::vector<double>(15, 0.0));
  const Patterns p = GetCheckedPatterns(nlp);
  EXPECT_EQ(p.jacobian_rows.size(), 15u * 40u);
  EXPECT_EQ(p.hessian_rows.size(), 40u * 41u / 2u);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> x(45), y(15);
  for (double& value : x) value = uniform(rng);
  for (double& value : y) value = uniform(rng);

  std::vector<double> jacobian(p.jacobian_rows.size());
  ASSERT_TRUE(nlp.EvalJacobian(x.data(), jacobian.data()));
  ExpectMatricesNear(
      Densify(p.jacobian_rows, p.jacobian_cols, jacobian, 15, 45, false),
      CentralDifferences(
          [&](const double* z, double* c) {
            return reference.EvalConstraints(z, c);
          },
          x, 15),
      1e-6, "Jacobian");

  std::vector<double> hessian(p.hessian_rows.size()), values(jacobian.size());
  ASSERT_TRUE(nlp.EvalHessian(x.data(), 1.0, y.data(), hessian.data()));
  ExpectMatricesNear(
      Densify(p.hessian_rows, p.hessian_cols, hessian, 45, 45, true),
      CentralDifferences(
          [&](const double* z, double* g) {
            std::fill(g, g + 45, 0.0);
            if (!reference.EvalJacobian(z, values.data())) return false;
            for (size_t k = 0; k < values.size(); ++k) {
              g[p.jacobian_cols[k]] += y[p.jacobian_rows[k]] * values[k];
            }
            return true;
          },
          x, 45),
      1e-5, "Hessian");
}

TEST(AutoDiffNlpTest, HessianEntriesSharedByBlocksAreMerged) {
  AutoDiffNlp nlp;
  nlp.AddVariables(3, -1.0, 1.0, 0.0, "x");
  auto product = [](const auto* u, auto* y) {
    y[0] = u[0] * u[1];
    return true;
  };
  nlp.AddObjectiveTerm<2>(product, {0, 1});
  nlp.AddConstraintBlock<2, 1>("a", product, {1, 0}, {0.0}, {0.0});
  nlp.AddConstraintBlock<2, 1>("b", product, {2, 1}, {0.0}, {0.0});
  // (0,0) (1,0) (1,1) (2,1) (2,2): five slots, (1,0) shared by three blocks.
  const Patterns p = GetCheckedPatterns(nlp);
  EXPECT_EQ(p.hessian_rows.size(), 5u);
  const std::vector<double> x = {0.1, 0.2, 0.3}, y = {2.0, 5.0};
  std::vector<double> hessian(5);
  ASSERT_TRUE(nlp.EvalHessian(x.data(), 0.5, y.data(), hessian.data()));
  const Matrix dense =
      Densify(p.hessian_rows, p.hessian_cols, hessian, 3, 3, true);
  EXPECT_DOUBLE_EQ(dense[1][0], 0.5 + 2.0);
  EXPECT_DOUBLE_EQ(dense[2][1], 5.0);
  EXPECT_DOUBLE_EQ(dense[0][0], 0.0);
}

TEST(AutoDiffNlpTest, ZeroMultipliersAndObjectiveFactorGiveZeroHessian) {
  std::unique_ptr<AutoDiffNlp> nlp = hs::ProblemNamed("hs071").make();
  const int m = nlp->num_constraints();
  std::vector<double> x(4), y(m, 0.0);
  nlp->GetStartingPoint(x.data());
  std::vector<double> hessian(nlp->num_hessian_nonzeros(), 1.0);
  ASSERT_TRUE(nlp->EvalHessian(x.data(), 0.0, y.data(), hessian.data()));
  for (double h : hessian) EXPECT_EQ(h, 0.0);
}

TEST(AutoDiffNlpTest, NamesAndIndices) {
  AutoDiffNlp nlp;
  EXPECT_EQ(nlp.AddVariables(3, 0.0, 1.0, 0.5, "q"), 0);
  EXPECT_EQ(nlp.AddVariables(1, 0.2, 2.0, 1.0, "duration"), 3);
  auto two = [](const auto* u, auto* y) {
    y[0] = u[0];
    y[1] = u[1];
    return true;
  };
  const int first = nlp.AddConstraintBlock<2, 2>("dynamics", two, {0, 1},
                                                 {0.0, 0.0}, {0.0, 0.0});
  const int second = nlp.AddConstraintBlock<2, 2>("friction_cone", two, {2, 3},
                                                  {0.0, 0.0}, {1.0, 1.0});
  const int third = nlp.AddConstraintBlock<2, 2>("dynamics", two, {1, 2},
                                                 {0.0, 0.0}, {0.0, 0.0});
  EXPECT_EQ(first, 0);
  EXPECT_EQ(second, 2);
  EXPECT_EQ(third, 4);
  EXPECT_EQ(nlp.num_variables(), 4);
  EXPECT_EQ(nlp.num_constraints(), 6);
  EXPECT_EQ(nlp.num_constraint_blocks(), 3);
  EXPECT_EQ(nlp.variable_name(0), "q[0]");
  EXPECT_EQ(nlp.variable_name(2), "q[2]");
  EXPECT_EQ(nlp.variable_name(3), "duration");
  EXPECT_EQ(nlp.constraint_family(1), "dynamics");
  EXPECT_EQ(nlp.constraint_family(3), "friction_cone");
  EXPECT_EQ(nlp.constraint_family(5), "dynamics");
  nlp.SetConstraintFamily(3, "friction_slope");
  nlp.SetConstraintFamily(4, "friction_cone");
  EXPECT_EQ(nlp.constraint_family(2), "friction_cone");
  EXPECT_EQ(nlp.constraint_family(3), "friction_slope");
  EXPECT_EQ(nlp.constraint_family(4), "friction_cone");
  EXPECT_EQ(nlp.constraint_family(5), "dynamics");
  EXPECT_THROW(nlp.SetConstraintFamily(6, "x"), std::invalid_argument);
  EXPECT_THROW(nlp.SetConstraintFamily(-1, "x"), std::invalid_argument);

  nlp.SetStartingPoint(3, 0.5);
  nlp.SetVariableBounds(0, -1.0, 1.0);
  std::vector<double> x(4), xl(4), xu(4), cl(6), cu(6);
  nlp.GetStartingPoint(x.data());
  nlp.GetBounds(xl.data(), xu.data(), cl.data(), cu.data());
  EXPECT_EQ(x, (std::vector<double>{0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(xl[0], -1.0);
  EXPECT_EQ(xu[0], 1.0);
  EXPECT_EQ(xl[3], 0.2);
  EXPECT_EQ(cu, (std::vector<double>{0.0, 0.0, 1.0, 1.0, 0.0, 0.0}));
}

// ---- Linear blocks
// -------------------------------------------------------------

// 2 u0 - 3 u1 + u2 / 2 + 1, added over {v, w, v}: a repeated input.
struct AffineWithRepeat {
  template <class T>
  bool operator()(const T* u, T* c) const {
    c[0] = Scale(2.0, u[0]) - Scale(3.0, u[1]) + Scale(0.5, u[2]) +
           Constant<T>(1.0);
    return true;
  }
};

// Nonlinear partners that share variables (and so Hessian slots) with the
// linear blocks.
struct CurvedRow {
  template <class T>
  bool operator()(const T* u, T* c) const {
    using std::sin;
    c[0] = sin(u[0]) * u[1] + u[2] * u[2];
    return true;
  }
};

struct SquaredSum {
  template <class T>
  bool operator()(const T* u, T* f) const {
    f[0] = u[0] * u[0] + u[1] * u[2] + u[3] * u[3] * u[0];
    return true;
  }
};

// The walking problem's linear blocks (its four symmetry blocks of 32
// inputs, joint-angle limits, the elastic penalty) beside nonlinear ones,
// every linear one declared linear or added as an ordinary block.
std::unique_ptr<AutoDiffNlp> LinearMix(bool declare_linear) {
  static const PlanarModel model = PlanarModel::SeedBiped();
  const CubicBSpline spline(9, 0.5);
  walking::NodeContext first, last;
  first.model = last.model = &model;
  spline.Basis(0.0, first.weights[0], first.weights[1], first.weights[2]);
  spline.Basis(0.5, last.weights[0], last.weights[1], last.weights[2]);

  auto nlp = std::make_unique<AutoDiffNlp>();
  nlp->AddVariables(35, -kInfinity(), kInfinity(), 0.1, "x");
  const int slack = nlp->AddVariables(1, 0.0, kInfinity(), 0.2, "slack");
  std::vector<int> boundary(32);
  for (int k = 0; k < 32; ++k) boundary[k] = (3 * k + 2) % 35;  // scattered
  for (int link = 0; link < 4; ++link) {
    const walking::SymmetryConstraints symmetry{first, last, link};
    if (declare_linear) {
      nlp->AddLinearConstraintBlock<32, 2>("symmetry", symmetry, boundary,
                                           {0.0, 0.0}, {0.0, 0.0});
    } else {
      nlp->AddConstraintBlock<32, 2>("symmetry", symmetry, boundary, {0.0, 0.0},
                                     {0.0, 0.0});
    }
  }
  walking::JointAngle angle;
  double rate[4], accel[4];
  spline.Basis(0.2, angle.weights, rate, accel);
  const std::vector<int> joint = {4, 9, 14, 19};
  const std::vector<int> repeat = {33, 34, 33};
  const walking::ElasticPenalty penalty{7.0};
  if (declare_linear) {
    nlp->AddLinearConstraintBlock<4, 1>("joint_limits", angle, joint, {-1.0},
                                        {1.0});
    nlp->AddLinearConstraintBlock<3, 1>("affine", AffineWithRepeat(), repeat,
                                        {0.0}, {0.0});
    nlp->AddLinearObjectiveTerm<1>(penalty, {slack});
  } else {
    nlp->AddConstraintBlock<4, 1>("joint_limits", angle, joint, {-1.0}, {1.0});
    nlp->AddConstraintBlock<3, 1>("affine", AffineWithRepeat(), repeat, {0.0},
                                  {0.0});
    nlp->AddObjectiveTerm<1>(penalty, {slack});
  }
  nlp->AddConstraintBlock<3, 1>("curved", CurvedRow(), {2, 33, 34}, {0.0},
                                {1.0});
  nlp->AddObjectiveTerm<4>(SquaredSum(), {4, 9, 33, slack});
  return nlp;
}

TEST(AutoDiffNlpTest, LinearBlocksGiveTheDerivativesOfOrdinaryBlocks) {
  std::unique_ptr<AutoDiffNlp> linear = LinearMix(true);
  std::unique_ptr<AutoDiffNlp> plain = LinearMix(false);
  std::unique_ptr<AutoDiffNlp> reference = LinearMix(false);
  const int n = linear->num_variables(), m = linear->num_constraints();
  ASSERT_EQ(plain->num_variables(), n);
  ASSERT_EQ(plain->num_constraints(), m);
  // The same patterns: a solver sees the same matrices, entry for entry.
  const Patterns p = GetCheckedPatterns(*linear);
  const Patterns q = GetCheckedPatterns(*plain);
  EXPECT_EQ(p.jacobian_rows, q.jacobian_rows);
  EXPECT_EQ(p.jacobian_cols, q.jacobian_cols);
  EXPECT_EQ(p.hessian_rows, q.hessian_rows);
  EXPECT_EQ(p.hessian_cols, q.hessian_cols);
  EXPECT_GE(q.hessian_rows.size(), 528u);

  const int nnz_j = static_cast<int>(p.jacobian_rows.size());
  std::mt19937 rng(20240613);
  std::uniform_real_distribution<double> weight(-2.0, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::vector<double> x = RandomPointNearStart(*linear, &rng);
    double f = 0.0, f_plain = 0.0;
    std::vector<double> g(n), g_plain(n), c(m), c_plain(m);
    std::vector<double> jacobian(nnz_j), jacobian_plain(nnz_j);
    // Derivatives first, then values: both paths of each NLP are compared.
    ASSERT_TRUE(linear->EvalJacobian(x.data(), jacobian.data()));
    ASSERT_TRUE(plain->EvalJacobian(x.data(), jacobian_plain.data()));
    EXPECT_EQ(jacobian, jacobian_plain);
    ASSERT_TRUE(linear->EvalConstraints(x.data(), c.data()));
    ASSERT_TRUE(plain->EvalConstraints(x.data(), c_plain.data()));
    EXPECT_EQ(c, c_plain);
    ASSERT_TRUE(linear->EvalGradient(x.data(), g.data()));
    ASSERT_TRUE(plain->EvalGradient(x.data(), g_plain.data()));
    EXPECT_EQ(g, g_plain);
    ASSERT_TRUE(linear->EvalObjective(x.data(), &f));
    ASSERT_TRUE(plain->EvalObjective(x.data(), &f_plain));
    EXPECT_EQ(f, f_plain);

    const double sigma = weight(rng);
    std::vector<double> y(m);
    for (double& value : y) value = weight(rng);
    std::vector<double> h(p.hessian_rows.size() + 1, kSentinel);
    std::vector<double> h_plain(q.hessian_rows.size());
    ASSERT_TRUE(linear->EvalHessian(x.data(), sigma, y.data(), h.data()));
    EXPECT_EQ(h.back(), kSentinel);
    h.pop_back();
    ASSERT_TRUE(plain->EvalHessian(x.data(), sigma, y.data(), h_plain.data()));
    EXPECT_EQ(h, h_plain);
    // The symmetry blocks' 528 pairs are zero but where the nonlinear
    // blocks share them (15 pairs at most).
    const int zeros = static_cast<int>(std::count(h.begin(), h.end(), 0.0));
    EXPECT_GE(zeros, 528 - 15);
    const Matrix dense = Densify(p.hessian_rows, p.hessian_cols, h, n, n, true);

    // And against differences of the Lagrangian's gradient.
    const Matrix fd_hessian =
        LagrangianHessianByDifferences(reference.get(), q, sigma, y, x);
    ExpectMatricesNear(dense, fd_hessian, 1e-5, "Hessian of the Lagrangian");
  }
}

TEST(AutoDiffNlpTest, CrossedBoundsAreReportedWithTheirValues) {
  AutoDiffNlp nlp;
  try {
    nlp.AddVariables(1, 2e-9, 1e-9, 0.0);
    ADD_FAILURE() << "no exception for crossed bounds";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("are [2e-09, 1e-09]"),
              std::string::npos)
        << e.what();
  }
}

TEST(AutoDiffNlpTest, NonlinearFunctorsDeclaredLinearThrow) {
  AutoDiffNlp nlp;
  nlp.AddVariables(2, -kInfinity(), kInfinity(), 0.0);
  auto expect_rejected = [&](auto add, const std::string& reason) {
    try {
      add();
      ADD_FAILURE() << "no exception for " << reason;
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("\"bent\""), std::string::npos) << message;
      EXPECT_NE(message.find("declared linear"), std::string::npos) << message;
      EXPECT_NE(message.find(reason), std::string::npos) << message;
    }
  };
  expect_rejected(
      [&] {
        nlp.AddLinearConstraintBlock<1, 1>("bent",
                                           [](const auto* u, auto* c) {
                                             using std::sin;
                                             c[0] = sin(u[0]);
                                             return true;
                                           },
                                           {0}, {0.0}, {0.0});
      },
      "Jacobian is not constant");
  expect_rejected(
      [&] {
        nlp.AddLinearConstraintBlock<2, 2>("bent",
                                           [](const auto* u, auto* c) {
                                             c[0] = u[0] + u[1];
                                             c[1] = u[0] * u[1];
                                             return true;
                                           },
                                           {0, 1}, {0.0, 0.0}, {0.0, 0.0});
      },
      "output 1");
  // A jump: the slope is 1 on both sides, the values are not affine.
  expect_rejected(
      [&] {
        nlp.AddLinearConstraintBlock<1, 1>(
            "bent",
            [](const auto* u, auto* c) {
              using T = hs::internal::ScalarOf<decltype(u)>;
              c[0] = u[0] > Constant<T>(0.0) ? u[0] + Constant<T>(1.0) : u[0];
              return true;
            },
            {0}, {0.0}, {0.0});
      },
      "not affine");
  expect_rejected(
      [&] {
        nlp.AddLinearConstraintBlock<1, 1>("bent",
                                           [](const auto* u, auto* c) {
                                             c[0] = u[0];
                                             return ValueOf(u[0]) > 0.0;
                                           },
                                           {0}, {0.0}, {0.0});
      },
      "fails");
  EXPECT_THROW(nlp.AddLinearObjectiveTerm<2>(
                   [](const auto* u, auto* f) {
                     f[0] = u[0] * u[0] + u[1];
                     return true;
                   },
                   {0, 1}),
               std::invalid_argument);
  EXPECT_EQ(nlp.num_constraints(), 0);
  EXPECT_EQ(nlp.num_objective_terms(), 0);
  // Bad indices are reported for linear blocks as for any other.
  EXPECT_THROW((nlp.AddLinearConstraintBlock<1, 1>("line", Identity(), {2},
                                                   {0.0}, {0.0})),
               std::invalid_argument);
  EXPECT_EQ((nlp.AddLinearConstraintBlock<1, 1>("line", Identity(), {1}, {0.0},
                                                {0.0})),
            0);
  // Its Hessian is zero, in the one slot of an ordinary block's pattern.
  ASSERT_EQ(nlp.num_hessian_nonzeros(), 1);
  const std::vector<double> x = {0.3, -0.4};
  double y = 2.0, hessian = 1.0, c = 0.0, jacobian = 0.0;
  ASSERT_TRUE(nlp.EvalHessian(x.data(), 1.0, &y, &hessian));
  EXPECT_EQ(hessian, 0.0);
  ASSERT_TRUE(nlp.EvalJacobian(x.data(), &jacobian));
  ASSERT_TRUE(nlp.EvalConstraints(x.data(), &c));
  EXPECT_EQ(jacobian, 1.0);
  EXPECT_EQ(c, -0.4);
}

// ---- Errors
// -------------------------------------------------------------------

TEST(AutoDiffNlpTest, BadBuildingArgumentsThrowWithAMessage) {
  AutoDiffNlp nlp;
  EXPECT_THROW(nlp.AddVariables(0, 0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nlp.AddVariables(2, 1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(nlp.AddVariables(1, std::nan(""), 1.0, 0.0),
               std::invalid_argument);
  EXPECT_THROW(nlp.AddVariables(1, kInfinity(), kInfinity(), 0.0),
               std::invalid_argument);
  EXPECT_THROW(nlp.AddVariables({0.0}, {1.0, 2.0}, {0.0}),
               std::invalid_argument);
  EXPECT_THROW(nlp.AddVariables(1, 0.0, 1.0, kInfinity()),
               std::invalid_argument);
  nlp.AddVariables(2, -1.0, 1.0, 0.0);
  EXPECT_THROW(nlp.AddObjectiveTerm<1>(Identity(), {2}), std::invalid_argument);
  EXPECT_THROW(nlp.AddObjectiveTerm<1>(Identity(), {-1}),
               std::invalid_argument);
  EXPECT_THROW(nlp.AddObjectiveTerm<1>(Identity(), {0, 1}),
               std::invalid_argument);
  auto add_one_row = [&](std::vector<double> lower, std::vector<double> upper) {
    nlp.AddConstraintBlock<1, 1>("c", Identity(), {0}, std::move(lower),
                                 std::move(upper));
  };
  EXPECT_THROW(add_one_row({0.0, 0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(add_one_row({1.0}, {0.0}), std::invalid_argument);
  try {
    nlp.AddConstraintBlock<1, 1>("dynamics", Identity(), {7}, {0.0}, {0.0});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dynamics"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("7"), std::string::npos);
  }
  EXPECT_THROW(nlp.SetStartingPoint(5, 0.0), std::invalid_argument);
  try {
    nlp.SetStartingPoint(0, std::nan(""));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "AutoDiffNlp::SetStartingPoint: the value of variable 0 is not "
              "finite");
  }
  EXPECT_THROW(nlp.SetVariableBounds(0, 2.0, 1.0), std::invalid_argument);
  // Nothing was added by the failed calls.
  EXPECT_EQ(nlp.num_variables(), 2);
  EXPECT_EQ(nlp.num_constraints(), 0);
  EXPECT_EQ(nlp.num_objective_terms(), 0);

  nlp.AddObjectiveTerm<1>(Identity(), {0});
  nlp.Finalize();
  EXPECT_TRUE(nlp.is_finalized());
  EXPECT_THROW(nlp.AddVariables(1, 0.0, 1.0, 0.0), std::logic_error);
  EXPECT_THROW(nlp.AddObjectiveTerm<1>(Identity(), {0}), std::logic_error);
  EXPECT_THROW(add_one_row({0.0}, {0.0}), std::logic_error);
}

TEST(AutoDiffNlpTest, FirstNlpQueryFinalizes) {
  AutoDiffNlp nlp;
  nlp.AddVariables(2, -1.0, 1.0, 0.0);
  nlp.AddConstraintBlock<2, 1>("c", Identity(), {0, 1}, {0.0}, {0.0});
  EXPECT_FALSE(nlp.is_finalized());
  EXPECT_EQ(nlp.num_jacobian_nonzeros(), 2);
  EXPECT_TRUE(nlp.is_finalized());
}

// ---- Evaluation failures
// --------------------------------------------------------

TEST(AutoDiffNlpTest, FunctorFailureAndNonFiniteValuesFailTheEvaluation) {
  AutoDiffNlp nlp;
  nlp.AddVariables(1, -kInfinity(), kInfinity(), 1.0);
  // Fails for x < 0, NaN for x > 10, sqrt(x) has an infinite slope at 0.
  nlp.AddObjectiveTerm<1>(
      [](const auto* x, auto* f) {
        using T = hs::internal::ScalarOf<decltype(x)>;
        using std::log;
        if (x[0] < Constant<T>(0.0)) return false;
        f[0] =
            x[0] > Constant<T>(10.0) ? Constant<T>(std::nan("")) : x[0] * x[0];
        return true;
      },
      {0});
  nlp.AddConstraintBlock<1, 1>("root",
                               [](const auto* x, auto* c) {
                                 using std::sqrt;
                                 c[0] = sqrt(x[0] * x[0]);
                                 return true;
                               },
                               {0}, {0.0}, {1.0});
  double f = 0.0, g = 0.0, c = 0.0, j = 0.0, h = 0.0, y = 1.0;
  for (double x : {-1.0, 11.0}) {
    EXPECT_FALSE(nlp.EvalObjective(&x, &f)) << x;
    EXPECT_FALSE(nlp.EvalGradient(&x, &g)) << x;
    EXPECT_FALSE(nlp.EvalHessian(&x, 1.0, &y, &h)) << x;
  }
  const double zero = 0.0;
  EXPECT_TRUE(nlp.EvalConstraints(&zero, &c));
  EXPECT_FALSE(nlp.EvalJacobian(&zero, &j));
  // A failure leaves nothing stale: the next point evaluates normally.
  const double two = 2.0;
  ASSERT_TRUE(nlp.EvalObjective(&two, &f));
  EXPECT_EQ(f, 4.0);
  ASSERT_TRUE(nlp.EvalJacobian(&two, &j));
  EXPECT_EQ(j, 1.0);
}

// ---- Cache
// ------------------------------------------------------------------------

// Counts its calls with double, Jet and nested-Jet scalars in one counter.
struct CountingSquare {
  int* calls;
  template <class T>
  bool operator()(const T* x, T* y) const {
    ++*calls;
    y[0] = x[0] * x[0];
    return true;
  }
};

TEST(AutoDiffNlpTest, ValuesAtTheLastDerivativePointAreReused) {
  int objective_calls = 0, constraint_calls = 0;
  AutoDiffNlp nlp;
  nlp.AddVariables(1, -kInfinity(), kInfinity(), 1.0);
  nlp.AddObjectiveTerm<1>(CountingSquare{&objective_calls}, {0});
  nlp.AddConstraintBlock<1, 1>("c", CountingSquare{&constraint_calls}, {0},
                               {0.0}, {4.0});
  const double a = 3.0, b = -2.0;
  double f = 0.0, g = 0.0, c = 0.0, j = 0.0;

  ASSERT_TRUE(nlp.EvalGradient(&a, &g));
  ASSERT_TRUE(nlp.EvalObjective(&a, &f));
  EXPECT_EQ(objective_calls, 1);
  EXPECT_EQ(f, 9.0);
  EXPECT_EQ(g, 6.0);
  ASSERT_TRUE(nlp.EvalObjective(&b, &f));
  EXPECT_EQ(objective_calls, 2);
  EXPECT_EQ(f, 4.0);
  ASSERT_TRUE(nlp.EvalGradient(&a, &g));  // still cached at a
  EXPECT_EQ(objective_calls, 2);
  EXPECT_EQ(g, 6.0);

  ASSERT_TRUE(nlp.EvalJacobian(&b, &j));
  ASSERT_TRUE(nlp.EvalConstraints(&b, &c));
  ASSERT_TRUE(nlp.EvalJacobian(&b, &j));
  EXPECT_EQ(constraint_calls, 1);
  EXPECT_EQ(c, 4.0);
  EXPECT_EQ(j, -4.0);
  ASSERT_TRUE(nlp.EvalConstraints(&a, &c));
  EXPECT_EQ(constraint_calls, 2);
  EXPECT_EQ(c, 9.0);
  ASSERT_TRUE(nlp.EvalJacobian(&a, &j));
  EXPECT_EQ(constraint_calls, 3);
  EXPECT_EQ(j, 6.0);
}

}  // namespace
}  // namespace walkopt
