// walkopt (internal): the linear-algebra layer behind the SQP solver.
//
// A KktSolver factorizes symmetric, possibly indefinite matrices of one fixed
// sparsity pattern, the KKT systems of the SQP and of its QP subproblem:
//
//   auto solver = CreateKktSolver(KktBackend::kCholmod);
//   solver->Analyze(n, rows, cols);        // once: symbolic analysis
//   solver->Factorize(values);             // per system: numeric LDL'
//   solver->FactorizeDiagonal(diagonal);   // the same, a new diagonal
//   Inertia in = solver->inertia();        // signs of D
//   solver->Solve(rhs, x);                 // with iterative refinement
//
// The pattern is the lower triangle (rows[k] >= cols[k]) in triplet form;
// duplicates are allowed and add up. Factorize takes one value per triplet,
// in the same order, every time.
//
// Pitfall: the CHOLMOD backend factorizes without pivoting (simplicial LDL'),
// which is stable for quasi-definite matrices [A B'; B -C] with A and C
// positive definite, and not guaranteed otherwise. A tiny or zero pivot is
// reported in inertia().zero; the caller regularizes and refactorizes. Solve
// reports the relative residual reached, so an unstable factorization is
// caught by the caller rather than silently returning a bad step.
#ifndef WALKOPT_KKT_SOLVER_H_
#define WALKOPT_KKT_SOLVER_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace walkopt {

// (index, value) pairs; an index may repeat, its values add up.
using SparseVector = std::vector<std::pair<int, double>>;

// Counts of positive, negative and zero eigenvalues (for LDL': of D).
struct Inertia {
  int positive = 0;
  int negative = 0;
  int zero = 0;
};

enum class KktBackend {
  kCholmod,  // sparse simplicial LDL' (production)
  // kCholmod with cholmod_factorize's own numeric factorization, which
  // kCholmod reproduces to the bit (reference for tests)
  kCholmodReference,
  kDense,  // dense Eigen eigendecomposition (reference for tests)
};

class KktSolver {
 public:
  virtual ~KktSolver() = default;

  // Symbolic analysis of the pattern (fill-reducing ordering). Returns false
  // and sets error() on bad input (indices out of range, upper triangle).
  virtual bool Analyze(int dimension, const std::vector<int>& rows,
                       const std::vector<int>& cols) = 0;
  // Numeric factorization of the matrix with these triplet values. Returns
  // false when the factorization broke down (non-finite values or pivots);
  // a singular matrix is not a breakdown: it shows in inertia().zero.
  virtual bool Factorize(const double* values) = 0;
  // Numeric factorization of the last Factorize's matrix with its diagonal
  // replaced by `diagonal` (dimension() entries). An interior point's
  // systems and an inertia correction's trials differ only there, so the
  // other entries stay in their slots instead of being gathered again. The
  // result is, to the bit, Factorize's for values that sum to the same
  // matrix (a gather never sums to -0.0, which `diagonal` may hold).
  // False as Factorize, and before any Factorize or when the pattern lacks
  // a diagonal entry that `diagonal` makes nonzero.
  virtual bool FactorizeDiagonal(const double* diagonal) = 0;
  virtual Inertia inertia() const = 0;
  // Back to the factorization the last Factorize replaced, its matrix and
  // inertia: a caller that rejects a factorization by its inertia keeps the
  // one before without computing it again. Valid once per Factorize; false
  // when there is nothing to go back to.
  virtual bool RevertFactorization() = 0;
  // Solves A x = rhs with the last factorization, refining iteratively until
  // the residual is small. Returns false when the system is singular or the
  // right-hand side or the solution is not finite. `relative_residual`, when
  // given, receives ||rhs - A x||_inf / (||A||_inf ||x||_inf + ||rhs||_inf).
  virtual bool Solve(const double* rhs, double* x,
                     double* relative_residual = nullptr) = 0;
  // G = B' A^-1 B for sparse columns of B, with the last factorization:
  // the Schur complement of A bordered by B. `gram` receives G's k x k
  // entries, column-major. Without refinement: the caller checks what it
  // builds on G. False as Solve.
  virtual bool InverseGram(const std::vector<SparseVector>& columns,
                           std::vector<double>* gram) = 0;

  virtual int dimension() const = 0;
  virtual const std::string& error() const = 0;
};

std::unique_ptr<KktSolver> CreateKktSolver(KktBackend backend);

// Whether a backend may solve: it needs a nonsingular factorization. Else
// `error` says so, naming the operation.
bool CanSolve(bool factorized, const Inertia& inertia, const char* operation,
              std::string* error);

// Compressed symmetric lower-triangle storage built once from triplets: the
// slot of every triplet (duplicates share a slot). Shared by the backends
// and by residual computations.
struct SymmetricPattern {
  int dimension = 0;
  std::vector<int> col_start;  // dimension + 1
  std::vector<int> row_index;  // one per slot, sorted within a column
  std::vector<int> slot_of_triplet;
  std::vector<int> diagonal_slot;  // per row; -1 where the pattern has none

  // Returns false with *error set when an index is out of range or above
  // the diagonal.
  bool Build(int n, const std::vector<int>& rows, const std::vector<int>& cols,
             std::string* error);
  // slot_values[s] = sum of triplet values mapped to s.
  void Gather(const double* triplet_values, double* slot_values) const;
  // Writes `diagonal` into the diagonal slots. False when a nonzero entry
  // has no slot.
  bool SetDiagonal(const double* diagonal, double* slot_values) const;
  // y = A x for the full symmetric matrix stored as its lower triangle.
  void Multiply(const double* slot_values, const double* x, double* y) const;
  int num_slots() const { return static_cast<int>(row_index.size()); }
};

}  // namespace walkopt

#endif  // WALKOPT_KKT_SOLVER_H_
