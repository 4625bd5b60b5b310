// The CHOLMOD backend: simplicial LDL' (supernodal is LL' only), AMD
// ordering fixed for determinism, symbolic analysis once, numeric
// refactorization per system, inertia from the signs of D, iterative
// refinement with a residual check.
//
// CHOLMOD's simplicial factorization reads triu(P A P'). Given the lower
// triangle in a fill-reducing order it builds that matrix anew (a permuted
// transpose, allocated and freed) at every factorization. Here the
// permuted upper triangle is laid out once, in exactly the entry order
// CHOLMOD's transpose produces, and analyzed in its natural order; each
// factorization then only copies the values into their fixed slots. The
// arithmetic is CHOLMOD's own, operation for operation, so the results are
// those of handing CHOLMOD the lower triangle, to the bit (checked on
// SuiteSparse 5.12: docs/performance.md, "The KKT glue").
//
// The numeric factorization is CHOLMOD's row-by-row LDL' too, but with the
// pattern of every row of L traced once, in Analyze, instead of at every
// factorization: the factor is cholmod_factorize's to the bit, in its
// layout, and cholmod_solve2 solves with it (docs/performance.md, "The KKT
// factorization: row patterns traced once"; tests/kkt_solver_test.cc
// compares the two).
#include <cholmod.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "kkt_solver.h"

namespace walkopt {
namespace {

// A pivot D_j counts as zero when |D_j| is below this fraction of the
// 1-norm of row j of A: relative to its own row, because interior-point
// matrices mix entries of 1e-10 and 1e+10 legitimately.
constexpr double kZeroPivotTolerance = 1e-14;
constexpr int kMaxRefinementSteps = 5;
constexpr double kRefinementTolerance = 1e-14;

class CholmodKktSolver : public KktSolver {
 public:
  explicit CholmodKktSolver(bool reference) : reference_(reference) {
    cholmod_start(&common_);
    common_.print = 0;
    common_.supernodal = CHOLMOD_SIMPLICIAL;
    common_.final_ll = 0;
    common_.final_asis = 1;
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_AMD;
    common_.postorder = 1;
    common_.quick_return_if_not_posdef = 0;
    common_.error_handler = nullptr;
  }
  ~CholmodKktSolver() override {
    Release();
    cholmod_finish(&common_);
  }
  CholmodKktSolver(const CholmodKktSolver&) = delete;
  CholmodKktSolver& operator=(const CholmodKktSolver&) = delete;

  bool Analyze(int dimension, const std::vector<int>& rows,
               const std::vector<int>& cols) override {
    Release();
    if (!pattern_.Build(dimension, rows, cols, &error_)) return false;
    const int n = dimension;
    if (!ChooseOrdering()) return false;
    if (!BuildPermutedUpper()) return false;
    factor_ = AnalyzeNaturalOrder(upper_);
    if (factor_ == nullptr) return Fail("cholmod_analyze failed");
    if (!LayOutFactor()) return false;
    previous_factor_ = cholmod_copy_factor(factor_, &common_);
    if (previous_factor_ == nullptr) return Fail("cholmod_copy_factor failed");
    rhs_ = cholmod_zeros(n, 1, CHOLMOD_REAL, &common_);
    if (rhs_ == nullptr) return Fail("cholmod_zeros failed");
    slots_.resize(pattern_.num_slots());
    previous_slots_.resize(pattern_.num_slots());
    residual_.resize(n);
    correction_.resize(n);
    product_.resize(n);
    row_norm_.resize(n);
    return true;
  }

  bool Factorize(const double* values) override {
    if (factor_ == nullptr) return Fail("Factorize before Analyze");
    SwapWithPrevious();  // the new factorization overwrites the older one
    factorized_ = false;
    pattern_.Gather(values, slots_.data());
    slots_matrix_ = ++matrix_;
    double* upper_values = static_cast<double*>(upper_->x);
    for (int s = 0; s < pattern_.num_slots(); ++s) {
      upper_values[upper_slot_[s]] = slots_[s];
    }
    return FactorizeSlots();
  }

  // upper_ keeps the last Factorize's off-diagonal entries; of the two slot
  // vectors at least one does, since only Factorize writes another matrix.
  // Both get every diagonal entry anew.
  bool FactorizeDiagonal(const double* diagonal) override {
    if (matrix_ == 0) return Fail("FactorizeDiagonal before Factorize");
    SwapWithPrevious();
    factorized_ = false;
    if (slots_matrix_ != matrix_) {
      std::copy(previous_slots_.begin(), previous_slots_.end(), slots_.begin());
      slots_matrix_ = matrix_;
    }
    if (!pattern_.SetDiagonal(diagonal, slots_.data())) {
      return Fail("a nonzero diagonal entry outside the pattern");
    }
    double* upper_values = static_cast<double*>(upper_->x);
    for (int s : pattern_.diagonal_slot) {
      if (s >= 0) upper_values[upper_slot_[s]] = slots_[s];
    }
    return FactorizeSlots();
  }

  Inertia inertia() const override { return inertia_; }

  bool RevertFactorization() override {
    if (!previous_factorized_) return Fail("no factorization to go back to");
    SwapWithPrevious();
    previous_factorized_ = false;
    return true;
  }

  bool Solve(const double* rhs, double* x, double* relative_residual) override {
    if (!CanSolve(factorized_, inertia_, "Solve", &error_)) return false;
    const int n = pattern_.dimension;
    const double* slots = slots_.data();
    std::fill_n(x, n, 0.0);
    std::copy_n(rhs, n, residual_.begin());
    double norm_b = 0.0;
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(rhs[i])) return Fail("non-finite right-hand side");
      norm_b = std::max(norm_b, std::abs(rhs[i]));
    }
    double ratio = norm_b > 0.0 ? 1.0 : 0.0;
    for (int step = 0; step <= kMaxRefinementSteps && ratio > 0.0; ++step) {
      if (!SolveOnce(residual_.data(), correction_.data())) return false;
      for (int i = 0; i < n; ++i) x[i] += correction_[i];
      pattern_.Multiply(slots, x, product_.data());
      double norm_r = 0.0, norm_x = 0.0;
      bool finite = true;  // std::max skips NaN: test every entry
      for (int i = 0; i < n; ++i) {
        residual_[i] = rhs[i] - product_[i];
        finite = finite && std::isfinite(residual_[i]);
        norm_r = std::max(norm_r, std::abs(residual_[i]));
        norm_x = std::max(norm_x, std::abs(x[i]));
      }
      const double new_ratio = norm_r / (norm_a_ * norm_x + norm_b);
      if (!finite || !std::isfinite(new_ratio)) {
        return Fail("non-finite solution");
      }
      if (step > 0 && new_ratio > 0.5 * ratio) {
        // Refinement stagnates: undo the last correction if it hurt.
        if (new_ratio > ratio) {
          for (int i = 0; i < n; ++i) x[i] -= correction_[i];
          pattern_.Multiply(slots, x, product_.data());
          for (int i = 0; i < n; ++i) residual_[i] = rhs[i] - product_[i];
          break;
        }
        ratio = new_ratio;
        break;
      }
      ratio = new_ratio;
      if (ratio <= kRefinementTolerance) break;
    }
    if (relative_residual != nullptr) *relative_residual = ratio;
    return true;
  }

  int dimension() const override { return pattern_.dimension; }
  const std::string& error() const override { return error_; }

 private:
  bool Fail(const std::string& message) {
    error_ = message;
    return false;
  }

  // The numeric factorization of the matrix in slots_ and upper_.
  bool FactorizeSlots() {
    norm_a_ = RowSumNorm(slots_.data());
    if (!std::isfinite(norm_a_)) return Fail("non-finite matrix entry");
    if (reference_) {
      cholmod_factorize(upper_, factor_, &common_);
      // CHOLMOD_NOT_POSDEF is a warning in LDL' mode: a zero pivot, counted
      // in the inertia below.
      if (common_.status < CHOLMOD_OK) return Fail("cholmod_factorize failed");
    } else {
      FactorizeRows();
    }
    CountInertia();
    factorized_ = true;
    return true;
  }

  // Two factorizations are kept, the last and the one before it.
  void SwapWithPrevious() {
    std::swap(factor_, previous_factor_);
    slots_.swap(previous_slots_);
    std::swap(slots_matrix_, previous_slots_matrix_);
    std::swap(norm_a_, previous_norm_a_);
    std::swap(inertia_, previous_inertia_);
    std::swap(factorized_, previous_factorized_);
  }

  void Release() {
    if (rhs_ != nullptr) cholmod_free_dense(&rhs_, &common_);
    if (solution_ != nullptr) cholmod_free_dense(&solution_, &common_);
    if (work_y_ != nullptr) cholmod_free_dense(&work_y_, &common_);
    if (work_e_ != nullptr) cholmod_free_dense(&work_e_, &common_);
    if (factor_ != nullptr) cholmod_free_factor(&factor_, &common_);
    if (previous_factor_ != nullptr) {
      cholmod_free_factor(&previous_factor_, &common_);
    }
    if (upper_ != nullptr) cholmod_free_sparse(&upper_, &common_);
    factorized_ = false;
    previous_factorized_ = false;
    matrix_ = slots_matrix_ = previous_slots_matrix_ = 0;
  }

  // The fill-reducing order (AMD, postordered) of the lower triangle:
  // perm_[k] is the original index of the k-th pivot.
  bool ChooseOrdering() {
    const int n = pattern_.dimension;
    cholmod_sparse* lower = cholmod_allocate_sparse(
        n, n, std::max(1, pattern_.num_slots()), /*sorted=*/1, /*packed=*/1,
        /*stype=*/-1, CHOLMOD_PATTERN, &common_);
    if (lower == nullptr) return Fail("cholmod_allocate_sparse failed");
    std::copy(pattern_.col_start.begin(), pattern_.col_start.end(),
              static_cast<int*>(lower->p));
    std::copy(pattern_.row_index.begin(), pattern_.row_index.end(),
              static_cast<int*>(lower->i));
    cholmod_factor* ordering = cholmod_analyze(lower, &common_);
    cholmod_free_sparse(&lower, &common_);
    if (ordering == nullptr || common_.status < CHOLMOD_OK) {
      if (ordering != nullptr) cholmod_free_factor(&ordering, &common_);
      return Fail("cholmod_analyze failed");
    }
    const int* perm = static_cast<const int*>(ordering->Perm);
    perm_.resize(n);
    for (int k = 0; k < n; ++k) perm_[k] = perm != nullptr ? perm[k] : k;
    pivot_of_.resize(n);
    for (int k = 0; k < n; ++k) pivot_of_[perm_[k]] = k;
    cholmod_free_factor(&ordering, &common_);
    return true;
  }

  // upper_ = triu(P A P') with its entries in the order of CHOLMOD's
  // permuted transpose of a lower triangle (cholmod_transpose_sym): new
  // columns j in turn, each old column perm_[j]'s entries in their stored
  // order, appended to column max(i, j) of the result. The factorization's
  // rounding depends on that order, so it is reproduced, not sorted.
  bool BuildPermutedUpper() {
    const int n = pattern_.dimension;
    std::vector<int> inverse(n);
    for (int k = 0; k < n; ++k) inverse[perm_[k]] = k;
    auto each_entry = [&](auto&& visit) {
      for (int j = 0; j < n; ++j) {
        const int old = perm_[j];
        for (int s = pattern_.col_start[old]; s < pattern_.col_start[old + 1];
             ++s) {
          const int i = inverse[pattern_.row_index[s]];
          visit(s, std::min(i, j), std::max(i, j));
        }
      }
    };
    upper_ = cholmod_allocate_sparse(n, n, std::max(1, pattern_.num_slots()),
                                     /*sorted=*/0, /*packed=*/1, /*stype=*/1,
                                     CHOLMOD_REAL, &common_);
    if (upper_ == nullptr) return Fail("cholmod_allocate_sparse failed");
    int* start = static_cast<int*>(upper_->p);
    int* row = static_cast<int*>(upper_->i);
    std::fill_n(start, n + 1, 0);
    each_entry([&](int, int, int col) { ++start[col + 1]; });
    for (int j = 0; j < n; ++j) start[j + 1] += start[j];
    std::vector<int> next(start, start + n);
    upper_slot_.resize(pattern_.num_slots());
    each_entry([&](int s, int r, int col) {
      upper_slot_[s] = next[col]++;
      row[upper_slot_[s]] = r;
    });
    return true;
  }

  // factor_ as CHOLMOD lays out a numeric simplicial LDL' (the columns of
  // L with room to grow, each row index in its slot), from one
  // factorization of the pattern with a unit diagonal; then the schedule of
  // FactorizeRows.
  bool LayOutFactor() {
    double* upper_values = static_cast<double*>(upper_->x);
    std::fill_n(upper_values, pattern_.num_slots(), 0.0);
    for (int s : pattern_.diagonal_slot) {
      if (s >= 0) upper_values[upper_slot_[s]] = 1.0;
    }
    cholmod_factorize(upper_, factor_, &common_);
    if (common_.status < CHOLMOD_OK || factor_->is_super || factor_->is_ll) {
      return Fail("cholmod_factorize failed");
    }
    return TraceRows();
  }

  // Every row's pattern of L in the order CHOLMOD's row-by-row
  // factorization visits it, with the slot of each entry in factor_.
  bool TraceRows() {
    const int n = pattern_.dimension;
    const int* lp = static_cast<const int*>(factor_->p);
    const int* li = static_cast<const int*>(factor_->i);
    const int* lnz = static_cast<const int*>(factor_->nz);
    const int* ap = static_cast<const int*>(upper_->p);
    const int* ai = static_cast<const int*>(upper_->i);
    // The elimination tree: a column's first entry below the diagonal.
    std::vector<int> parent(n), filled(n, 1), flag(n, -1), stack(n);
    for (int j = 0; j < n; ++j) parent[j] = lnz[j] > 1 ? li[lp[j] + 1] : n;
    row_start_.assign(1, 0);
    row_column_.clear();
    row_slot_.clear();
    for (int k = 0; k < n; ++k) {
      // Row k's pattern: the etree paths from the entries of column k of
      // triu(A) up to k, the last entry's path first, each from its entry.
      int top = n;
      flag[k] = k;
      for (int p = ap[k]; p < ap[k + 1]; ++p) {
        int len = 0;
        for (int i = ai[p]; i < k && flag[i] != k; i = parent[i]) {
          stack[len++] = i;
          flag[i] = k;
        }
        while (len > 0) stack[--top] = stack[--len];
      }
      for (int t = top; t < n; ++t) {
        const int i = stack[t];
        const int slot = lp[i] + filled[i]++;
        if (li[slot] != k) return Fail("unexpected layout of CHOLMOD's factor");
        row_column_.push_back(i);
        row_slot_.push_back(slot);
      }
      row_start_.push_back(static_cast<int>(row_column_.size()));
    }
    for (int j = 0; j < n; ++j) {
      if (filled[j] != lnz[j])
        return Fail("unexpected layout of CHOLMOD's factor");
    }
    work_.assign(n, 0.0);
    return true;
  }

  // The numeric LDL' of upper_ into factor_'s fixed layout, by rows, with
  // CHOLMOD's own arithmetic in CHOLMOD's order (cholmod_rowfac for a real
  // simplicial LDL' of triu(A), beta = 0), so that the factor is the one
  // cholmod_factorize computes, to the bit; only the pattern's traversal
  // is done once (TraceRows) instead of per row. A zero pivot ends the
  // factorization as CHOLMOD's does: D is 0 from there on.
  void FactorizeRows() {
    const int n = pattern_.dimension;
    const int* lp = static_cast<const int*>(factor_->p);
    const int* li = static_cast<const int*>(factor_->i);
    double* lx = static_cast<double*>(factor_->x);
    const int* ap = static_cast<const int*>(upper_->p);
    const int* ai = static_cast<const int*>(upper_->i);
    const double* ax = static_cast<const double*>(upper_->x);
    double* w = work_.data();
    int minor = n;
    for (int k = 0; k < n; ++k) {
      for (int p = ap[k]; p < ap[k + 1]; ++p) w[ai[p]] = ax[p];
      double dk = w[k] + 0.0;  // CHOLMOD adds beta = 0: -0.0 becomes 0.0
      w[k] = 0.0;
      for (int t = row_start_[k]; t < row_start_[k + 1]; ++t) {
        const int i = row_column_[t];
        const int slot = row_slot_[t];
        const double y = w[i];
        w[i] = 0.0;
        const double di = lx[lp[i]];
        double lki = 0.0;
        if (di != 0.0) {  // else i is at or after the first zero pivot
          for (int p = lp[i] + 1; p < slot; ++p) w[li[p]] -= lx[p] * y;
          lki = y / di;
          dk -= lki * y;
        }
        lx[slot] = lki;
      }
      if (k >= minor) {
        dk = 0.0;
      } else if (dk == 0.0) {
        dk = 0.0;  // and -0.0 too, as CHOLMOD's
        minor = k;
      }
      lx[lp[k]] = dk;
    }
    factor_->minor = minor;
  }

  // The symbolic factorization of an already permuted matrix: natural
  // order, no postordering, so the pivots stay in perm_'s order.
  cholmod_factor* AnalyzeNaturalOrder(cholmod_sparse* a) {
    const int ordering = common_.method[0].ordering;
    const int postorder = common_.postorder;
    common_.method[0].ordering = CHOLMOD_NATURAL;
    common_.postorder = 0;
    cholmod_factor* factor = cholmod_analyze(a, &common_);
    common_.method[0].ordering = ordering;
    common_.postorder = postorder;
    if (factor != nullptr && common_.status < CHOLMOD_OK) {
      cholmod_free_factor(&factor, &common_);
    }
    return factor;
  }

  double RowSumNorm(const double* slots) {
    std::vector<double>& sums = row_norm_;
    std::fill(sums.begin(), sums.end(), 0.0);
    for (int j = 0; j < pattern_.dimension; ++j) {
      // sums[j] in a register, as in SymmetricPattern::Multiply.
      double sum_j = sums[j];
      int s = pattern_.col_start[j];
      if (s == pattern_.diagonal_slot[j]) sum_j += std::abs(slots[s++]);
      for (; s < pattern_.col_start[j + 1]; ++s) {
        sums[pattern_.row_index[s]] += std::abs(slots[s]);
        sum_j += std::abs(slots[s]);
      }
      sums[j] = sum_j;
    }
    double norm = 0.0;
    for (double v : sums) {
      if (!std::isfinite(v)) return v;
      norm = std::max(norm, v);
    }
    return norm;
  }

  void CountInertia() {
    inertia_ = Inertia();
    const int* lp = static_cast<const int*>(factor_->p);
    const double* lx = static_cast<const double*>(factor_->x);
    for (int j = 0; j < pattern_.dimension; ++j) {
      const double d = lx[lp[j]];
      const double zero =
          kZeroPivotTolerance * std::max(row_norm_[perm_[j]], 1e-300);
      if (!(std::abs(d) > zero)) {
        ++inertia_.zero;
      } else if (d > 0.0) {
        ++inertia_.positive;
      } else {
        ++inertia_.negative;
      }
    }
  }

  // With A = P' L D L' P, B' A^-1 B = U' D^-1 U for U = L^-1 P B: one
  // forward substitution per column, from its first pivot on and only
  // through the entries it reaches, then one dense product over the rows
  // any column reaches.
  bool InverseGram(const std::vector<SparseVector>& columns,
                   std::vector<double>* gram) override {
    if (!CanSolve(factorized_, inertia_, "InverseGram", &error_)) return false;
    const int n = pattern_.dimension;
    const int k = columns.size();
    const int* start = static_cast<const int*>(factor_->p);
    const int* row = static_cast<const int*>(factor_->i);
    const int* count = static_cast<const int*>(factor_->nz);
    const double* value = static_cast<const double*>(factor_->x);
    std::vector<double>& work = residual_;
    std::fill(work.begin(), work.end(), 0.0);
    std::vector<std::vector<std::pair<int, double>>> u(k);
    std::vector<int> reached(n, -1);
    int num_reached = 0;
    for (int b = 0; b < k; ++b) {
      int first = n;
      for (const auto& [index, v] : columns[b]) {
        const int j = pivot_of_[index];
        work[j] += v;
        first = std::min(first, j);
      }
      for (int j = first; j < n; ++j) {
        const double uj = work[j];
        if (uj == 0.0) continue;
        work[j] = 0.0;
        if (!std::isfinite(uj)) return Fail("non-finite solution");
        u[b].emplace_back(j, uj);
        if (reached[j] < 0) reached[j] = num_reached++;
        // Column j of L: the pivot D_j first, then L's entries below it.
        for (int p = start[j] + 1; p < start[j] + count[j]; ++p) {
          work[row[p]] -= value[p] * uj;
        }
      }
    }
    Eigen::MatrixXd dense_u = Eigen::MatrixXd::Zero(num_reached, k);
    Eigen::VectorXd d_inverse(num_reached);
    for (int j = 0; j < n; ++j) {
      if (reached[j] >= 0) d_inverse(reached[j]) = 1.0 / value[start[j]];
    }
    for (int b = 0; b < k; ++b) {
      for (const auto& [j, uj] : u[b]) dense_u(reached[j], b) = uj;
    }
    const Eigen::MatrixXd g =
        dense_u.transpose() * d_inverse.asDiagonal() * dense_u;
    gram->assign(g.data(), g.data() + g.size());
    return true;
  }

  // Solves in the factor's (permuted) order: x = P' (L D L')^-1 P b.
  bool SolveOnce(const double* b, double* x) {
    double* permuted = static_cast<double*>(rhs_->x);
    for (int k = 0; k < pattern_.dimension; ++k) permuted[k] = b[perm_[k]];
    if (!cholmod_solve2(CHOLMOD_A, factor_, rhs_, nullptr, &solution_, nullptr,
                        &work_y_, &work_e_, &common_)) {
      error_ = "cholmod_solve2 failed";
      return false;
    }
    const double* solved = static_cast<const double*>(solution_->x);
    for (int k = 0; k < pattern_.dimension; ++k) x[perm_[k]] = solved[k];
    return true;
  }

  const bool reference_;  // cholmod_factorize instead of FactorizeRows
  cholmod_common common_;
  cholmod_sparse* upper_ = nullptr;  // triu(P A P'), values per factorization
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* rhs_ = nullptr;
  cholmod_dense* solution_ = nullptr;
  cholmod_dense* work_y_ = nullptr;
  cholmod_dense* work_e_ = nullptr;
  SymmetricPattern pattern_;
  Inertia inertia_;
  double norm_a_ = 0.0;
  bool factorized_ = false;
  std::vector<int> perm_;        // pivot k is original row perm_[k]
  std::vector<int> pivot_of_;    // the inverse of perm_
  std::vector<int> upper_slot_;  // slot of A's lower triangle -> upper_
  std::vector<double> slots_;    // A's lower triangle, pattern_'s slots
  // Factorize calls so far, and the call whose off-diagonal entries each
  // slot vector holds (FactorizeDiagonal).
  uint64_t matrix_ = 0, slots_matrix_ = 0, previous_slots_matrix_ = 0;
  // The factorization before the last (RevertFactorization).
  cholmod_factor* previous_factor_ = nullptr;
  std::vector<double> previous_slots_;
  double previous_norm_a_ = 0.0;
  Inertia previous_inertia_;
  bool previous_factorized_ = false;
  std::vector<double> residual_, correction_, product_, row_norm_;
  // FactorizeRows' schedule: for row k of L, entries row_start_[k] to
  // row_start_[k + 1] - 1, each L(k, row_column_[t]) at row_slot_[t].
  std::vector<int> row_start_, row_column_, row_slot_;
  std::vector<double> work_;  // zero between factorizations
  std::string error_;
};

}  // namespace

std::unique_ptr<KktSolver> CreateCholmodKktSolver(bool reference) {
  return std::make_unique<CholmodKktSolver>(reference);
}

}  // namespace walkopt
