// The SQP's QP subproblem solver on small QPs whose solutions are known in
// closed form: its interior point (the shortcut switched off) on dependent
// active rows, where the multipliers are not unique, its inexact solves,
// and its start from the previous QP's active set.
#include "sqp_qp_solver.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "cycling_qp.h"
#include "sqp_kkt_system.h"

namespace walkopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A QP with a diagonal Hessian and a dense, row-major Jacobian, and the
// interior point (the shortcut off, unless `options` say otherwise) on its
// KKT pattern.
class DenseQpTest : public ::testing::Test {
 protected:
  static QpOptions InteriorPointOnly() {
    QpOptions options;
    options.active_set_shortcut = false;
    return options;
  }

  void Initialize(int n, int m,
                  const QpOptions& options = InteriorPointOnly()) {
    std::vector<int> h_rows, j_rows, j_cols;
    for (int j = 0; j < n; ++j) h_rows.push_back(j);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) {
        j_rows.push_back(i);
        j_cols.push_back(j);
      }
    }
    std::string error;
    ASSERT_TRUE(kkt_.Initialize(n, m, h_rows, h_rows, j_rows, j_cols,
                                KktRegularization(), KktBackend::kCholmod,
                                &error))
        << error;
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

  std::vector<double> g_, c_, hessian_, jacobian_;
  std::vector<double> d_lower_, d_upper_, c_lower_, c_upper_;
  SqpKktSystem kkt_;
  QpSolver solver_;
};

// min 1/2 |d|^2 - (d1 + d2)  s.t.  k (d1 + d2) <= k for k = 1 ... m:
// m copies of one row, scaled differently. d* = (1/2, 1/2); the
// multipliers y >= 0 need only sum_k k y_k = 1/2.
class DependentRowsQp : public DenseQpTest {
 protected:
  static constexpr int kRows = 3;

  void SetUp() override {
    g_ = {-1.0, -1.0};
    hessian_ = {1.0, 1.0};
    d_lower_ = {-kInf, -kInf};
    d_upper_ = {kInf, kInf};
    c_.assign(kRows, 0.0);
    c_lower_.assign(kRows, -kInf);
    for (int k = 0; k < kRows; ++k) {
      jacobian_.insert(jacobian_.end(), 2, k + 1.0);
      c_upper_.push_back(k + 1.0);
    }
    Initialize(2, kRows);
  }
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

// The interior point's vectors outlive a QP (they are allocated once): a
// QP solved after one with finite bounds, which writes the bound
// multipliers and slacks this QP has none of, comes out bit for bit as the
// first solve of the solver did.
TEST_F(DependentRowsQp, InteriorPointIsTheSameAfterAnotherQp) {
  const std::vector<double> y0 = {0.3, 0.0, 0.0};
  QpSolution first, bounded, again;
  ASSERT_TRUE(solver_.Solve(Problem(y0), &first)) << solver_.error();
  ASSERT_TRUE(first.converged);
  // Both bounds active, every row inactive: d* = (0.2, 0.2), z* = -0.8.
  d_upper_ = {0.2, 0.2};
  solver_.ResetActiveSet();
  ASSERT_TRUE(solver_.Solve(Problem(y0), &bounded)) << solver_.error();
  ASSERT_TRUE(bounded.converged);
  EXPECT_NEAR(bounded.d[0], 0.2, 1e-7);
  EXPECT_NEAR(bounded.z[1], -0.8, 1e-7);
  d_upper_ = {kInf, kInf};
  solver_.ResetActiveSet();
  ASSERT_TRUE(solver_.Solve(Problem(y0), &again)) << solver_.error();
  EXPECT_EQ(again.iterations, first.iterations);
  EXPECT_EQ(again.d, first.d);
  EXPECT_EQ(again.y, first.y);
  EXPECT_EQ(again.z, first.z);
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

// h = 0.01 and g = 0 after a QP that held the row at its upper bound: the
// slack starts stiff at that bound and has to cross its box to the
// solution d = 0, and the interior point jams on the way
// (docs/performance.md, "Open"; separate primal and dual step lengths
// cure the same QP with h = 0.1). Stalled, it returns its least-error
// iterate: no cap on its iterations gives a smaller error, and the cap that
// stops right after that iterate gives the same step.
TEST_F(HeldRowQp, StalledInteriorPointReturnsItsLeastErrorIterate) {
  ASSERT_TRUE(Solve(1.0, -2.0).converged);
  const QpSolver::ActiveSet held = solver_.active_set();
  auto solve_capped = [&](int max_iterations) {
    QpOptions options;
    options.active_set_shortcut = false;
    options.max_iterations = max_iterations;
    solver_.Initialize(options, &kkt_);
    solver_.set_active_set(held);
    return Solve(0.01, 0.0);
  };
  const QpSolution stalled = solve_capped(QpOptions().max_iterations);
  ASSERT_FALSE(stalled.converged);
  ASSERT_GT(stalled.error, 1.0);
  int least = 0;
  for (int k = 1; k <= stalled.iterations; ++k) {
    const QpSolution capped = solve_capped(k);
    EXPECT_GE(capped.error, stalled.error) << "cap " << k;
    if (least == 0 && capped.error == stalled.error) {
      least = k;
      EXPECT_EQ(capped.d, stalled.d);
      EXPECT_EQ(capped.y, stalled.y);
    }
  }
  EXPECT_GT(least, 0);
  EXPECT_LT(least, stalled.iterations);  // the stall came after it
}

// h = 0.1 and g = 0 after the held row: with one step length for primal
// and dual variables the interior point jammed on its way across the
// slack's box (as it still does with h = 0.01, above); with separate
// primal and dual step lengths it converges to d = 0, y = 0.
TEST_F(HeldRowQp, SeparateStepLengthsCrossTheHeldRowsBox) {
  ASSERT_TRUE(Solve(1.0, -2.0).converged);
  const QpSolution solution = Solve(0.1, 0.0);
  ASSERT_TRUE(solution.converged);
  EXPECT_NEAR(solution.d[0], 0.0, 1e-9);
  EXPECT_NEAR(solution.y[0], 0.0, 1e-9);
}

// Two QPs of a seeded random battery (3 variables, 6 two-sided rows), the
// second with g and c perturbed: the first holds rows 0 and 3 at their upper
// bounds and row 2 at its lower one; the second's solution releases row 2
// and adds row 4. When the interior point let p and q absorb the held rows'
// distance from their bounds, the second QP stalled (15 iterations without
// halving its error); started with p, q at their floor it converges.
class WrongHeldRowsQp : public DenseQpTest {
 protected:
  static constexpr int kN = 3, kM = 6;

  void SetUp() override {
    hessian_ = {0.056255054551003283, 0.034623865110246434,
                0.066732661936369883};
    jacobian_ = {
        0.54677653162432294,   0.31322194247348745,  -0.38243686579690239,
        -0.011673151750972721, -0.63585870145723655, -0.92425421530479901,
        -0.16240177004653999,  0.15675593194476245,  0.24278629739833679,
        0.37685206378271152,   -0.1409475852597849,  0.3239032578011749,
        0.2347905699244679,    -0.28947890440222779, -0.90756084534981307,
        -0.45082780193789573,  -0.11750972762645917, 0.0063630121309223853};
    c_lower_ = {-0.37509269855802241, -0.43921721217669946,
                -0.3613962005035477,  -0.44883039597161822,
                -0.51011062790875106, -0.64412756542305638};
    c_upper_ = {0.41245288776989397, 0.55858548867017621, 0.57021896696421759,
                0.66788281071183331, 0.35719081406881814, 0.52965438315403979};
    d_lower_.assign(kN, -kInf);
    d_upper_.assign(kN, kInf);
    Initialize(kN, kM);
  }
};

TEST_F(WrongHeldRowsQp, InteriorPointConvergesAfterThePreviousQpsRows) {
  g_ = {-1.4811932555123217, 0.12405584802014191, -0.45438315403982599};
  c_ = {0.12687113756008242, -0.27053788052185856, -0.20154268711375603,
        0.29021286335545887, 0.13076218814373999,  -0.03099565117875943};
  QpSolution first;
  ASSERT_TRUE(solver_.Solve(Problem(std::vector<double>(kM, 0.0)), &first))
      << solver_.error();
  ASSERT_TRUE(first.converged);
  ASSERT_GT(first.y[0], 1e-3);  // the rows the second QP starts from
  ASSERT_LT(first.y[2], -1e-3);
  ASSERT_GT(first.y[3], 1e-3);

  g_ = {-1.6970092317082477, 0.12575722896162356, -0.18139162279697862};
  c_ = {0.14182574196993974, -0.25525825894560161, -0.19923628595407036,
        0.31207370107576099, 0.16486076142519265,  -0.026165407797360173};
  QpSolution second;
  ASSERT_TRUE(solver_.Solve(Problem(first.y), &second)) << solver_.error();
  ASSERT_TRUE(second.converged);
  // The KKT conditions of the second QP: rows 0, 3 and 4 at their upper
  // bounds, the others inside with zero multipliers, stationarity.
  for (int i = 0; i < kM; ++i) {
    double row = c_[i];
    for (int j = 0; j < kN; ++j) row += jacobian_[i * kN + j] * second.d[j];
    const bool active = i == 0 || i == 3 || i == 4;
    if (active) {
      EXPECT_NEAR(row, c_upper_[i], 1e-8) << "row " << i;
      EXPECT_GT(second.y[i], 1e-3) << "row " << i;
    } else {
      EXPECT_GT(row, c_lower_[i]) << "row " << i;
      EXPECT_LT(row, c_upper_[i]) << "row " << i;
      EXPECT_NEAR(second.y[i], 0.0, 1e-8) << "row " << i;
    }
  }
  for (int j = 0; j < kN; ++j) {
    double r = g_[j] + hessian_[j] * second.d[j];
    for (int i = 0; i < kM; ++i) r += jacobian_[i * kN + j] * second.y[i];
    EXPECT_NEAR(r, 0.0, 1e-8) << "variable " << j;
  }
}

// Two QPs of a seeded random battery (a diagonal Hessian, two-sided rows, no
// previous active set, so the shortcut's first prediction is "no row
// active"), the one whose shortcut repairs cycle and the one whose repairs
// settle only after a run that changes no fewer rows than before.
class RepairsQp : public DenseQpTest {
 protected:
  // The QP solved from scratch with `stall_repairs` and `block_solves`.
  QpSolution Solve(int stall_repairs, int block_solves = 0) {
    QpOptions options;
    options.shortcut_stall_repairs = stall_repairs;
    options.shortcut_block_solves = block_solves;
    Initialize(static_cast<int>(g_.size()), static_cast<int>(c_.size()),
               options);
    const std::vector<double> y0(c_.size(), 0.0);
    QpProblem qp = Problem(y0);
    qp.penalty = 1e3;  // no multiplier near it: the shortcut is not elastic
    QpSolution solution;
    EXPECT_TRUE(solver_.Solve(qp, &solution)) << solver_.error();
    return solution;
  }
};

// 3 variables, 6 rows: all 12 repairs fail to settle the active set and the
// interior point takes over; giving up once 4 repairs in a row change no
// fewer rows than the fewest before saves most of those factorizations, and
// the interior point starts from the same prediction to the same solution.
// A block solve of the rows changed instead ends the shortcut there.
TEST_F(RepairsQp, ShortcutGivesUpRepairsThatCycle) {
  using namespace cycling_qp;
  g_.assign(kG, kG + kN);
  c_.assign(kC, kC + kM);
  hessian_.assign(kH, kH + kN);
  jacobian_.assign(&kJ[0][0], &kJ[0][0] + kM * kN);
  c_lower_.assign(kCLower, kCLower + kM);
  c_upper_.assign(kCUpper, kCUpper + kM);
  d_lower_.assign(3, -kInf);
  d_upper_.assign(3, kInf);

  const QpSolution all = Solve(0);
  ASSERT_FALSE(all.shortcut);
  ASSERT_TRUE(all.converged);
  const QpSolution stopped = Solve(QpOptions().shortcut_stall_repairs);
  ASSERT_FALSE(stopped.shortcut);
  ASSERT_TRUE(stopped.converged);
  // 13 equality QPs of one factorization each (H is positive definite)
  // against 5: the first one's repair changed the fewest rows, the 4 after
  // it no fewer.
  EXPECT_EQ(stopped.factorizations, all.factorizations - 8);
  EXPECT_EQ(stopped.d, all.d);
  EXPECT_EQ(stopped.y, all.y);

  // A block solve over the rows the repairs changed settles them: the
  // shortcut ends optimal, at the interior point's solution, and sooner.
  const QpSolution block = Solve(QpOptions().shortcut_stall_repairs, 1);
  EXPECT_TRUE(block.shortcut);
  EXPECT_LT(block.factorizations, stopped.factorizations);
  for (size_t j = 0; j < block.d.size(); ++j) {
    EXPECT_NEAR(block.d[j], all.d[j], 1e-8) << "variable " << j;
  }
  for (size_t i = 0; i < block.y.size(); ++i) {
    EXPECT_NEAR(block.y[i], all.y[i], 1e-8) << "row " << i;
  }
}

// 4 variables, 8 rows: the shortcut settles after 5 repairs, 2 of them in a
// row without a new fewest number of changes; the default rule keeps it,
// one that gave up after 2 such repairs would not.
TEST_F(RepairsQp, ShortcutKeepsRepairsThatSettle) {
  g_ = {1.4721824780848785, -0.67526351267145479, 1.8415047712397548,
        -1.3828180235122867};
  c_ = {0.18188246115110626,  -0.13866388893317813, -0.15547340298166479,
        -0.19368566239738583, 0.26747612874211713,  -0.19066586486593948,
        -0.27882703862363217, 0.24296567982351225};
  hessian_ = {0.58527566510936224, 0.89549486423410474, 0.60271265341680769,
              0.45405128761705632};
  jacobian_ = {
      -0.24922694724033323, -0.91649902263597616, -0.40439663570713169,
      -0.44251774705578639, -0.31018715537472197, 0.78892150365340252,
      -0.6723267755919643,  -0.39772656414634677, -0.048426944565184482,
      -0.50135670987265291, 0.87132322196211986,  0.4798374792596678,
      0.13667639570526391,  -0.40922264753442206, -0.87989990538857554,
      -0.50557096866003137, 0.16418012719385344,  0.65933560739392627,
      0.55751263962816089,  0.49169810049257734,  0.20168324958928352,
      0.76373296120611345,  0.83951339895467658,  0.82581791375675118,
      -0.33294662645466011, -0.63478515134072211, -0.79912726321687311,
      -0.62501227495398481, 0.27722435520723487,  -0.29026494111356926,
      0.39376282317858258,  -0.2768054938665836};
  c_lower_ = {-0.49417064019533469, -0.21733172548715529, -0.61640931721056735,
              -0.67831195585036896, -0.41912177566259518, -0.37906157667417439,
              -0.23296258064669001, -0.67325561600703243};
  c_upper_ = {0.39391100062736001, 0.61588329630924354, 0.57297909727237673,
              0.42788424204527487, 0.34741002777063229, 0.51923382933869544,
              0.54733314456593196, 0.61833960011616085};
  d_lower_.assign(4, -kInf);
  d_upper_.assign(4, kInf);

  const QpSolution kept = Solve(QpOptions().shortcut_stall_repairs);
  EXPECT_TRUE(kept.shortcut);
  EXPECT_EQ(kept.repairs, 5);
  EXPECT_EQ(kept.factorizations, 6);
  EXPECT_EQ(kept.d, Solve(0).d);
  EXPECT_FALSE(Solve(2).shortcut);
}

}  // namespace
}  // namespace walkopt
