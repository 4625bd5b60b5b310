#include "sqp_kkt_system.h"

#include <algorithm>
#include <cmath>

#include "number_format.h"
#include "scoped_timer.h"

namespace walkopt {
namespace {

constexpr double kMaxSolveResidual = 1e-8;

}  // namespace

bool SqpKktSystem::Initialize(int n, int m,
                              const std::vector<int>& hessian_rows,
                              const std::vector<int>& hessian_cols,
                              const std::vector<int>& jacobian_rows,
                              const std::vector<int>& jacobian_cols,
                              const KktRegularization& regularization,
                              KktBackend backend, std::string* error) {
  ScopedTimer timer(&seconds_);
  n_ = n;
  m_ = m;
  hessian_rows_ = hessian_rows;
  hessian_cols_ = hessian_cols;
  jacobian_rows_ = jacobian_rows;
  jacobian_cols_ = jacobian_cols;
  nnz_h_ = static_cast<int>(hessian_rows.size());
  nnz_j_ = static_cast<int>(jacobian_rows.size());
  regularization_ = regularization;
  std::vector<int> rows, cols;
  rows.reserve(nnz_h_ + n + nnz_j_ + m);
  cols.reserve(rows.capacity());
  hessian_diagonal_triplets_.clear();
  for (int k = 0; k < nnz_h_; ++k) {
    rows.push_back(std::max(hessian_rows[k], hessian_cols[k]));
    cols.push_back(std::min(hessian_rows[k], hessian_cols[k]));
    if (hessian_rows[k] == hessian_cols[k]) {
      hessian_diagonal_triplets_.emplace_back(k, hessian_rows[k]);
    }
  }
  hessian_diagonal_.assign(n, 0.0);
  diagonal_.assign(n + m, 0.0);
  for (int j = 0; j < n; ++j) {
    rows.push_back(j);
    cols.push_back(j);
  }
  for (int k = 0; k < nnz_j_; ++k) {
    rows.push_back(n + jacobian_rows[k]);
    cols.push_back(jacobian_cols[k]);
  }
  for (int i = 0; i < m; ++i) {
    rows.push_back(n + i);
    cols.push_back(n + i);
  }
  values_.assign(rows.size(), 0.0);
  solver_ = CreateKktSolver(backend);
  if (!solver_->Analyze(n + m, rows, cols)) {
    *error = "KKT analysis failed: " + solver_->error();
    return false;
  }
  return true;
}

double SqpKktSystem::PrimalDiagonal(const Values& v, double delta_w,
                                    int j) const {
  if (v.fixed != nullptr && v.fixed[j]) return 1.0;
  return delta_w + (v.primal_diagonal != nullptr ? v.primal_diagonal[j] : 0.0);
}

double SqpKktSystem::DualDiagonal(const Values& v, int i) const {
  if (v.dropped != nullptr && v.dropped[i]) return -1.0;
  return -(regularization_.constraint +
           (v.dual_diagonal != nullptr ? v.dual_diagonal[i] : 0.0));
}

void SqpKktSystem::Assemble(const Values& v, double delta_w) {
  double* h = values_.data();
  double* diag_x = h + nnz_h_;
  double* jac = diag_x + n_;
  double* diag_c = jac + nnz_j_;
  auto is_fixed = [&](int j) { return v.fixed != nullptr && v.fixed[j]; };
  auto is_dropped = [&](int i) { return v.dropped != nullptr && v.dropped[i]; };
  for (int k = 0; k < nnz_h_; ++k) {
    h[k] = (is_fixed(hessian_rows_[k]) || is_fixed(hessian_cols_[k]))
               ? 0.0
               : v.hessian[k];
  }
  std::fill(hessian_diagonal_.begin(), hessian_diagonal_.end(), 0.0);
  for (const auto& [k, j] : hessian_diagonal_triplets_) {
    hessian_diagonal_[j] += h[k];
  }
  for (int j = 0; j < n_; ++j) diag_x[j] = PrimalDiagonal(v, delta_w, j);
  for (int k = 0; k < nnz_j_; ++k) {
    jac[k] = (is_fixed(jacobian_cols_[k]) || is_dropped(jacobian_rows_[k]))
                 ? 0.0
                 : v.jacobian[k];
  }
  for (int i = 0; i < m_; ++i) diag_c[i] = DualDiagonal(v, i);
}

// The diagonal as the backend would sum it from Assemble's triplets: a
// slot starts at 0 and adds its triplets in order, the Hessian's first.
void SqpKktSystem::AssembleDiagonal(const Values& v, double delta_w) {
  for (int j = 0; j < n_; ++j) {
    diagonal_[j] = hessian_diagonal_[j] + PrimalDiagonal(v, delta_w, j);
  }
  for (int i = 0; i < m_; ++i) diagonal_[n_ + i] = 0.0 + DualDiagonal(v, i);
}

bool SqpKktSystem::FactorizeOnce(const Values& values, double delta_w,
                                 bool same_blocks, bool* correct) {
  ++num_factorizations_;
  bool factorized;
  if (same_blocks) {
    AssembleDiagonal(values, delta_w);
    factorized = solver_->FactorizeDiagonal(diagonal_.data());
  } else {
    Assemble(values, delta_w);
    factorized = solver_->Factorize(values_.data());
  }
  if (!factorized) {
    error_ = "KKT factorization failed: " + solver_->error();
    return false;
  }
  const Inertia in = solver_->inertia();
  *correct = in.positive == n_ && in.negative == m_ && in.zero == 0;
  return true;
}

bool SqpKktSystem::Factorize(const Values& values, double initial_delta_w) {
  ScopedTimer timer(&seconds_);
  bool correct = false;
  delta_w_ = std::max(0.0, initial_delta_w);
  if (!FactorizeOnce(values, delta_w_, values.same_blocks, &correct)) {
    return false;
  }
  if (correct) return true;
  // IPOPT's inertia correction (Waechter & Biegler 2006, Algorithm IC).
  double growth = 8.0;
  if (delta_w_ > 0.0) {
    delta_w_ *= growth;
  } else if (last_delta_w_ == 0.0) {
    delta_w_ = regularization_.first;
    growth = 100.0;
  } else {
    delta_w_ = std::max(regularization_.min, last_delta_w_ / 3.0);
  }
  // The inertia only gains positive eigenvalues as delta_w grows, so no
  // value at or below one that failed needs a factorization.
  double failed = initial_delta_w;
  while (true) {
    if (!FactorizeOnce(values, delta_w_, /*same_blocks=*/true, &correct)) {
      return false;
    }
    if (correct) {
      if (!Decrease(values, failed)) return false;
      last_delta_w_ = delta_w_;
      return true;
    }
    failed = delta_w_;
    delta_w_ *= growth;
    if (delta_w_ > regularization_.max) {
      error_ =
          "inertia correction failed: the Hessian regularization "
          "exceeded its maximum";
      return false;
    }
  }
}

// Lowers delta_w_, which factorizes with the right inertia, by quarters
// while it stays right and above `floor` (the largest value known to
// fail), and leaves the factorization at the least such value.
bool SqpKktSystem::Decrease(const Values& values, double floor) {
  double least = delta_w_;
  for (int k = 0; k < regularization_.decreases; ++k) {
    const double trial = least / 4.0;
    if (trial <= floor || trial < regularization_.min) break;
    bool correct = false;
    if (!FactorizeOnce(values, trial, /*same_blocks=*/true, &correct)) {
      return false;
    }
    if (!correct) {
      if (!solver_->RevertFactorization()) {
        error_ = "KKT factorization lost: " + solver_->error();
        return false;
      }
      break;
    }
    least = trial;
  }
  delta_w_ = least;
  return true;
}

bool SqpKktSystem::InverseGram(const std::vector<SparseVector>& columns,
                               std::vector<double>* gram) {
  ScopedTimer timer(&seconds_);
  if (!solver_->InverseGram(columns, gram)) {
    error_ = "KKT Schur complement failed: " + solver_->error();
    return false;
  }
  return true;
}

bool SqpKktSystem::Solve(const double* rhs, double* solution) {
  ScopedTimer timer(&seconds_);
  double residual = 0.0;
  if (!solver_->Solve(rhs, solution, &residual)) {
    error_ = "KKT solve failed: " + solver_->error();
    return false;
  }
  if (!(residual <= kMaxSolveResidual)) {
    error_ = "KKT solve inaccurate: relative residual " +
             FormatPrintf("%.2e", residual) + " above " +
             FormatPrintf("%.0e", kMaxSolveResidual);
    return false;
  }
  return true;
}

}  // namespace walkopt
