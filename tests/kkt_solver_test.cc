// The CHOLMOD KKT backend against the dense Eigen reference: same inertia,
// same solution, on random quasi-definite and indefinite sparse matrices.
#include "kkt_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace walkopt {
namespace {

struct Triplets {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  void Add(int r, int c, double v) {
    if (r < c) std::swap(r, c);
    rows.push_back(r);
    cols.push_back(c);
    values.push_back(v);
  }
};

// [H J'; J -C] with H = M'M + I restricted to a sparse pattern (kept
// positive definite by a dominant diagonal), J random sparse, C = delta I.
Triplets QuasiDefinite(int nx, int nc, double delta, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution keep(0.3);
  Triplets t;
  t.n = nx + nc;
  for (int i = 0; i < nx; ++i) {
    double off = 0.0;
    for (int j = 0; j < i; ++j) {
      if (keep(*rng)) {
        const double v = u(*rng);
        t.Add(i, j, v);
        off += std::abs(v);
      }
    }
    t.Add(i, i, nx + 1.0 + off);  // dominant: positive definite
  }
  for (int r = 0; r < nc; ++r) {
    for (int j = 0; j < nx; ++j) {
      if (j == r % nx) {
        t.Add(nx + r, j, 1.0 + std::abs(u(*rng)));  // no empty rows
      } else if (keep(*rng)) {
        t.Add(nx + r, j, u(*rng));
      }
    }
    t.Add(nx + r, nx + r, -delta);
  }
  return t;
}

// A random sparse symmetric indefinite matrix: every diagonal entry is
// nonzero with a random sign, so every leading minor is generically nonzero.
Triplets Indefinite(int n, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution keep(0.25), positive(0.5);
  Triplets t;
  t.n = n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      if (keep(*rng)) t.Add(i, j, u(*rng));
    }
    const double magnitude = 0.5 + std::abs(u(*rng));
    t.Add(i, i, positive(*rng) ? magnitude : -magnitude);
  }
  return t;
}

// Same inertia; the same solution where the matrix is well conditioned,
// else (compare_solution false) a small backward error only.
void ExpectAgree(const Triplets& t, std::mt19937* rng,
                 bool compare_solution = true) {
  auto cholmod = CreateKktSolver(KktBackend::kCholmod);
  auto dense = CreateKktSolver(KktBackend::kDense);
  ASSERT_TRUE(cholmod->Analyze(t.n, t.rows, t.cols)) << cholmod->error();
  ASSERT_TRUE(dense->Analyze(t.n, t.rows, t.cols)) << dense->error();
  ASSERT_TRUE(cholmod->Factorize(t.values.data())) << cholmod->error();
  ASSERT_TRUE(dense->Factorize(t.values.data())) << dense->error();
  const Inertia a = cholmod->inertia(), b = dense->inertia();
  EXPECT_EQ(a.positive, b.positive);
  EXPECT_EQ(a.negative, b.negative);
  EXPECT_EQ(a.zero, 0);
  ASSERT_EQ(b.zero, 0);

  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> rhs(t.n), x(t.n), x_ref(t.n);
  for (double& v : rhs) v = u(*rng);
  double residual = 1.0;
  ASSERT_TRUE(cholmod->Solve(rhs.data(), x.data(), &residual));
  ASSERT_TRUE(dense->Solve(rhs.data(), x_ref.data()));
  EXPECT_LT(residual, 1e-12);
  if (!compare_solution) return;
  double scale = 0.0;
  for (double v : x_ref) scale = std::max(scale, std::abs(v));
  for (int i = 0; i < t.n; ++i) {
    EXPECT_NEAR(x[i], x_ref[i], 1e-9 * (1.0 + scale)) << "entry " << i;
  }
}

TEST(KktSolver, QuasiDefiniteMatchesDenseReference) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int nx = 5 + trial * 3, nc = 2 + trial * 2;
    SCOPED_TRACE("trial " + std::to_string(trial));
    ExpectAgree(QuasiDefinite(nx, nc, 1e-4, &rng), &rng);
  }
}

TEST(KktSolver, QuasiDefiniteWithRedundantRowsMatchesDenseReference) {
  // Duplicate constraint rows (rank-deficient J): the -delta I block keeps
  // the matrix nonsingular with inertia (nx, nc, 0).
  std::mt19937 rng(11);
  Triplets t = QuasiDefinite(12, 6, 1e-6, &rng);
  const int nx = 12, n = t.n;
  const size_t count = t.rows.size();
  for (size_t k = 0; k < count; ++k) {
    if (t.rows[k] == nx && t.cols[k] < nx) t.Add(n, t.cols[k], t.values[k]);
  }
  t.Add(n, n, -1e-6);
  t.n = n + 1;
  ExpectAgree(t, &rng, /*compare_solution=*/false);
  auto solver = CreateKktSolver(KktBackend::kCholmod);
  ASSERT_TRUE(solver->Analyze(t.n, t.rows, t.cols));
  ASSERT_TRUE(solver->Factorize(t.values.data()));
  EXPECT_EQ(solver->inertia().positive, nx);
  EXPECT_EQ(solver->inertia().negative, 7);
}

TEST(KktSolver, IndefiniteMatchesDenseReference) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    ExpectAgree(Indefinite(4 + trial * 4, &rng), &rng);
  }
}

// B' A^-1 B from sparse forward solves (CHOLMOD) and from the
// eigendecomposition (dense) against B' x_b with x_b = A^-1 b by Solve.
TEST(KktSolver, InverseGramMatchesSolvesOnEveryBackend) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 29);
  for (const Triplets& t :
       {QuasiDefinite(20, 10, 1e-8, &rng), Indefinite(30, &rng)}) {
    std::vector<SparseVector> columns(5);
    for (auto& column : columns) {
      for (int e = 0; e < 4; ++e) column.emplace_back(pick(rng), u(rng));
      column.emplace_back(column[0].first, 0.5);  // a repeated index adds
    }
    for (KktBackend backend : {KktBackend::kCholmod, KktBackend::kDense}) {
      auto solver = CreateKktSolver(backend);
      ASSERT_TRUE(solver->Analyze(t.n, t.rows, t.cols)) << solver->error();
      ASSERT_TRUE(solver->Factorize(t.values.data())) << solver->error();
      std::vector<double> gram;
      ASSERT_TRUE(solver->InverseGram(columns, &gram)) << solver->error();
      ASSERT_EQ(gram.size(), columns.size() * columns.size());
      for (size_t b = 0; b < columns.size(); ++b) {
        std::vector<double> rhs(t.n, 0.0), x(t.n);
        for (const auto& [i, v] : columns[b]) rhs[i] += v;
        ASSERT_TRUE(solver->Solve(rhs.data(), x.data()));
        for (size_t a = 0; a < columns.size(); ++a) {
          double expected = 0.0;
          for (const auto& [i, v] : columns[a]) expected += v * x[i];
          // Unrefined: on the indefinite matrix, pivoted in AMD's order
          // only, the forward solves lose a few more digits than Solve.
          EXPECT_NEAR(gram[a + b * columns.size()], expected,
                      1e-7 * (1.0 + std::abs(expected)))
              << "entry (" << a << ", " << b << ") of backend "
              << static_cast<int>(backend);
        }
      }
    }
  }
}

TEST(KktSolver, DuplicateTripletsAdd) {
  // [[2, 1], [1, -3]] given with the diagonal split in two entries each.
  const std::vector<int> rows = {0, 0, 1, 1, 1}, cols = {0, 0, 0, 1, 1};
  const std::vector<double> values = {1.5, 0.5, 1.0, -1.0, -2.0};
  auto solver = CreateKktSolver(KktBackend::kCholmod);
  ASSERT_TRUE(solver->Analyze(2, rows, cols));
  ASSERT_TRUE(solver->Factorize(values.data()));
  EXPECT_EQ(solver->inertia().positive, 1);
  EXPECT_EQ(solver->inertia().negative, 1);
  const double rhs[2] = {3.0, -2.0};  // solution (1, 1)
  double x[2];
  ASSERT_TRUE(solver->Solve(rhs, x));
  EXPECT_NEAR(x[0], 1.0, 1e-14);
  EXPECT_NEAR(x[1], 1.0, 1e-14);
}

TEST(KktSolver, RefactorizationReusesTheAnalysis) {
  std::mt19937 rng(5);
  Triplets t = QuasiDefinite(20, 8, 1e-4, &rng);
  auto cholmod = CreateKktSolver(KktBackend::kCholmod);
  auto dense = CreateKktSolver(KktBackend::kDense);
  ASSERT_TRUE(cholmod->Analyze(t.n, t.rows, t.cols));
  ASSERT_TRUE(dense->Analyze(t.n, t.rows, t.cols));
  std::uniform_real_distribution<double> u(0.5, 2.0);
  for (int round = 0; round < 5; ++round) {
    std::vector<double> values = t.values;
    for (double& v : values) v *= u(rng);
    ASSERT_TRUE(cholmod->Factorize(values.data()));
    ASSERT_TRUE(dense->Factorize(values.data()));
    EXPECT_EQ(cholmod->inertia().negative, dense->inertia().negative);
    std::vector<double> rhs(t.n, 1.0), x(t.n), x_ref(t.n);
    ASSERT_TRUE(cholmod->Solve(rhs.data(), x.data()));
    ASSERT_TRUE(dense->Solve(rhs.data(), x_ref.data()));
    for (int i = 0; i < t.n; ++i) EXPECT_NEAR(x[i], x_ref[i], 1e-9);
  }
}

// A factorization rejected by its inertia gives way to the one before it,
// bit for bit, once.
TEST(KktSolver, RevertGoesBackToTheFactorizationBefore) {
  std::mt19937 rng(11);
  const Triplets definite = QuasiDefinite(12, 5, 1e-6, &rng);
  Triplets indefinite = definite;
  // H negative definite: on the null space of J's 5 rows the inertia is
  // wrong in 7 directions.
  for (size_t k = 0; k < indefinite.values.size(); ++k) {
    if (indefinite.rows[k] == indefinite.cols[k] && indefinite.rows[k] < 12) {
      indefinite.values[k] = -indefinite.values[k];
    }
  }
  std::vector<double> rhs(definite.n);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& v : rhs) v = u(rng);
  for (KktBackend backend : {KktBackend::kCholmod, KktBackend::kDense}) {
    auto solver = CreateKktSolver(backend);
    ASSERT_TRUE(solver->Analyze(definite.n, definite.rows, definite.cols));
    EXPECT_FALSE(solver->RevertFactorization());  // nothing factorized yet
    ASSERT_TRUE(solver->Factorize(definite.values.data()));
    std::vector<double> x(definite.n), x_before(definite.n);
    double residual = 1.0, residual_before = 1.0;
    ASSERT_TRUE(solver->Solve(rhs.data(), x_before.data(), &residual_before));
    ASSERT_TRUE(solver->Factorize(indefinite.values.data()));
    EXPECT_EQ(solver->inertia().negative, 5 + 7);
    ASSERT_TRUE(solver->RevertFactorization()) << solver->error();
    EXPECT_EQ(solver->inertia().positive, 12);
    EXPECT_EQ(solver->inertia().negative, 5);
    ASSERT_TRUE(solver->Solve(rhs.data(), x.data(), &residual));
    EXPECT_EQ(x, x_before);  // the same factor and the same matrix
    EXPECT_EQ(residual, residual_before);
    EXPECT_FALSE(solver->RevertFactorization());  // once per Factorize
  }
}

// A's triplet values with its diagonal set to `diagonal`: the diagonal
// triplets of QuasiDefinite and Indefinite are one per row.
std::vector<double> WithDiagonal(const Triplets& t,
                                 const std::vector<double>& diagonal) {
  std::vector<double> values = t.values;
  for (size_t k = 0; k < values.size(); ++k) {
    if (t.rows[k] == t.cols[k]) values[k] = diagonal[t.rows[k]];
  }
  return values;
}

// FactorizeDiagonal takes the off-diagonal entries of the last Factorize,
// whichever factorization is current, and gives Factorize's result to the
// bit: the same inertia and the same solutions.
TEST(KktSolver, FactorizeDiagonalIsFactorizeWithThatDiagonal) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Triplets first = QuasiDefinite(9, 4, 1e-8, &rng);
  Triplets second = first;  // the same pattern, other values
  for (double& v : second.values) v *= 1.0 + 0.5 * u(rng);
  std::vector<double> rhs(first.n);
  for (double& v : rhs) v = u(rng);
  auto diagonal_of = [&](double shift) {
    std::vector<double> d(first.n);
    for (int j = 0; j < first.n; ++j)
      d[j] = (j < 9 ? 12.0 : -1e-6) + shift * u(rng);
    return d;
  };
  const std::vector<double> d1 = diagonal_of(1.0), d2 = diagonal_of(30.0);
  for (KktBackend backend : {KktBackend::kCholmod, KktBackend::kDense}) {
    auto solver = CreateKktSolver(backend);
    auto reference = CreateKktSolver(backend);
    ASSERT_TRUE(solver->Analyze(first.n, first.rows, first.cols));
    ASSERT_TRUE(reference->Analyze(first.n, first.rows, first.cols));
    EXPECT_FALSE(solver->FactorizeDiagonal(d1.data()));  // no matrix yet
    auto expect_same = [&](const std::vector<double>& values) {
      ASSERT_TRUE(reference->Factorize(values.data()));
      EXPECT_EQ(solver->inertia().positive, reference->inertia().positive);
      EXPECT_EQ(solver->inertia().negative, reference->inertia().negative);
      EXPECT_EQ(solver->inertia().zero, reference->inertia().zero);
      if (reference->inertia().zero > 0) return;
      std::vector<double> x(first.n), x_reference(first.n);
      double r = 0.0, r_reference = 0.0;
      ASSERT_TRUE(solver->Solve(rhs.data(), x.data(), &r)) << solver->error();
      ASSERT_TRUE(
          reference->Solve(rhs.data(), x_reference.data(), &r_reference));
      EXPECT_EQ(x, x_reference);
      EXPECT_EQ(r, r_reference);
    };
    ASSERT_TRUE(solver->Factorize(first.values.data()));
    ASSERT_TRUE(solver->Factorize(second.values.data()));
    ASSERT_TRUE(solver->FactorizeDiagonal(d1.data())) << solver->error();
    expect_same(WithDiagonal(second, d1));
    ASSERT_TRUE(solver->FactorizeDiagonal(d2.data()));
    expect_same(WithDiagonal(second, d2));
    ASSERT_TRUE(solver->RevertFactorization());
    expect_same(WithDiagonal(second, d1));
    ASSERT_TRUE(solver->Factorize(first.values.data()));
    ASSERT_TRUE(solver->FactorizeDiagonal(d2.data()));
    expect_same(WithDiagonal(first, d2));
    // Reverted to the first matrix, the next diagonal still goes with the
    // last Factorize's, the second.
    ASSERT_TRUE(solver->Factorize(second.values.data()));
    ASSERT_TRUE(solver->RevertFactorization());
    ASSERT_TRUE(solver->FactorizeDiagonal(d1.data()));
    expect_same(WithDiagonal(second, d1));
    // A negative primal diagonal: the inertia follows it.
    std::vector<double> negative = d1;
    for (int j = 0; j < 3; ++j) negative[j] = -40.0;
    ASSERT_TRUE(solver->FactorizeDiagonal(negative.data()));
    expect_same(WithDiagonal(second, negative));
    // After failures, a diagonal and a matrix factorize as before.
    std::vector<double> bad = d1;
    bad[4] = std::nan("");
    EXPECT_FALSE(solver->FactorizeDiagonal(bad.data()));
    ASSERT_TRUE(solver->FactorizeDiagonal(d2.data())) << solver->error();
    expect_same(WithDiagonal(second, d2));
    std::vector<double> nan_values = first.values;
    nan_values[0] = std::nan("");
    EXPECT_FALSE(solver->Factorize(nan_values.data()));
    ASSERT_TRUE(solver->Factorize(first.values.data()));
    ASSERT_TRUE(solver->FactorizeDiagonal(d1.data()));
    expect_same(WithDiagonal(first, d1));
  }
}

// The production factorization against cholmod_factorize's own: the same
// inertia and, where it solves, the same solution and residual to the bit,
// through refactorizations with new values and new diagonals, on matrices
// with zero pivots (exact and by cancellation), without some diagonal
// entries, and on quasi-definite and indefinite ones.
TEST(KktSolver, FactorizationIsCholmodsToTheBit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Triplets> matrices;
  for (int trial = 0; trial < 8; ++trial) {
    matrices.push_back(QuasiDefinite(6 + 5 * trial, 3 + 4 * trial,
                                     trial % 2 ? 1e-8 : 1e-3, &rng));
    matrices.push_back(Indefinite(5 + 6 * trial, &rng));
  }
  // [[1, 1], [1, 1]] (rows 0 and 1) tied by row 2 to a clique of rows 2
  // to 5: the ordering eliminates rows 0 and 1 first, and the pivot 1 - 1
  // = 0 comes before the clique's, which are then 0 as well.
  Triplets singular;
  singular.n = 6;
  singular.Add(0, 0, 1.0);
  singular.Add(1, 0, 1.0);
  singular.Add(1, 1, 1.0);
  singular.Add(2, 1, 1.0);
  for (int i = 2; i < 6; ++i) {
    for (int j = 2; j < i; ++j) singular.Add(i, j, 1.0);
    singular.Add(i, i, 8.0);
  }
  matrices.push_back(singular);
  const Triplets full = Indefinite(12, &rng);
  Triplets hollow;  // without some diagonal entries in the pattern
  hollow.n = full.n;
  for (size_t k = 0; k < full.rows.size(); ++k) {
    if (full.rows[k] != full.cols[k] || full.rows[k] % 3 != 1) {
      hollow.Add(full.rows[k], full.cols[k], full.values[k]);
    }
  }
  matrices.push_back(hollow);

  for (size_t m = 0; m < matrices.size(); ++m) {
    SCOPED_TRACE("matrix " + std::to_string(m));
    const Triplets& t = matrices[m];
    auto solver = CreateKktSolver(KktBackend::kCholmod);
    auto reference = CreateKktSolver(KktBackend::kCholmodReference);
    ASSERT_TRUE(solver->Analyze(t.n, t.rows, t.cols)) << solver->error();
    ASSERT_TRUE(reference->Analyze(t.n, t.rows, t.cols));
    std::vector<double> rhs(t.n);
    for (double& v : rhs) v = u(rng);
    auto expect_same = [&] {
      const Inertia a = solver->inertia(), b = reference->inertia();
      EXPECT_EQ(a.positive, b.positive);
      EXPECT_EQ(a.negative, b.negative);
      EXPECT_EQ(a.zero, b.zero);
      std::vector<double> x(t.n), x_reference(t.n);
      double r = 0.0, r_reference = 0.0;
      const bool solved = solver->Solve(rhs.data(), x.data(), &r);
      ASSERT_EQ(solved,
                reference->Solve(rhs.data(), x_reference.data(), &r_reference));
      if (!solved) return;
      EXPECT_EQ(x, x_reference);
      EXPECT_EQ(r, r_reference);
    };
    std::vector<double> values = t.values;
    for (int round = 0; round < 3; ++round) {
      ASSERT_TRUE(solver->Factorize(values.data())) << solver->error();
      ASSERT_TRUE(reference->Factorize(values.data()));
      expect_same();
      // The pattern's diagonal entries moved, some across zero.
      std::vector<double> diagonal(t.n, 0.0);
      for (size_t k = 0; k < t.rows.size(); ++k) {
        if (t.rows[k] == t.cols[k]) diagonal[t.rows[k]] = u(rng);
      }
      ASSERT_TRUE(solver->FactorizeDiagonal(diagonal.data()))
          << solver->error();
      ASSERT_TRUE(reference->FactorizeDiagonal(diagonal.data()));
      expect_same();
      for (double& v : values) v *= 1.0 + 0.5 * u(rng);
    }
  }
}

TEST(KktSolver, FactorizeDiagonalRefusesAnEntryOutsideThePattern) {
  // [[2, 1], [1, .]]: the pattern has no (1, 1) entry.
  const std::vector<int> rows = {0, 1}, cols = {0, 0};
  const std::vector<double> values = {2.0, 1.0};
  for (KktBackend backend : {KktBackend::kCholmod, KktBackend::kDense}) {
    auto solver = CreateKktSolver(backend);
    ASSERT_TRUE(solver->Analyze(2, rows, cols));
    ASSERT_TRUE(solver->Factorize(values.data()));
    const double zero[2] = {3.0, 0.0}, nonzero[2] = {3.0, -1.0};
    EXPECT_TRUE(solver->FactorizeDiagonal(zero)) << solver->error();
    EXPECT_EQ(solver->inertia().negative, 1);
    EXPECT_FALSE(solver->FactorizeDiagonal(nonzero));
    EXPECT_NE(solver->error().find("outside the pattern"), std::string::npos)
        << solver->error();
    EXPECT_TRUE(solver->FactorizeDiagonal(zero)) << solver->error();
    EXPECT_EQ(solver->inertia().negative, 1);
  }
}

TEST(KktSolver, SingularMatrixReportsZeroPivotAndRefusesToSolve) {
  // [[1, 1], [1, 1]] is singular: LDL' gives D = (1, 0).
  const std::vector<int> rows = {0, 1, 1}, cols = {0, 0, 1};
  const std::vector<double> values = {1.0, 1.0, 1.0};
  for (KktBackend backend : {KktBackend::kCholmod, KktBackend::kDense}) {
    auto solver = CreateKktSolver(backend);
    ASSERT_TRUE(solver->Analyze(2, rows, cols));
    ASSERT_TRUE(solver->Factorize(values.data()));
    EXPECT_EQ(solver->inertia().zero, 1);
    const double rhs[2] = {1.0, 2.0};
    double x[2];
    EXPECT_FALSE(solver->Solve(rhs, x));
  }
}

// A pivot is judged zero against the norm of its own row of A, wherever the
// fill-reducing order puts it. An arrow matrix: row 0 couples to five rows
// of scale 1e-3 with negative pivots t, so the ordering eliminates it last,
// and its pivot a - 5 s^2 / t = 2^-30 (exact in binary) is zero next to its
// row's norm 5.2e6 but would not be next to any other row's (and t would be
// zero next to row 0's).
TEST(KktSolver, ZeroPivotIsJudgedAgainstItsOwnRowInThePermutedOrder) {
  const double s = std::ldexp(1.0, -10), t = -std::ldexp(1.0, -40);
  const double a = -5.0 * std::ldexp(1.0, 20) + std::ldexp(1.0, -30);
  std::vector<int> rows = {0}, cols = {0};
  std::vector<double> values = {a};
  for (int i = 1; i < 6; ++i) {
    rows.insert(rows.end(), {i, i});
    cols.insert(cols.end(), {0, i});
    values.insert(values.end(), {s, t});
  }
  auto solver = CreateKktSolver(KktBackend::kCholmod);
  ASSERT_TRUE(solver->Analyze(6, rows, cols)) << solver->error();
  ASSERT_TRUE(solver->Factorize(values.data())) << solver->error();
  EXPECT_EQ(solver->inertia().zero, 1);
  EXPECT_EQ(solver->inertia().negative, 5);
}

// A NaN must not pass the residual test: std::max skips it, so a refinement
// that takes the largest residual entry would call a NaN solution exact.
TEST(KktSolver, NonFiniteRightHandSideIsRefused) {
  std::mt19937 rng(7);
  const Triplets t = QuasiDefinite(5, 3, 1e-8, &rng);
  for (KktBackend backend : {KktBackend::kCholmod, KktBackend::kDense}) {
    auto solver = CreateKktSolver(backend);
    ASSERT_TRUE(solver->Analyze(t.n, t.rows, t.cols));
    ASSERT_TRUE(solver->Factorize(t.values.data()));
    std::vector<double> x(t.n);
    for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
      std::vector<double> rhs(t.n, 1.0);
      rhs[2] = bad;
      EXPECT_FALSE(solver->Solve(rhs.data(), x.data()));
      EXPECT_NE(solver->error().find("non-finite"), std::string::npos)
          << solver->error();
    }
    const std::vector<double> rhs(t.n, 1.0);
    EXPECT_TRUE(solver->Solve(rhs.data(), x.data())) << solver->error();
  }
}

TEST(KktSolver, BadPatternAndValuesAreReported) {
  auto solver = CreateKktSolver(KktBackend::kCholmod);
  EXPECT_FALSE(solver->Analyze(2, {0}, {1}));  // upper triangle
  EXPECT_FALSE(solver->error().empty());
  EXPECT_FALSE(solver->Analyze(2, {2}, {0}));  // out of range
  ASSERT_TRUE(solver->Analyze(1, {0}, {0}));
  const double nan = std::nan("");
  EXPECT_FALSE(solver->Factorize(&nan));
}

}  // namespace
}  // namespace walkopt
