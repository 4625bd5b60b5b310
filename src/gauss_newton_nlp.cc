#include "gauss_newton_nlp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace walkopt {
namespace {

// A lower-triangle entry (row >= col) as one sortable key.
int64_t Key(int row, int col, int n) {
  return static_cast<int64_t>(std::max(row, col)) * n + std::min(row, col);
}

int SlotOf(const std::vector<int64_t>& keys, int64_t key) {
  return static_cast<int>(std::lower_bound(keys.begin(), keys.end(), key) -
                          keys.begin());
}

bool AllFinite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

}  // namespace

bool GaussNewtonNlp::ReadResidualPattern(std::vector<int>* rows,
                                         std::vector<int>* cols,
                                         std::string* error) const {
  const int n = nlp_->num_variables();
  const int num_residuals = nlp_->num_residuals();
  const int nnz = nlp_->num_residual_jacobian_nonzeros();
  if (num_residuals < 0 || nnz < 0) {
    *error = "the NLP declares " + std::to_string(num_residuals) +
             " residuals and " + std::to_string(nnz) +
             " residual Jacobian nonzeros: counts must not be negative";
    return false;
  }
  rows->assign(nnz, 0);
  cols->assign(nnz, 0);
  if (nnz > 0) nlp_->GetResidualJacobianStructure(rows->data(), cols->data());
  for (int k = 0; k < nnz; ++k) {
    if ((*rows)[k] < 0 || (*rows)[k] >= num_residuals || (*cols)[k] < 0 ||
        (*cols)[k] >= n) {
      *error = "residual Jacobian structure entry " + std::to_string(k) + " (" +
               std::to_string((*rows)[k]) + ", " + std::to_string((*cols)[k]) +
               ") is out of range";
      return false;
    }
  }
  return true;
}

bool GaussNewtonNlp::Initialize(std::string* error) {
  if (!nlp_->has_residuals()) {
    *error =
        "hessian gauss_newton needs a least-squares objective f = 1/2 "
        "||r(x)||^2 declared through its residuals (Nlp::has_residuals(); "
        "with AutoDiffNlp: AddResidualTerm for every objective term), and "
        "this NLP declares none; use exact or quasi_newton";
    return false;
  }
  std::vector<int> r_rows, r_cols;
  if (!ReadResidualPattern(&r_rows, &r_cols, error)) return false;
  const int n = nlp_->num_variables();
  constraint_curvature_ = nlp_->has_hessian() && nlp_->num_constraints() > 0;
  std::vector<int> h_rows, h_cols;
  if (constraint_curvature_) {
    const int nnz = nlp_->num_hessian_nonzeros();
    if (nnz < 0) {
      *error = "the NLP has a negative number of Hessian nonzeros";
      return false;
    }
    h_rows.resize(nnz);
    h_cols.resize(nnz);
    if (nnz > 0) nlp_->GetHessianStructure(h_rows.data(), h_cols.data());
    for (int k = 0; k < nnz; ++k) {
      if (h_rows[k] < 0 || h_rows[k] >= n || h_cols[k] < 0 || h_cols[k] >= n) {
        *error =
            "Hessian structure entry " + std::to_string(k) + " is out of range";
        return false;
      }
    }
  }

  // The entries of each residual row, in triplet order.
  const int num_residuals = nlp_->num_residuals();
  std::vector<std::vector<int>> row_entries(num_residuals);
  for (size_t k = 0; k < r_rows.size(); ++k) {
    row_entries[r_rows[k]].push_back(static_cast<int>(k));
  }
  std::vector<int64_t> keys;
  for (const std::vector<int>& entries : row_entries) {
    for (size_t p = 0; p < entries.size(); ++p) {
      for (size_t q = p; q < entries.size(); ++q) {
        keys.push_back(Key(r_cols[entries[p]], r_cols[entries[q]], n));
      }
    }
  }
  for (size_t k = 0; k < h_rows.size(); ++k) {
    keys.push_back(Key(h_rows[k], h_cols[k], n));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  rows_.resize(keys.size());
  cols_.resize(keys.size());
  for (size_t s = 0; s < keys.size(); ++s) {
    rows_[s] = static_cast<int>(keys[s] / n);
    cols_[s] = static_cast<int>(keys[s] % n);
  }

  // (J'J)_ab = sum_k J_ka J_kb. Over the pairs p < q of one row, the
  // product lands once in the lower triangle, or twice on the diagonal when
  // both triplets name the same column (duplicates add).
  products_.clear();
  for (const std::vector<int>& entries : row_entries) {
    for (size_t p = 0; p < entries.size(); ++p) {
      for (size_t q = p; q < entries.size(); ++q) {
        Product product;
        product.a = entries[p];
        product.b = entries[q];
        product.slot =
            SlotOf(keys, Key(r_cols[product.a], r_cols[product.b], n));
        product.factor =
            (p != q && r_cols[product.a] == r_cols[product.b]) ? 2.0 : 1.0;
        products_.push_back(product);
      }
    }
  }
  hessian_slots_.resize(h_rows.size());
  for (size_t k = 0; k < h_rows.size(); ++k) {
    hessian_slots_[k] = SlotOf(keys, Key(h_rows[k], h_cols[k], n));
  }
  residual_jacobian_.assign(r_rows.size(), 0.0);
  nlp_hessian_.assign(h_rows.size(), 0.0);
  return true;
}

bool GaussNewtonNlp::CheckResiduals(const double* x, std::string* error) {
  const int n = nlp_->num_variables();
  std::vector<double> r(nlp_->num_residuals()), g(n), jtr(n, 0.0);
  double f = 0.0;
  if (!nlp_->EvalResiduals(x, r.data()) ||
      !nlp_->EvalResidualJacobian(x, residual_jacobian_.data()) ||
      !nlp_->EvalObjective(x, &f) || !nlp_->EvalGradient(x, g.data()) ||
      !AllFinite(r) || !AllFinite(residual_jacobian_) || !AllFinite(g) ||
      !std::isfinite(f)) {
    return true;
  }
  std::vector<int> rows, cols;
  if (!ReadResidualPattern(&rows, &cols, error)) return false;
  double half_rr = 0.0;
  for (double v : r) half_rr += 0.5 * v * v;
  for (size_t k = 0; k < rows.size(); ++k) {
    jtr[cols[k]] += residual_jacobian_[k] * r[rows[k]];
  }
  constexpr double kRelative = 1e-8;
  if (std::abs(f - half_rr) > kRelative * std::max(1.0, std::abs(f))) {
    *error = "hessian gauss_newton: the objective f = " + Number(f) +
             " is not 1/2 ||r||^2 = " + Number(half_rr) +
             " at the starting point (a part of the objective is not a "
             "residual?); use exact or quasi_newton";
    return false;
  }
  double g_norm = 0.0, difference = 0.0;
  for (int j = 0; j < n; ++j) {
    g_norm = std::max(g_norm, std::abs(g[j]));
    difference = std::max(difference, std::abs(g[j] - jtr[j]));
  }
  if (difference > kRelative * std::max(1.0, g_norm)) {
    *error = "hessian gauss_newton: the gradient of f differs from J_r' r by " +
             Number(difference) +
             " at the starting point (a wrong residual Jacobian?)";
    return false;
  }
  return true;
}

void GaussNewtonNlp::GetHessianStructure(int* rows, int* cols) const {
  std::copy(rows_.begin(), rows_.end(), rows);
  std::copy(cols_.begin(), cols_.end(), cols);
}

bool GaussNewtonNlp::EvalHessian(const double* x, double objective_factor,
                                 const double* multipliers, double* values) {
  std::fill(values, values + rows_.size(), 0.0);
  if (objective_factor != 0.0) {
    if (!nlp_->EvalResidualJacobian(x, residual_jacobian_.data())) {
      return false;
    }
    const double* j = residual_jacobian_.data();
    for (const Product& p : products_) {
      values[p.slot] += objective_factor * p.factor * j[p.a] * j[p.b];
    }
  }
  if (constraint_curvature_) {
    if (!nlp_->EvalHessian(x, 0.0, multipliers, nlp_hessian_.data())) {
      return false;
    }
    for (size_t k = 0; k < hessian_slots_.size(); ++k) {
      values[hessian_slots_[k]] += nlp_hessian_[k];
    }
  }
  return true;
}

}  // namespace walkopt
