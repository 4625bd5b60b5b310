#include "kkt_solver.h"

#include <algorithm>
#include <numeric>

namespace walkopt {

std::unique_ptr<KktSolver> CreateCholmodKktSolver(bool reference);
std::unique_ptr<KktSolver> CreateDenseKktSolver();

std::unique_ptr<KktSolver> CreateKktSolver(KktBackend backend) {
  switch (backend) {
    case KktBackend::kCholmod:
      return CreateCholmodKktSolver(/*reference=*/false);
    case KktBackend::kCholmodReference:
      return CreateCholmodKktSolver(/*reference=*/true);
    case KktBackend::kDense:
      return CreateDenseKktSolver();
  }
  return nullptr;
}

bool CanSolve(bool factorized, const Inertia& inertia, const char* operation,
              std::string* error) {
  if (factorized && inertia.zero == 0) return true;
  *error = std::string(operation) + " with a singular or missing factorization";
  return false;
}

bool SymmetricPattern::Build(int n, const std::vector<int>& rows,
                             const std::vector<int>& cols, std::string* error) {
  if (n < 0 || rows.size() != cols.size()) {
    *error = "KKT pattern: negative dimension or row/column counts differ";
    return false;
  }
  const int num_triplets = static_cast<int>(rows.size());
  for (int k = 0; k < num_triplets; ++k) {
    if (rows[k] < 0 || rows[k] >= n || cols[k] < 0 || cols[k] >= n ||
        rows[k] < cols[k]) {
      *error = "KKT pattern: triplet " + std::to_string(k) + " (" +
               std::to_string(rows[k]) + ", " + std::to_string(cols[k]) +
               ") is out of range or above the diagonal";
      return false;
    }
  }
  // Sort triplets by (column, row); equal positions share one slot.
  std::vector<int> order(num_triplets);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return cols[a] != cols[b] ? cols[a] < cols[b] : rows[a] < rows[b];
  });
  dimension = n;
  col_start.assign(n + 1, 0);
  row_index.clear();
  slot_of_triplet.assign(num_triplets, -1);
  int last_row = -1, last_col = -1;
  for (int k : order) {
    if (rows[k] != last_row || cols[k] != last_col) {
      row_index.push_back(rows[k]);
      ++col_start[cols[k] + 1];
      last_row = rows[k];
      last_col = cols[k];
    }
    slot_of_triplet[k] = num_slots() - 1;
  }
  for (int j = 0; j < n; ++j) col_start[j + 1] += col_start[j];
  // Rows are sorted within a column and none lies above the diagonal, so a
  // column's diagonal entry, if any, is its first.
  diagonal_slot.assign(n, -1);
  for (int j = 0; j < n; ++j) {
    const int s = col_start[j];
    if (s < col_start[j + 1] && row_index[s] == j) diagonal_slot[j] = s;
  }
  return true;
}

void SymmetricPattern::Gather(const double* triplet_values,
                              double* slot_values) const {
  std::fill(slot_values, slot_values + num_slots(), 0.0);
  for (size_t k = 0; k < slot_of_triplet.size(); ++k) {
    slot_values[slot_of_triplet[k]] += triplet_values[k];
  }
}

bool SymmetricPattern::SetDiagonal(const double* diagonal,
                                   double* slot_values) const {
  for (int j = 0; j < dimension; ++j) {
    if (diagonal_slot[j] >= 0) {
      slot_values[diagonal_slot[j]] = diagonal[j];
    } else if (diagonal[j] != 0.0) {
      return false;
    }
  }
  return true;
}

void SymmetricPattern::Multiply(const double* slot_values, const double* x,
                                double* y) const {
  std::fill(y, y + dimension, 0.0);
  for (int j = 0; j < dimension; ++j) {
    // y[j] in a register: the stores to y[i] could alias it, so the
    // compiler cannot keep it there itself. The additions keep their order.
    const double xj = x[j];
    double yj = y[j];
    int s = col_start[j];
    if (s == diagonal_slot[j]) yj += slot_values[s++] * xj;  // the first
    for (; s < col_start[j + 1]; ++s) {
      const int i = row_index[s];
      y[i] += slot_values[s] * xj;
      yj += slot_values[s] * x[i];
    }
    y[j] = yj;
  }
}

}  // namespace walkopt
