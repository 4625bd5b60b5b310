// walkopt (internal): the Hessian block of the SQP's QP, in the scaled
// problem's units. Three models behind one interface:
// - exact: the NLP's Hessian of the Lagrangian, its own pattern;
// - dense damped BFGS (Powell 1978) for n <= dense_bfgs_max_variables,
//   pattern = the full lower triangle;
// - diagonal damped BFGS for larger n: the diagonal of the BFGS update of a
//   diagonal matrix, kept positive, pattern = the diagonal. It keeps the
//   KKT matrix as sparse as the Jacobian, at the price of slower
//   convergence (linear at best).
#ifndef WALKOPT_SQP_HESSIAN_H_
#define WALKOPT_SQP_HESSIAN_H_

#include <vector>

namespace walkopt {

class SqpHessian {
 public:
  enum class Kind { kExact, kDenseBfgs, kDiagonalBfgs };

  // For kExact the pattern is the NLP's (rows, cols).
  void Initialize(Kind kind, int n, const std::vector<int>& exact_rows,
                  const std::vector<int>& exact_cols);
  Kind kind() const { return kind_; }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }
  // For kExact the caller writes the values; the quasi-Newton models keep
  // theirs up to date in Update.
  std::vector<double>* mutable_values() { return &values_; }
  const std::vector<double>& values() const { return values_; }

  // Quasi-Newton update with s = x+ - x and r = grad L(x+) - grad L(x),
  // both at the new multipliers. Returns false when skipped (s ~ 0).
  bool Update(const std::vector<double>& s, const std::vector<double>& r);
  // Back to the initial approximation (identity scaled by the last update).
  void Reset();

 private:
  void WriteValues();

  Kind kind_ = Kind::kExact;
  int n_ = 0;
  std::vector<int> rows_, cols_;
  std::vector<double> values_;
  std::vector<double> dense_;     // n x n column-major (dense BFGS)
  std::vector<double> diagonal_;  // n (diagonal BFGS)
  bool first_update_ = true;
};

}  // namespace walkopt

#endif  // WALKOPT_SQP_HESSIAN_H_
