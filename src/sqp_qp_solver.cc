#include "sqp_qp_solver.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "nonnegative_qp.h"

namespace walkopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBoundPush = 1e-2;  // IPOPT's bound_push / bound_frac
constexpr double kInitialMu = 1e-1;
constexpr double kFractionToBoundary = 0.995;
// Interior-point iterations without halving the error before giving up.
constexpr int kStallIterations = 10;
// Iterations without halving the error after which the interior point
// takes one step length for primal and dual variables again.
constexpr int kSeparateStepIterations = 3;
// Where the previous QP held an inequality row active, the interior point
// starts its slack this close to that bound (relative to max(1, |bound|))
// instead of kBoundPush inside: the row's barrier term then starts stiff.
// From kBoundPush every row starts soft, the convexification set at the
// first iterate must cover the Hessian's indefiniteness off the rows'
// null space (delta_w ~ 1e4 against order 1 on it, docs/performance.md),
// and the QPs after it inherit that delta_w. 1e-5 and 1e-9 measured alike.
constexpr double kActiveRowPush = 1e-7;
// A block solve costs a dense QP of its rows' multipliers, cubic in their
// number: larger blocks go to the interior point.
constexpr int kMaxBlockRows = 400;

double NormInf(const std::vector<double>& v) {
  double norm = 0.0;
  for (double x : v) norm = std::max(norm, std::abs(x));
  return norm;
}

double Distance(double value, double lower, double upper) {
  if (value < lower) return lower - value;
  if (value > upper) return value - upper;
  return 0.0;
}

// The interior of [lower, upper] pushed away from finite bounds, IPOPT-style.
double PushInside(double value, double lower, double upper) {
  const double width = upper - lower;
  double lo = lower, hi = upper;
  if (std::isfinite(lower)) {
    lo = lower + std::min(kBoundPush * std::max(1.0, std::abs(lower)),
                          std::isfinite(width) ? kBoundPush * width : kInf);
  }
  if (std::isfinite(upper)) {
    hi = upper - std::min(kBoundPush * std::max(1.0, std::abs(upper)),
                          std::isfinite(width) ? kBoundPush * width : kInf);
  }
  if (lo > hi) return 0.5 * (lower + upper);
  return std::min(std::max(value, lo), hi);
}

// Just inside the bound of [lower, upper] the previous QP held active
// (kActiveRowPush); `fallback` where that point is not inside.
double NearHeldBound(bool at_lower, double lower, double upper,
                     double fallback) {
  const double bound = at_lower ? lower : upper;
  const double offset = kActiveRowPush * std::max(1.0, std::abs(bound));
  const double s = at_lower ? bound + offset : bound - offset;
  return s > lower && s < upper ? s : fallback;
}

// Largest step in [0, 1] keeping w + alpha dw >= (1 - tau) w, w > 0.
void LimitStep(double w, double dw, double* alpha) {
  if (dw < 0.0) *alpha = std::min(*alpha, -kFractionToBoundary * w / dw);
}

// The triplet numbers of each row: entries[start[r] .. start[r + 1]).
void IndexTriplets(const std::vector<int>& rows, int count,
                   std::vector<int>* start, std::vector<int>* entries) {
  start->assign(count + 1, 0);
  for (int r : rows) ++(*start)[r + 1];
  for (int r = 0; r < count; ++r) (*start)[r + 1] += (*start)[r];
  std::vector<int> next(start->begin(), start->end() - 1);
  entries->resize(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) (*entries)[next[rows[k]]++] = k;
}

}  // namespace

void QpSolver::Initialize(const QpOptions& options, SqpKktSystem* kkt) {
  n_ = kkt->num_variables();
  m_ = kkt->num_constraints();
  options_ = options;
  kkt_ = kkt;
  row_type_.assign(m_, kFree);
  IndexTriplets(kkt->jacobian_rows(), m_, &row_start_, &row_entries_);
  ip_.Resize(n_, m_);
  ResetActiveSet();
}

void QpSolver::ResetActiveSet() {
  have_active_set_ = false;
  last_was_shortcut_ = false;
  last_was_interior_point_ = false;
  var_state_.assign(n_, kInactive);
  row_state_.assign(m_, kInactive);
}

void QpSolver::SetActiveSetFromMultipliers(const QpProblem& qp, const double* y,
                                           const double* z) {
  Classify(qp);
  for (int j = 0; j < n_; ++j) {
    if (var_state_[j] == kFixed) continue;
    var_state_[j] = kInactive;
    if (z[j] > 0.0 && std::isfinite(qp.d_lower[j])) var_state_[j] = kLower;
    if (z[j] < 0.0 && std::isfinite(qp.d_upper[j])) var_state_[j] = kUpper;
  }
  for (int i = 0; i < m_; ++i) {
    row_state_[i] = kInactive;
    if (row_type_[i] != kInequality) continue;
    if (y[i] < 0.0 && std::isfinite(qp.c_lower[i])) row_state_[i] = kLower;
    if (y[i] > 0.0 && std::isfinite(qp.c_upper[i])) row_state_[i] = kUpper;
  }
  have_active_set_ = true;
}

void QpSolver::HessianTimes(const double* hessian, const double* x,
                            double* y) const {
  const std::vector<int>& rows = kkt_->hessian_rows();
  const std::vector<int>& cols = kkt_->hessian_cols();
  std::fill(y, y + n_, 0.0);
  for (size_t k = 0; k < rows.size(); ++k) {
    const int r = rows[k], c = cols[k];
    y[r] += hessian[k] * x[c];
    if (r != c) y[c] += hessian[k] * x[r];
  }
}

void QpSolver::JacobianTimes(const double* jacobian, const double* x,
                             double* y) const {
  const std::vector<int>& rows = kkt_->jacobian_rows();
  const std::vector<int>& cols = kkt_->jacobian_cols();
  std::fill(y, y + m_, 0.0);
  // A row's triplets mostly come in runs: each run sums in a register, in
  // the triplets' order, instead of through memory at every entry.
  const size_t nnz = rows.size();
  for (size_t k = 0; k < nnz;) {
    const int r = rows[k];
    double sum = y[r];
    for (; k < nnz && rows[k] == r; ++k) sum += jacobian[k] * x[cols[k]];
    y[r] = sum;
  }
}

void QpSolver::JacobianTransposeTimes(const double* jacobian, const double* x,
                                      double* y) const {
  const std::vector<int>& rows = kkt_->jacobian_rows();
  const std::vector<int>& cols = kkt_->jacobian_cols();
  std::fill(y, y + n_, 0.0);
  for (size_t k = 0; k < rows.size(); ++k)
    y[cols[k]] += jacobian[k] * x[rows[k]];
}

void QpSolver::JacobianProducts(const double* jacobian, const double* d,
                                const double* y, double* jd,
                                double* jty) const {
  const std::vector<int>& rows = kkt_->jacobian_rows();
  const std::vector<int>& cols = kkt_->jacobian_cols();
  std::fill(jd, jd + m_, 0.0);
  std::fill(jty, jty + n_, 0.0);
  const size_t nnz = rows.size();
  for (size_t k = 0; k < nnz;) {
    const int r = rows[k];
    const double yr = y[r];
    double sum = jd[r];
    for (; k < nnz && rows[k] == r; ++k) {
      sum += jacobian[k] * d[cols[k]];
      jty[cols[k]] += jacobian[k] * yr;
    }
    jd[r] = sum;
  }
}

void QpSolver::Classify(const QpProblem& qp) {
  for (int i = 0; i < m_; ++i) {
    const bool lower = std::isfinite(qp.c_lower[i]);
    const bool upper = std::isfinite(qp.c_upper[i]);
    row_type_[i] = !lower && !upper                 ? kFree
                   : qp.c_lower[i] == qp.c_upper[i] ? kEquality
                                                    : kInequality;
  }
  for (int j = 0; j < n_; ++j) {
    if (qp.d_lower[j] == qp.d_upper[j]) var_state_[j] = kFixed;
  }
}

bool QpSolver::Solve(const QpProblem& qp, QpSolution* solution) {
  Classify(qp);
  solution->d.assign(n_, 0.0);
  solution->y.assign(m_, 0.0);
  solution->z.assign(n_, 0.0);
  solution->error = 0.0;
  solution->iterations = 0;
  solution->repairs = 0;
  solution->factorizations = 0;
  solution->shortcut = false;
  solution->converged = false;
  solution->required_penalty = 0.0;
  delta_w_ = qp.proximal;
  const int before = kkt_->num_factorizations();
  bool ok = false;
  if (options_.active_set_shortcut && SolveShortcut(qp, solution)) {
    ok = true;
  } else {
    ok = SolveInteriorPoint(qp, solution);
  }
  solution->factorizations = kkt_->num_factorizations() - before;
  if (ok) Finish(qp, solution);
  return ok;
}

// The QP's outputs that both methods share: violation and curvature.
void QpSolver::Finish(const QpProblem& qp, QpSolution* solution) {
  std::vector<double> jd(m_), hd(n_);
  JacobianTimes(qp.jacobian, solution->d.data(), jd.data());
  solution->linearized_violation = 0.0;
  for (int i = 0; i < m_; ++i) {
    solution->linearized_violation +=
        Distance(qp.c[i] + jd[i], qp.c_lower[i], qp.c_upper[i]);
  }
  HessianTimes(qp.hessian, solution->d.data(), hd.data());
  double curvature = 0.0;
  for (int j = 0; j < n_; ++j) {
    curvature += solution->d[j] * hd[j];
    if (var_state_[j] != kFixed || !solution->shortcut) {
      curvature += delta_w_ * solution->d[j] * solution->d[j];
    }
  }
  solution->curvature = curvature;
  solution->regularization = delta_w_;
}

bool QpSolver::SolveShortcut(const QpProblem& qp, QpSolution* solution) {
  last_was_shortcut_ = false;
  last_was_interior_point_ = false;
  const std::vector<char> var_state = var_state_, row_state = row_state_;
  const bool had_active_set = have_active_set_;
  double delta_w = qp.proximal;
  int repair = 0;
  // Repairs that stop lowering the number of changes cycle among a few
  // bounds and rows (a primal-dual active-set method converges only on
  // special QPs); on the walking step they rarely end optimal after that.
  int fewest_changes = std::numeric_limits<int>::max(), fewest_at = 0;
  changed_rows_.assign(m_, 0);
  for (;; ++repair) {
    int changes = 0;
    EqpOutcome outcome = SolveEqualityQp(qp, delta_w, solution, &changes);
    if (outcome == EqpOutcome::kOptimal) break;
    if (changes < fewest_changes) {
      fewest_changes = changes;
      fewest_at = repair;
    }
    const bool cycling = options_.shortcut_stall_repairs > 0 &&
                         repair - fewest_at >= options_.shortcut_stall_repairs;
    if (cycling && outcome == EqpOutcome::kRepaired &&
        options_.shortcut_block_solves > 0) {
      outcome = SolveBlocks(qp, solution, &repair);
      if (outcome == EqpOutcome::kOptimal) break;
    }
    if (outcome == EqpOutcome::kFailed || cycling ||
        repair == options_.max_shortcut_repairs) {
      var_state_ = var_state;
      row_state_ = row_state;
      have_active_set_ = had_active_set;
      return false;
    }
    delta_w = delta_w_;
  }
  std::vector<double>& d = solution->d;
  for (int j = 0; j < n_; ++j) {
    d[j] = std::min(std::max(d[j], qp.d_lower[j]), qp.d_upper[j]);
  }
  solution->required_penalty = NormInf(solution->y);
  solution->repairs = repair;
  solution->shortcut = true;
  solution->converged = true;
  last_was_shortcut_ = true;
  return true;
}

// Without a previous QP the prediction is: equalities active, nothing else.
void QpSolver::ShortcutActiveSet(std::vector<char>* fixed,
                                 std::vector<char>* dropped) const {
  for (int j = 0; j < n_; ++j) {
    (*fixed)[j] = var_state_[j] == kFixed ||
                  (have_active_set_ && var_state_[j] != kInactive);
  }
  for (int i = 0; i < m_; ++i) {
    (*dropped)[i] = row_type_[i] == kFree ||
                    (row_type_[i] == kInequality &&
                     (!have_active_set_ || row_state_[i] == kInactive));
  }
}

// One equality QP on the predicted active set. When its solution is not
// optimal for the full QP, the prediction is repaired where it failed
// (a primal-dual active-set step: violated bounds and rows join, held ones
// whose multipliers have the wrong sign leave) and kRepaired returned;
// kFailed when the solve broke down or a multiplier exceeds what the
// penalty allows (an elastic QP, for the interior point).
QpSolver::EqpOutcome QpSolver::SolveEqualityQp(const QpProblem& qp,
                                               double delta_w,
                                               QpSolution* solution,
                                               int* changes) {
  *changes = 0;
  EqpSystem eqp;
  if (!SolveOnPrediction(qp, delta_w, &eqp)) return EqpOutcome::kFailed;
  TakeStep(eqp, solution);
  return CheckOptimality(qp, solution, changes);
}

// The step and multipliers of the equality QP's solution.
void QpSolver::TakeStep(const EqpSystem& eqp, QpSolution* solution) const {
  for (int j = 0; j < n_; ++j) solution->d[j] = eqp.solution[j];
  for (int i = 0; i < m_; ++i) {
    solution->y[i] =
        eqp.y_base[i] + (eqp.dropped[i] ? 0.0 : eqp.solution[n_ + i]);
  }
}

// The KKT system of the equality QP on the predicted active set, factorized
// and solved for the step and the multipliers' change (the fixed
// variables' entries of the solution set to their bounds).
bool QpSolver::SolveOnPrediction(const QpProblem& qp, double delta_w,
                                 EqpSystem* eqp) {
  eqp->fixed.assign(n_, 0);
  eqp->dropped.assign(m_, 0);
  ShortcutActiveSet(&eqp->fixed, &eqp->dropped);
  const std::vector<char>& fixed = eqp->fixed;
  const std::vector<char>& dropped = eqp->dropped;
  std::vector<double> d_fixed(n_, 0.0), target(m_, 0.0);
  eqp->y_base.assign(m_, 0.0);
  for (int j = 0; j < n_; ++j) {
    if (!fixed[j]) continue;
    d_fixed[j] = var_state_[j] == kUpper ? qp.d_upper[j] : qp.d_lower[j];
    if (!std::isfinite(d_fixed[j])) return false;
  }
  for (int i = 0; i < m_; ++i) {
    if (dropped[i]) continue;
    const bool upper = row_type_[i] == kInequality && row_state_[i] == kUpper;
    target[i] = upper ? qp.c_upper[i] : qp.c_lower[i];
    eqp->y_base[i] = qp.y[i];
  }

  SqpKktSystem::Values values;
  values.hessian = qp.hessian;
  values.jacobian = qp.jacobian;
  values.fixed = fixed.data();
  values.dropped = dropped.data();
  if (!kkt_->Factorize(values, delta_w)) {
    error_ = kkt_->error();
    return false;
  }
  delta_w_ = kkt_->hessian_regularization();

  std::vector<double> rhs(n_ + m_), hd(n_), jty(n_), jd(m_);
  HessianTimes(qp.hessian, d_fixed.data(), hd.data());
  JacobianProducts(qp.jacobian, d_fixed.data(), eqp->y_base.data(), jd.data(),
                   jty.data());
  for (int j = 0; j < n_; ++j) {
    rhs[j] = fixed[j] ? d_fixed[j] : -(qp.g[j] + hd[j] + jty[j]);
  }
  for (int i = 0; i < m_; ++i) {
    rhs[n_ + i] = dropped[i] ? 0.0 : -(qp.c[i] + jd[i] - target[i]);
  }
  eqp->solution.resize(n_ + m_);
  if (!kkt_->Solve(rhs.data(), eqp->solution.data())) return false;
  for (int j = 0; j < n_; ++j) {
    if (fixed[j]) eqp->solution[j] = d_fixed[j];
  }
  return true;
}

// Whether the step and multipliers in `solution` solve the full QP on the
// predicted active set; where not, the prediction is repaired.
QpSolver::EqpOutcome QpSolver::CheckOptimality(const QpProblem& qp,
                                               QpSolution* solution,
                                               int* changes) {
  std::vector<char> fixed(n_, 0), dropped(m_, 0);
  ShortcutActiveSet(&fixed, &dropped);
  const std::vector<double>& d = solution->d;
  const std::vector<double>& y = solution->y;
  std::vector<double>& z = solution->z;
  std::vector<double> hd(n_), jty(n_), jd(m_);
  HessianTimes(qp.hessian, d.data(), hd.data());
  JacobianProducts(qp.jacobian, d.data(), y.data(), jd.data(), jty.data());
  double scale = 1.0;
  for (int j = 0; j < n_; ++j) scale = std::max(scale, std::abs(qp.g[j]));
  for (int j = 0; j < n_; ++j) {
    z[j] = fixed[j] ? qp.g[j] + hd[j] + jty[j] : 0.0;
  }
  // |y| <= rho or, up to max_shortcut_penalty, the larger penalty max |y|
  // that the caller then adopts (the multipliers of rows that were
  // inconsistent in the previous, elastic QP start on the box |y| = rho and
  // may move just beyond it); no repair can fix a larger multiplier.
  for (int i = 0; i < m_; ++i) {
    if (std::abs(y[i]) > std::max(qp.penalty, qp.max_shortcut_penalty)) {
      return EqpOutcome::kFailed;
    }
  }
  *changes = Repair(qp, fixed, dropped, jd, scale, *solution);
  return *changes > 0 ? EqpOutcome::kRepaired : EqpOutcome::kOptimal;
}

// Up to shortcut_block_solves block solves in a row, each over every row
// the repairs of this QP have changed so far.
QpSolver::EqpOutcome QpSolver::SolveBlocks(const QpProblem& qp,
                                           QpSolution* solution, int* repair) {
  EqpOutcome outcome = EqpOutcome::kRepaired;
  for (int block = 0; block < options_.shortcut_block_solves &&
                      outcome == EqpOutcome::kRepaired;
       ++block) {
    std::vector<int> rows;
    for (int i = 0; i < m_; ++i) {
      if (changed_rows_[i]) rows.push_back(i);
    }
    if (static_cast<int>(rows.size()) > kMaxBlockRows) {
      return EqpOutcome::kFailed;
    }
    int changes = 0;
    outcome = SolveBlock(qp, rows, solution, &changes);
    ++*repair;
  }
  return outcome;
}

// The repairs that cycle change the same rows back and forth. A block
// solve settles those rows at once: with them dropped and every other
// bound and row held as predicted (the matrix K0, one factorization), the
// step is an affine function of their multipliers y_B,
// d = d0 - K0^-1 A_B' y_B, and their values v = v0 - M y_B with the Schur
// complement M = A_B K0^-1 A_B' positive semidefinite (from sparse forward
// solves, KktSolver::InverseGram); y_B then minimizes the dual of the QP
// on the block,
//   1/2 y'My - v0'y + sum_i (u_i max(y_i, 0) + l_i min(y_i, 0)),
// a dense QP over the parts y+ and y- >= 0 of y at the finite bounds, and
// one more solve gives d.
QpSolver::EqpOutcome QpSolver::SolveBlock(const QpProblem& qp,
                                          const std::vector<int>& rows,
                                          QpSolution* solution, int* changes) {
  *changes = 0;
  for (int i : rows) row_state_[i] = kInactive;
  have_active_set_ = true;
  EqpSystem eqp;
  // The delta_w the last equality QP of this QP needed.
  if (!SolveOnPrediction(qp, delta_w_, &eqp)) return EqpOutcome::kFailed;

  const int k = rows.size();
  const std::vector<int>& cols = kkt_->jacobian_cols();
  // The block's rows as columns of the bordered KKT matrix: their entries
  // on the variables the prediction leaves free.
  std::vector<SparseVector> border(k);
  for (int b = 0; b < k; ++b) {
    for (int e = row_start_[rows[b]]; e < row_start_[rows[b] + 1]; ++e) {
      const int t = row_entries_[e];
      if (!eqp.fixed[cols[t]]) border[b].emplace_back(cols[t], qp.jacobian[t]);
    }
  }
  std::vector<double> gram;
  if (!kkt_->InverseGram(border, &gram)) return EqpOutcome::kFailed;
  Eigen::MatrixXd m_matrix =
      Eigen::Map<const Eigen::MatrixXd>(gram.data(), k, k);
  m_matrix = 0.5 * (m_matrix + m_matrix.transpose()).eval();
  Eigen::VectorXd v0(k);
  for (int a = 0; a < k; ++a) {
    double v = qp.c[rows[a]];
    for (int e = row_start_[rows[a]]; e < row_start_[rows[a] + 1]; ++e) {
      const int t = row_entries_[e];
      v += qp.jacobian[t] * eqp.solution[cols[t]];
    }
    v0(a) = v;
  }
  const Eigen::VectorXd y_block = SolveBlockDual(qp, rows, m_matrix, v0);

  // d = d0 - K0^-1 A_B' y_B, and the held rows' multipliers with it.
  std::vector<double> rhs(n_ + m_, 0.0), shift(n_ + m_);
  for (int b = 0; b < k; ++b) {
    for (const auto& [j, value] : border[b]) rhs[j] += value * y_block(b);
  }
  if (!kkt_->Solve(rhs.data(), shift.data())) return EqpOutcome::kFailed;
  for (int r = 0; r < n_ + m_; ++r) {
    if (r >= n_ || !eqp.fixed[r]) eqp.solution[r] -= shift[r];
  }
  TakeStep(eqp, solution);
  for (int a = 0; a < k; ++a) {
    solution->y[rows[a]] = y_block(a);
    row_state_[rows[a]] = y_block(a) > 0.0   ? kUpper
                          : y_block(a) < 0.0 ? kLower
                                             : kInactive;
  }
  return CheckOptimality(qp, solution, changes);
}

// The block's multipliers from the dense dual QP, split into nonnegative
// parts (y+ at the finite upper bounds, y- at the finite lower ones) and
// regularized slightly, since M is singular on dependent rows.
Eigen::VectorXd QpSolver::SolveBlockDual(const QpProblem& qp,
                                         const std::vector<int>& rows,
                                         const Eigen::MatrixXd& m_matrix,
                                         const Eigen::VectorXd& v0) const {
  std::vector<int> part_row;
  std::vector<double> part_sign, part_bound;
  for (size_t a = 0; a < rows.size(); ++a) {
    const int i = rows[a];
    if (std::isfinite(qp.c_upper[i])) {
      part_row.push_back(a), part_sign.push_back(1.0);
      part_bound.push_back(qp.c_upper[i]);
    }
    if (std::isfinite(qp.c_lower[i])) {
      part_row.push_back(a), part_sign.push_back(-1.0);
      part_bound.push_back(-qp.c_lower[i]);
    }
  }
  const int parts = part_row.size();
  double diagonal = 1e-300;  // of M, the scale of its regularization
  for (int a = 0; a < m_matrix.rows(); ++a) {
    diagonal = std::max(diagonal, m_matrix(a, a));
  }
  Eigen::MatrixXd q_matrix(parts, parts);
  Eigen::VectorXd q(parts);
  for (int r = 0; r < parts; ++r) {
    for (int c = 0; c < parts; ++c) {
      q_matrix(r, c) =
          part_sign[r] * part_sign[c] * m_matrix(part_row[r], part_row[c]);
    }
    q_matrix(r, r) += 1e-10 * diagonal;
    q(r) = -part_sign[r] * v0(part_row[r]) + part_bound[r];
  }
  const Eigen::VectorXd x = MinimizeOverNonnegative(q_matrix, q);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(rows.size());
  for (int r = 0; r < parts; ++r) y(part_row[r]) += part_sign[r] * x(r);
  return y;
}

// Optimal for the full QP, given |y| within the penalty? Primal
// feasibility of what was dropped and signs of the multipliers of what was
// held. Where not, the prediction is changed there; returns the number of
// changes (0: optimal).
int QpSolver::Repair(const QpProblem& qp, const std::vector<char>& fixed,
                     const std::vector<char>& dropped,
                     const std::vector<double>& jd, double scale,
                     const QpSolution& solution) {
  const std::vector<double>& d = solution.d;
  const std::vector<double>& y = solution.y;
  const std::vector<double>& z = solution.z;
  std::vector<char> var_state = var_state_, row_state = row_state_;
  if (!have_active_set_) {
    for (int j = 0; j < n_; ++j) {
      if (var_state[j] != kFixed) var_state[j] = kInactive;
    }
    row_state.assign(m_, kInactive);
  }
  int changes = 0;
  auto change = [&changes](char* state, char value) {
    *state = value;
    ++changes;
  };
  const double dual_tol = 1e-9 * scale;
  for (int j = 0; j < n_; ++j) {
    const double tol = 1e-10 * (1.0 + std::abs(d[j]));
    if (!fixed[j]) {
      if (d[j] < qp.d_lower[j] - tol) change(&var_state[j], kLower);
      if (d[j] > qp.d_upper[j] + tol) change(&var_state[j], kUpper);
    } else if ((var_state[j] == kLower && z[j] < -dual_tol) ||
               (var_state[j] == kUpper && z[j] > dual_tol)) {
      change(&var_state[j], kInactive);
    }
  }
  for (int i = 0; i < m_; ++i) {
    if (row_type_[i] != kInequality) continue;
    const double value = qp.c[i] + jd[i];
    if (dropped[i]) {
      const double tol_lo = 1e-9 * std::max(1.0, std::abs(qp.c_lower[i]));
      const double tol_up = 1e-9 * std::max(1.0, std::abs(qp.c_upper[i]));
      if (value < qp.c_lower[i] - tol_lo) change(&row_state[i], kLower);
      if (value > qp.c_upper[i] + tol_up) change(&row_state[i], kUpper);
    } else if ((row_state[i] == kLower && y[i] > dual_tol) ||
               (row_state[i] == kUpper && y[i] < -dual_tol)) {
      change(&row_state[i], kInactive);
    }
    if (row_state[i] != row_state_[i]) changed_rows_[i] = 1;
  }
  if (changes > 0) {
    var_state_ = var_state;
    row_state_ = row_state;
    have_active_set_ = true;
  }
  return changes;
}

bool QpSolver::FactorizeOnPredictedActiveSet(const QpProblem& qp) {
  std::vector<char> fixed(n_, 0), dropped(m_, 0);
  for (int j = 0; j < n_; ++j) fixed[j] = var_state_[j] != kInactive;
  for (int i = 0; i < m_; ++i) {
    dropped[i] = row_type_[i] == kFree ||
                 (row_type_[i] == kInequality && row_state_[i] == kInactive);
  }
  SqpKktSystem::Values values;
  values.hessian = qp.hessian;
  values.jacobian = qp.jacobian;
  values.fixed = fixed.data();
  values.dropped = dropped.data();
  last_was_interior_point_ = false;  // one correction per interior-point QP
  return kkt_->Factorize(values, qp.proximal);
}

bool QpSolver::SecondOrderCorrection(const QpProblem& qp, const double* c_trial,
                                     const std::vector<double>& d,
                                     std::vector<double>* corrected) {
  if (!last_was_shortcut_ && !last_was_interior_point_) return false;
  // After the interior point, the equality QP on the active set its
  // solution predicts (converged or not) is factorized for the correction:
  // one factorization, so that its steps are corrected too.
  const bool from_interior_point = !last_was_shortcut_;
  if (from_interior_point && !FactorizeOnPredictedActiveSet(qp)) return false;
  std::vector<double> rhs(n_ + m_, 0.0), sol(n_ + m_);
  for (int i = 0; i < m_; ++i) {
    char state = row_type_[i] == kEquality ? char(kLower) : row_state_[i];
    if (row_type_[i] == kFree || (row_type_[i] == kInequality &&
                                  !have_active_set_ && !from_interior_point)) {
      state = kInactive;
    }
    if (state == kInactive) continue;
    const double target = state == kUpper ? qp.c_upper[i] : qp.c_lower[i];
    rhs[n_ + i] = -(c_trial[i] - target);
  }
  if (!kkt_->Solve(rhs.data(), sol.data())) return false;
  corrected->resize(n_);
  for (int j = 0; j < n_; ++j) {
    (*corrected)[j] =
        std::min(std::max(d[j] + sol[j], qp.d_lower[j]), qp.d_upper[j]);
  }
  return true;
}

namespace {

struct StepLengths {
  double primal = 1.0, dual = 1.0;
};

}  // namespace

void QpSolver::IpState::Resize(int n, int m) {
  for (auto* v : {&d, &zl, &zu, &wl, &wu}) v->assign(n, 0.0);
  for (auto* v : {&y, &s, &zsl, &zsu, &wsl, &wsu, &p, &zp, &q, &zq}) {
    v->assign(m, 0.0);
  }
}

void QpSolver::IpWorkspace::Resize(int n, int m) {
  for (auto* state : {&x, &dx, &aff, &least}) state->Resize(n, m);
  fixed.assign(n, 0);
  dropped.assign(m, 0);
  for (auto* v : {&rd, &hd, &jty, &sigma_d, &tl, &tu}) v->assign(n, 0.0);
  for (auto* v : {&lin, &rs, &rp, &rq, &rc, &jd, &dual_diag, &tsl, &tsu, &tp,
                  &tq, &bp, &bq, &bs, &sig_p, &sig_q, &sig_s}) {
    v->assign(m, 0.0);
  }
  rhs.assign(n + m, 0.0);
  sol.assign(n + m, 0.0);
}

bool QpSolver::SolveInteriorPoint(const QpProblem& qp, QpSolution* solution) {
  last_was_shortcut_ = false;
  last_was_interior_point_ = false;
  const int n = n_, m = m_;
  const double rho = qp.penalty;
  const double* l = qp.d_lower;
  const double* u = qp.d_upper;
  const double* cl = qp.c_lower;
  const double* cu = qp.c_upper;
  std::vector<char>& fixed = ip_.fixed;
  std::vector<char>& dropped = ip_.dropped;
  for (int j = 0; j < n; ++j) fixed[j] = var_state_[j] == kFixed;
  for (int i = 0; i < m; ++i) dropped[i] = row_type_[i] == kFree;
  auto has_s = [&](int i) { return row_type_[i] == kInequality; };
  auto active_row = [&](int i) { return row_type_[i] != kFree; };

  // Starting point: d pushed inside its bounds, s inside the row bounds,
  // p and q absorbing the rest so the rows start satisfied. A row the
  // previous QP held starts with s next to that bound and p, q at their
  // floor instead: its residual is left to the Newton steps, which move d
  // onto the row. Absorbed, the row's distance from the bound would start
  // its elastic variable relaxed, the multiplier would head for the wrong
  // end of [-rho, rho], and the steps jam against the stiff slack.
  // Every entry of dx, aff and least is written before it is read; x
  // starts at zero, which fixed variables and free rows keep.
  IpState &x = ip_.x, &dx = ip_.dx, &aff = ip_.aff;
  x.Resize(n, m);
  // A stalled solve returns its least-error iterate: the iterations after
  // it may have wandered off (a jam against a slack's bound). The step
  // from it writes into the other buffers, so it is kept without a copy.
  IpState& least = ip_.least;
  bool recorded = false, x_is_least = false;
  const double mu0 = kInitialMu;
  for (int j = 0; j < n; ++j) {
    if (fixed[j]) continue;
    x.d[j] = PushInside(0.0, l[j], u[j]);
    if (std::isfinite(l[j])) {
      x.wl[j] = x.d[j] - l[j];
      x.zl[j] = mu0 / x.wl[j];
    }
    if (std::isfinite(u[j])) {
      x.wu[j] = u[j] - x.d[j];
      x.zu[j] = mu0 / x.wu[j];
    }
  }
  std::vector<double>& lin = ip_.lin;
  JacobianTimes(qp.jacobian, x.d.data(), lin.data());
  const double theta = std::max(mu0 / rho, 1e-10);
  for (int i = 0; i < m; ++i) {
    if (!active_row(i)) continue;
    lin[i] += qp.c[i];
    double s = cl[i];
    const bool held =
        has_s(i) && have_active_set_ && row_state_[i] != kInactive;
    if (has_s(i)) {
      s = PushInside(lin[i], cl[i], cu[i]);
      if (held) s = NearHeldBound(row_state_[i] == kLower, cl[i], cu[i], s);
      if (std::isfinite(cl[i])) {
        x.wsl[i] = s - cl[i];
        x.zsl[i] = mu0 / x.wsl[i];
      }
      if (std::isfinite(cu[i])) {
        x.wsu[i] = cu[i] - s;
        x.zsu[i] = mu0 / x.wsu[i];
      }
    }
    x.s[i] = s;
    const double v = held ? 0.0 : lin[i] - s;
    x.p[i] = std::max(v, 0.0) + theta;
    x.q[i] = std::max(-v, 0.0) + theta;
    x.zp[i] = rho;
    x.zq[i] = rho;
  }

  double g_norm = 1.0, c_norm = 1.0;
  for (int j = 0; j < n; ++j) g_norm = std::max(g_norm, std::abs(qp.g[j]));
  for (int i = 0; i < m; ++i) c_norm = std::max(c_norm, std::abs(qp.c[i]));
  const double tol_primal = options_.primal_tolerance * c_norm;

  std::vector<double>&rd = ip_.rd, &rs = ip_.rs, &rp = ip_.rp, &rq = ip_.rq,
  &rc = ip_.rc;
  std::vector<double>&hd = ip_.hd, &jty = ip_.jty, &jd = ip_.jd;
  std::vector<double>&sigma_d = ip_.sigma_d, &dual_diag = ip_.dual_diag,
  &rhs = ip_.rhs, &sol = ip_.sol;
  // Per-pair complementarity targets of the current Newton system.
  std::vector<double>&tl = ip_.tl, &tu = ip_.tu, &tsl = ip_.tsl, &tsu = ip_.tsu,
  &tp = ip_.tp, &tq = ip_.tq;
  std::vector<double>&bp = ip_.bp, &bq = ip_.bq, &bs = ip_.bs;
  std::vector<double>&sig_p = ip_.sig_p, &sig_q = ip_.sig_q, &sig_s = ip_.sig_s;

  // On dependent active rows, whose diagonal D falls far below delta_c, a
  // residual without the center's term would leave delta_c |dy| behind at
  // every iteration, and the multipliers would drift instead of the
  // residual vanishing.
  const double delta_c = kkt_->constraint_regularization();
  auto residuals = [&](double* mu) {
    HessianTimes(qp.hessian, x.d.data(), hd.data());
    JacobianProducts(qp.jacobian, x.d.data(), x.y.data(), jd.data(),
                     jty.data());
    double sum = 0.0;
    int pairs = 0;
    for (int j = 0; j < n; ++j) {
      if (fixed[j]) {
        rd[j] = 0.0;
        continue;
      }
      rd[j] = qp.g[j] + hd[j] + delta_w_ * x.d[j] + jty[j] - x.zl[j] + x.zu[j];
      if (std::isfinite(l[j])) sum += x.zl[j] * (x.wl[j]), ++pairs;
      if (std::isfinite(u[j])) sum += x.zu[j] * (x.wu[j]), ++pairs;
    }
    for (int i = 0; i < m; ++i) {
      rs[i] = rp[i] = rq[i] = rc[i] = 0.0;
      if (!active_row(i)) continue;
      rp[i] = rho - x.y[i] - x.zp[i];
      rq[i] = rho + x.y[i] - x.zq[i];
      rc[i] = qp.c[i] + jd[i] - x.p[i] + x.q[i] - x.s[i] -
              delta_c * (x.y[i] - qp.y[i]);
      sum += x.p[i] * x.zp[i] + x.q[i] * x.zq[i];
      pairs += 2;
      if (has_s(i)) {
        rs[i] = -x.y[i] - x.zsl[i] + x.zsu[i];
        if (std::isfinite(cl[i])) sum += x.zsl[i] * (x.wsl[i]), ++pairs;
        if (std::isfinite(cu[i])) sum += x.zsu[i] * (x.wsu[i]), ++pairs;
      }
    }
    *mu = pairs > 0 ? sum / pairs : 0.0;
    return pairs;
  };

  // The Newton direction for complementarity target sigma_mu; with
  // `corrector`, Mehrotra's second-order term from the affine direction.
  // The corrector keeps the predictor's matrix (Sigma and D depend on x
  // alone), so only the predictor computes sigma_d, sig_* and dual_diag.
  auto direction = [&](double sigma_mu, const IpState* corrector) {
    const bool predictor = corrector == nullptr;
    for (int j = 0; j < n; ++j) {
      if (predictor) sigma_d[j] = 0.0;
      if (fixed[j]) {
        rhs[j] = 0.0;
        continue;
      }
      double b = rd[j];
      if (std::isfinite(l[j])) {
        const double w = x.wl[j];
        tl[j] = sigma_mu - w * x.zl[j] -
                (corrector ? corrector->d[j] * corrector->zl[j] : 0.0);
        if (predictor) sigma_d[j] += x.zl[j] / w;
        b -= tl[j] / w;
      }
      if (std::isfinite(u[j])) {
        const double w = x.wu[j];
        tu[j] = sigma_mu - w * x.zu[j] -
                (corrector ? -corrector->d[j] * corrector->zu[j] : 0.0);
        if (predictor) sigma_d[j] += x.zu[j] / w;
        b += tu[j] / w;
      }
      rhs[j] = -b;
    }
    for (int i = 0; i < m; ++i) {
      if (predictor) dual_diag[i] = 0.0;
      rhs[n + i] = 0.0;
      if (!active_row(i)) continue;
      double r = -rc[i];
      tp[i] = sigma_mu - x.p[i] * x.zp[i] -
              (corrector ? corrector->p[i] * corrector->zp[i] : 0.0);
      if (predictor) sig_p[i] = x.zp[i] / x.p[i];
      bp[i] = rp[i] - tp[i] / x.p[i];
      tq[i] = sigma_mu - x.q[i] * x.zq[i] -
              (corrector ? corrector->q[i] * corrector->zq[i] : 0.0);
      if (predictor) sig_q[i] = x.zq[i] / x.q[i];
      bq[i] = rq[i] - tq[i] / x.q[i];
      double diag = 0.0;
      if (predictor) diag = 1.0 / sig_p[i] + 1.0 / sig_q[i];
      r += -bp[i] / sig_p[i] + bq[i] / sig_q[i];
      if (has_s(i)) {
        double sig = 0.0, b = rs[i];
        if (std::isfinite(cl[i])) {
          const double w = x.wsl[i];
          tsl[i] = sigma_mu - w * x.zsl[i] -
                   (corrector ? corrector->s[i] * corrector->zsl[i] : 0.0);
          if (predictor) sig += x.zsl[i] / w;
          b -= tsl[i] / w;
        }
        if (std::isfinite(cu[i])) {
          const double w = x.wsu[i];
          tsu[i] = sigma_mu - w * x.zsu[i] -
                   (corrector ? -corrector->s[i] * corrector->zsu[i] : 0.0);
          if (predictor) sig += x.zsu[i] / w;
          b += tsu[i] / w;
        }
        if (predictor) {
          sig_s[i] = sig;
          diag += 1.0 / sig;
        }
        bs[i] = b;
        r -= b / sig_s[i];
      }
      if (predictor) dual_diag[i] = diag;
      rhs[n + i] = r;
    }
  };

  auto recover = [&](IpState* out) {
    for (int j = 0; j < n; ++j) {
      out->d[j] = fixed[j] ? 0.0 : sol[j];
      out->zl[j] = out->zu[j] = 0.0;
      if (fixed[j]) continue;
      if (std::isfinite(l[j])) {
        out->zl[j] = (tl[j] - x.zl[j] * out->d[j]) / (x.wl[j]);
      }
      if (std::isfinite(u[j])) {
        out->zu[j] = (tu[j] + x.zu[j] * out->d[j]) / (x.wu[j]);
      }
    }
    for (int i = 0; i < m; ++i) {
      out->y[i] = out->s[i] = out->p[i] = out->q[i] = 0.0;
      out->zsl[i] = out->zsu[i] = out->zp[i] = out->zq[i] = 0.0;
      if (!active_row(i)) continue;
      const double dy = sol[n + i];
      out->y[i] = dy;
      out->p[i] = -(bp[i] - dy) / sig_p[i];
      out->q[i] = -(bq[i] + dy) / sig_q[i];
      out->zp[i] = (tp[i] - x.zp[i] * out->p[i]) / x.p[i];
      out->zq[i] = (tq[i] - x.zq[i] * out->q[i]) / x.q[i];
      if (has_s(i)) {
        const double ds = -(bs[i] - dy) / sig_s[i];
        out->s[i] = ds;
        if (std::isfinite(cl[i])) {
          out->zsl[i] = (tsl[i] - x.zsl[i] * ds) / (x.wsl[i]);
        }
        if (std::isfinite(cu[i])) {
          out->zsu[i] = (tsu[i] + x.zsu[i] * ds) / (x.wsu[i]);
        }
      }
    }
  };

  // The fraction-to-boundary step lengths along dir: primal (d, s, p, q
  // and the bounds' slacks) and dual (the multipliers), or one for both.
  auto max_step = [&](const IpState& dir, bool separate) {
    StepLengths a;
    for (int j = 0; j < n; ++j) {
      if (fixed[j]) continue;
      if (std::isfinite(l[j])) {
        LimitStep(x.wl[j], dir.d[j], &a.primal);
        LimitStep(x.zl[j], dir.zl[j], &a.dual);
      }
      if (std::isfinite(u[j])) {
        LimitStep(x.wu[j], -dir.d[j], &a.primal);
        LimitStep(x.zu[j], dir.zu[j], &a.dual);
      }
    }
    for (int i = 0; i < m; ++i) {
      if (!active_row(i)) continue;
      LimitStep(x.p[i], dir.p[i], &a.primal);
      LimitStep(x.zp[i], dir.zp[i], &a.dual);
      LimitStep(x.q[i], dir.q[i], &a.primal);
      LimitStep(x.zq[i], dir.zq[i], &a.dual);
      if (!has_s(i)) continue;
      if (std::isfinite(cl[i])) {
        LimitStep(x.wsl[i], dir.s[i], &a.primal);
        LimitStep(x.zsl[i], dir.zsl[i], &a.dual);
      }
      if (std::isfinite(cu[i])) {
        LimitStep(x.wsu[i], -dir.s[i], &a.primal);
        LimitStep(x.zsu[i], dir.zsu[i], &a.dual);
      }
    }
    if (!separate) a.primal = a.dual = std::min(a.primal, a.dual);
    return a;
  };

  // Complementarity after the steps a along dir (Mehrotra's mu_aff).
  auto mu_after = [&](const IpState& dir, const StepLengths& a) {
    double sum = 0.0;
    int pairs = 0;
    auto add = [&](double w, double dw, double z, double dz) {
      sum += (w + a.primal * dw) * (z + a.dual * dz);
      ++pairs;
    };
    for (int j = 0; j < n; ++j) {
      if (fixed[j]) continue;
      if (std::isfinite(l[j])) add(x.wl[j], dir.d[j], x.zl[j], dir.zl[j]);
      if (std::isfinite(u[j])) add(x.wu[j], -dir.d[j], x.zu[j], dir.zu[j]);
    }
    for (int i = 0; i < m; ++i) {
      if (!active_row(i)) continue;
      add(x.p[i], dir.p[i], x.zp[i], dir.zp[i]);
      add(x.q[i], dir.q[i], x.zq[i], dir.zq[i]);
      if (!has_s(i)) continue;
      if (std::isfinite(cl[i])) add(x.wsl[i], dir.s[i], x.zsl[i], dir.zsl[i]);
      if (std::isfinite(cu[i])) add(x.wsu[i], -dir.s[i], x.zsu[i], dir.zsu[i]);
    }
    return pairs > 0 ? sum / pairs : 0.0;
  };

  // x += a dir; when x is the least-error iterate, the buffers swap first
  // and x = least + a dir.
  auto update = [&](const IpState& dir, const StepLengths& a) {
    const bool keep = x_is_least;
    if (keep) std::swap(x, least);
    x_is_least = false;
    const IpState& from = keep ? least : x;
    auto axpy = [](const std::vector<double>& b, double alpha,
                   const std::vector<double>& v, std::vector<double>* out) {
      for (size_t k = 0; k < v.size(); ++k) (*out)[k] = b[k] + alpha * v[k];
    };
    const double ap = a.primal, ad = a.dual;
    axpy(from.d, ap, dir.d, &x.d);
    // Slacks are updated, never recomputed as differences: near an active
    // bound, s - c_l would lose every digit.
    axpy(from.wl, ap, dir.d, &x.wl);
    axpy(from.wu, -ap, dir.d, &x.wu);
    axpy(from.wsl, ap, dir.s, &x.wsl);
    axpy(from.wsu, -ap, dir.s, &x.wsu);
    axpy(from.zl, ad, dir.zl, &x.zl);
    axpy(from.zu, ad, dir.zu, &x.zu);
    axpy(from.y, ad, dir.y, &x.y);
    axpy(from.s, ap, dir.s, &x.s);
    axpy(from.zsl, ad, dir.zsl, &x.zsl);
    axpy(from.zsu, ad, dir.zsu, &x.zsu);
    axpy(from.p, ap, dir.p, &x.p);
    axpy(from.zp, ad, dir.zp, &x.zp);
    axpy(from.q, ap, dir.q, &x.q);
    axpy(from.zq, ad, dir.zq, &x.zq);
  };

  SqpKktSystem::Values values;
  values.hessian = qp.hessian;
  values.jacobian = qp.jacobian;
  values.primal_diagonal = sigma_d.data();
  values.dual_diagonal = dual_diag.data();
  values.fixed = fixed.data();
  values.dropped = dropped.data();

  bool converged = false;
  bool separate = true;
  int iteration = 0;
  double best_error = std::numeric_limits<double>::infinity();
  int best_iteration = 0;
  for (; iteration < options_.max_iterations; ++iteration) {
    double mu = 0.0;
    const int pairs = residuals(&mu);
    const double err_primal = NormInf(rc);
    const double y_norm = NormInf(x.y);
    const double tol_dual =
        std::max(options_.tolerance, qp.tolerance) * std::max(g_norm, y_norm);
    // rho - y - z_p and rho + y - z_q carry rho's rounding errors: their
    // test is relative to rho, which may be orders above |y| (up to 1e8).
    const double elastic_scale =
        std::max(g_norm, y_norm) / std::max({g_norm, y_norm, rho});
    const double err_dual =
        std::max({NormInf(rd), NormInf(rs), elastic_scale * NormInf(rp),
                  elastic_scale * NormInf(rq)});
    const double tol_mu = tol_dual;
    const double error =
        std::max({err_dual / tol_dual, err_primal / tol_primal, mu / tol_mu});
    if (err_dual <= tol_dual && err_primal <= tol_primal && mu <= tol_mu) {
      converged = true;
      solution->error = error;
      break;
    }
    if (!recorded || error < solution->error) {
      solution->error = error;
      recorded = x_is_least = true;
    }
    // Stalled (no progress, or a rounding floor above the tolerance).
    if (error < 0.5 * best_error) {
      best_error = error;
      best_iteration = iteration;
    } else if (iteration - best_iteration >= kStallIterations) {
      break;
    }
    // Predictor (affine scaling, sigma = 0).
    direction(0.0, nullptr);
    if (!kkt_->Factorize(values, delta_w_)) {
      error_ = kkt_->error();
      return false;
    }
    values.same_blocks = true;  // only Sigma and D change from here on
    if (kkt_->hessian_regularization() > delta_w_) {
      // The QP was not convex here: continue on the convexified QP.
      delta_w_ = kkt_->hessian_regularization();
      residuals(&mu);
      direction(0.0, nullptr);
    }
    if (!kkt_->Solve(rhs.data(), sol.data())) {
      error_ = kkt_->error();
      return false;
    }
    recover(&aff);
    // Separate primal and dual step lengths, as interior points for LPs
    // take them: with many complementarity pairs one pair that blocks the
    // primal step need not hold back the dual one, and the reverse. In a QP
    // the dual residual moves with the primal step (through H d), so a
    // solve that stops halving its error goes back to one step length.
    if (iteration - best_iteration >= kSeparateStepIterations) {
      separate = false;
    }
    StepLengths alpha = max_step(aff, separate);
    if (pairs > 0) {
      // Corrector: centering sigma = (mu_aff / mu)^3, same factorization.
      const double mu_aff = mu_after(aff, alpha);
      const double ratio = mu > 0.0 ? std::min(1.0, mu_aff / mu) : 0.0;
      const double sigma = ratio * ratio * ratio;
      direction(sigma * mu, &aff);
      if (!kkt_->Solve(rhs.data(), sol.data())) {
        error_ = kkt_->error();
        return false;
      }
      recover(&dx);
      alpha = max_step(dx, separate);
      update(dx, alpha);
    } else {
      update(aff, alpha);
    }
    if (std::max(alpha.primal, alpha.dual) < 1e-14) break;  // stalled
  }
  if (!converged && recorded && !x_is_least) std::swap(x, least);
  solution->iterations = iteration;
  solution->converged = converged;

  // Outputs and the predicted active set for the next shortcut.
  solution->d = x.d;
  solution->y = x.y;
  HessianTimes(qp.hessian, x.d.data(), hd.data());
  JacobianTransposeTimes(qp.jacobian, x.y.data(), jty.data());
  for (int j = 0; j < n; ++j) {
    if (fixed[j]) {
      solution->z[j] = qp.g[j] + hd[j] + jty[j];
      continue;
    }
    solution->z[j] = x.zl[j] - x.zu[j];
    char state = kInactive;
    if (std::isfinite(l[j]) && x.zl[j] > x.wl[j]) state = kLower;
    if (std::isfinite(u[j]) && x.zu[j] > x.wu[j]) state = kUpper;
    var_state_[j] = state;
  }
  for (int i = 0; i < m; ++i) {
    row_state_[i] = kInactive;
    if (!active_row(i)) continue;
    if (!has_s(i)) continue;
    if (std::isfinite(cl[i]) && x.zsl[i] > x.wsl[i]) row_state_[i] = kLower;
    if (std::isfinite(cu[i]) && x.zsu[i] > x.wsu[i]) row_state_[i] = kUpper;
  }
  // Even an elastic solution predicts the bounds and inequalities: the
  // shortcut verifies optimality for the full QP before it is kept, and
  // near a solution of a problem whose redundant rows are inconsistent
  // off the feasible set (s - 1 = 0 and s^2 - 1 = 0) every QP is elastic.
  have_active_set_ = converged;
  for (int j = 0; j < n; ++j) {
    solution->d[j] = std::min(std::max(solution->d[j], l[j]), u[j]);
  }
  last_was_interior_point_ = true;
  return true;
}

}  // namespace walkopt
