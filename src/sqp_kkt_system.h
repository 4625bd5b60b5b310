// walkopt (internal): the KKT matrix of the SQP and of its QP subproblem,
//
//   [ H + Sigma + delta_w I      J'              ]   n rows (variables)
//   [ J                     -(D + delta_c I)     ]   m rows (constraints)
//
// assembled into one sparsity pattern fixed at Initialize (Hessian pattern,
// full diagonal, Jacobian pattern, full diagonal), values written into fixed
// slots. The same symbolic factorization serves every system of a solve.
//
// Variables can be "fixed" (row and column replaced by the identity: an
// active bound in the equality-QP shortcut, or x_l == x_u) and rows
// "dropped" (replaced by -1: an inactive inequality, or a free row), so the
// equality-constrained and the interior-point QP share the pattern.
//
// Factorize applies IPOPT's inertia correction: delta_w grows until the
// inertia is (n, m, 0), i.e. the Hessian block is positive definite on the
// null space of the constraint block; delta_w starts from a third of the
// last value that worked, so a convex problem soon runs with delta_w = 0.
// The value found is then lowered by quarters while the inertia stays
// right (KktRegularization::decreases): the growth overshoots, and the
// start from a third of the last value keeps a large delta_w for many
// systems after the one that needed it. A quarter that fails costs its
// factorization only: the backend goes back to the one before.
#ifndef WALKOPT_SQP_KKT_SYSTEM_H_
#define WALKOPT_SQP_KKT_SYSTEM_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kkt_solver.h"

namespace walkopt {

struct KktRegularization {
  double first = 1e-4;
  double min = 1e-20;
  double max = 1e20;
  double constraint = 1e-8;  // delta_c
  // After the correction finds a delta_w that works, it is lowered by
  // quarters this many times at most while the inertia stays right.
  int decreases = 8;
};

class SqpKktSystem {
 public:
  // The Hessian pattern is the lower triangle of the (1,1) block.
  bool Initialize(int n, int m, const std::vector<int>& hessian_rows,
                  const std::vector<int>& hessian_cols,
                  const std::vector<int>& jacobian_rows,
                  const std::vector<int>& jacobian_cols,
                  const KktRegularization& regularization, KktBackend backend,
                  std::string* error);

  // Inputs of one system. Pointers stay owned by the caller.
  struct Values {
    const double* hessian = nullptr;          // per Hessian triplet
    const double* jacobian = nullptr;         // per Jacobian triplet
    const double* primal_diagonal = nullptr;  // Sigma, n (nullptr: zero)
    const double* dual_diagonal = nullptr;    // D, m (nullptr: zero)
    const char* fixed = nullptr;              // n flags (nullptr: none)
    const char* dropped = nullptr;            // m flags (nullptr: none)
    // True when hessian, jacobian, fixed and dropped hold what they held at
    // the last Factorize, so that only the diagonals are new (an interior
    // point's systems): the off-diagonal entries then stay in their slots.
    bool same_blocks = false;
  };
  // Factorizes with inertia correction. False on breakdown or when
  // delta_w exceeds its maximum (the error says which).
  // `initial_delta_w` > 0 is tried first (the value an earlier system of
  // the same QP needed), saving the factorization with delta_w = 0.
  bool Factorize(const Values& values, double initial_delta_w = 0.0);
  // Solves with the last factorization. False when the solve failed or its
  // relative residual stays above 1e-8 after refinement.
  bool Solve(const double* rhs, double* solution);
  // B' K^-1 B for sparse columns of B with the last factorization
  // (KktSolver::InverseGram), k x k column-major.
  bool InverseGram(const std::vector<SparseVector>& columns,
                   std::vector<double>* gram);

  int num_variables() const { return n_; }
  int num_constraints() const { return m_; }
  // The patterns given to Initialize, which the QP's products reuse.
  const std::vector<int>& hessian_rows() const { return hessian_rows_; }
  const std::vector<int>& hessian_cols() const { return hessian_cols_; }
  const std::vector<int>& jacobian_rows() const { return jacobian_rows_; }
  const std::vector<int>& jacobian_cols() const { return jacobian_cols_; }

  double hessian_regularization() const { return delta_w_; }
  double constraint_regularization() const {
    return regularization_.constraint;
  }
  int num_factorizations() const { return num_factorizations_; }
  double seconds() const { return seconds_; }
  const std::string& error() const { return error_; }

 private:
  double PrimalDiagonal(const Values& values, double delta_w, int j) const;
  double DualDiagonal(const Values& values, int i) const;
  void Assemble(const Values& values, double delta_w);
  void AssembleDiagonal(const Values& values, double delta_w);
  bool FactorizeOnce(const Values& values, double delta_w, bool same_blocks,
                     bool* correct);
  bool Decrease(const Values& values, double floor);

  int n_ = 0, m_ = 0;
  int nnz_h_ = 0, nnz_j_ = 0;
  std::vector<int> hessian_rows_, hessian_cols_;
  std::vector<int> jacobian_rows_, jacobian_cols_;
  std::vector<double> values_;  // one per KKT triplet
  // The Hessian's diagonal triplets (index, row) and their sums per row at
  // the last Assemble, added up in triplet order as the backend does.
  std::vector<std::pair<int, int>> hessian_diagonal_triplets_;
  std::vector<double> hessian_diagonal_;
  std::vector<double> diagonal_;  // the KKT matrix's, n + m
  KktRegularization regularization_;
  std::unique_ptr<KktSolver> solver_;
  double delta_w_ = 0.0;
  double last_delta_w_ = 0.0;
  int num_factorizations_ = 0;
  double seconds_ = 0.0;
  std::string error_;
};

}  // namespace walkopt

#endif  // WALKOPT_SQP_KKT_SYSTEM_H_
