// walkopt (internal): the QP subproblem of one SQP iteration, in the scaled
// problem's units:
//
//   min  g'd + 1/2 d'(H + delta_w I)d + rho sum_i (p_i + q_i)
//   s.t. c_l <= c + J d - p + q <= c_u,   p, q >= 0,   l <= d <= u
//
// the elastic (l1-penalty) form: always feasible, so rank-deficient or
// inconsistent linearized constraints never stop the SQP; the multipliers
// satisfy |y_i| <= rho.
//
// Two methods share the KKT pattern and its symbolic factorization:
// - the equality-QP shortcut: bounds and inequalities predicted active (from
//   the previous QP) held as equalities, the others dropped, elastic
//   variables at zero; one factorization. Kept only when the result is
//   optimal for the full QP (primal feasible, multiplier signs right,
//   |y| <= rho). Where it is not, the prediction is repaired there and the
//   equality QP solved again (primal-dual active-set steps, up to
//   max_shortcut_repairs, or until shortcut_stall_repairs repairs in a row
//   change no fewer bounds and rows than the fewest before: cycling; then,
//   with shortcut_block_solves, the rows those repairs changed are solved
//   as one block: a dense QP of their multipliers over the Schur
//   complement of the KKT matrix); otherwise
// - a primal-dual interior-point method (Mehrotra predictor-corrector, one
//   factorization and two solves per iteration, s, p, q and all bound
//   multipliers eliminated into diagonals of the KKT matrix; separate
//   primal and dual step lengths until the error stops halving).
//
// delta_w is the inertia correction: the QP actually solved is convex.
// The KKT systems are solved for the multiplier step, so the constraint
// regularization delta_c never shifts the solution of the shortcut. In the
// interior point delta_c regularizes about a fixed center, the SQP's
// multipliers: its primal residual is c + J d - p + q - s - delta_c (y - y0),
// so that the factorized matrix is the exact Newton matrix of the problem
// the interior point solves (docs/solver.md, section 2).
#ifndef WALKOPT_SQP_QP_SOLVER_H_
#define WALKOPT_SQP_QP_SOLVER_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sqp_kkt_system.h"

namespace walkopt {

struct QpProblem {
  const double* g = nullptr;         // n
  const double* c = nullptr;         // m
  const double* jacobian = nullptr;  // per Jacobian triplet
  const double* hessian = nullptr;   // per Hessian triplet
  const double* d_lower = nullptr;   // x_l - x (may be -inf)
  const double* d_upper = nullptr;   // x_u - x (may be +inf)
  const double* c_lower = nullptr;   // m
  const double* c_upper = nullptr;   // m
  const double* y = nullptr;         // current multipliers (shortcut's base)
  double penalty = 1.0;              // rho
  // The shortcut may return multipliers up to this bound (> rho): its step
  // is then the elastic QP's solution for rho = max |y|, which the caller
  // must adopt (QpSolution::required_penalty).
  double max_shortcut_penalty = 1.0;
  // A proximal term mu I added to H (the smallest delta_w of the QP): the
  // caller's trust-region control of the step length.
  double proximal = 0.0;
  // This QP's relative tolerance of stationarity and complementarity when
  // above QpOptions::tolerance: the caller's inexact QPs far from a
  // solution.
  double tolerance = 0.0;
};

struct QpSolution {
  std::vector<double> d, y, z;        // step, constraint and bound multipliers
  double linearized_violation = 0.0;  // sum_i dist(c + J d, [c_l, c_u])
  double curvature = 0.0;             // d'(H + delta_w I)d
  double regularization = 0.0;        // delta_w
  double required_penalty = 0.0;      // shortcut: max |y| (rho must exceed)
  double error = 0.0;                 // interior point's scaled KKT error
  int iterations = 0;                 // interior-point iterations
  int repairs = 0;                    // of the shortcut's active set
  int factorizations = 0;
  bool shortcut = false;   // solved by the equality QP
  bool converged = false;  // to the tolerances (else the least-error iterate)
};

struct QpOptions {
  int max_iterations = 200;
  double tolerance = 1e-11;
  double primal_tolerance = 1e-10;  // linearized constraints
  bool active_set_shortcut = true;
  int max_shortcut_repairs = 12;
  // Repairs in a row that do not lower the fewest changes seen so far
  // after which the shortcut gives up (0: never).
  int shortcut_stall_repairs = 4;
  // Block solves after the stall rule, each over every row the repairs
  // of the QP have changed (at most 400), before the interior point takes
  // over (0: none).
  int shortcut_block_solves = 0;
};

class QpSolver {
 public:
  // `kkt` (initialized, not owned) gives the sizes and sparsity patterns.
  void Initialize(const QpOptions& options, SqpKktSystem* kkt);

  // False on a linear-algebra breakdown (error() says why).
  bool Solve(const QpProblem& qp, QpSolution* solution);

  // The correction of `d` against the constraint values c_trial at x + d
  // (Maratos effect): after a shortcut solve with its factorization, after
  // an interior-point solve (once) with one factorization of the equality
  // QP on the active set its solution predicts. False otherwise.
  bool SecondOrderCorrection(const QpProblem& qp, const double* c_trial,
                             const std::vector<double>& d,
                             std::vector<double>* corrected);

  // Forget the active set (e.g. after a change of the Hessian model).
  void ResetActiveSet();
  // Predict the active set from given multipliers (a warm start): z_j > 0
  // holds x_j at its lower bound, z_j < 0 at its upper; y_i < 0 holds an
  // inequality at its lower bound, y_i > 0 at its upper.
  void SetActiveSetFromMultipliers(const QpProblem& qp, const double* y,
                                   const double* z);
  const std::string& error() const { return error_; }

  // The active-set prediction for the next shortcut, to undo a solve whose
  // result is discarded.
  // The second-order correction of a restored interior-point solve
  // refactorizes on its predicted active set.
  struct ActiveSet {
    std::vector<char> variables, rows;
    bool valid = false;
    bool shortcut = false, interior_point = false;  // the last method
  };
  ActiveSet active_set() const {
    return {var_state_, row_state_, have_active_set_, last_was_shortcut_,
            last_was_interior_point_};
  }
  void set_active_set(const ActiveSet& set) {
    var_state_ = set.variables;
    row_state_ = set.rows;
    have_active_set_ = set.valid;
    // The factorization is the discarded solve's: a shortcut's correction
    // would use the wrong matrix, an interior point's refactorizes.
    last_was_shortcut_ = false;
    last_was_interior_point_ = set.interior_point || set.shortcut;
  }

 private:
  enum Activity : char { kInactive = 0, kLower = 1, kUpper = 2, kFixed = 3 };
  enum RowType : char { kFree, kEquality, kInequality };

  void Classify(const QpProblem& qp);
  enum class EqpOutcome { kOptimal, kRepaired, kFailed };
  bool SolveShortcut(const QpProblem& qp, QpSolution* solution);
  // The shortcut's fixed variables and dropped rows.
  void ShortcutActiveSet(std::vector<char>* fixed,
                         std::vector<char>* dropped) const;
  // `changes`: how many bounds and rows a repair changed (0 unless
  // kRepaired).
  EqpOutcome SolveEqualityQp(const QpProblem& qp, double delta_w,
                             QpSolution* solution, int* changes);
  struct EqpSystem {
    std::vector<char> fixed, dropped;
    std::vector<double> y_base;    // multipliers the solution changes
    std::vector<double> solution;  // step and multipliers' change, n + m
  };
  bool SolveOnPrediction(const QpProblem& qp, double delta_w, EqpSystem* eqp);
  void TakeStep(const EqpSystem& eqp, QpSolution* solution) const;
  EqpOutcome CheckOptimality(const QpProblem& qp, QpSolution* solution,
                             int* changes);
  EqpOutcome SolveBlocks(const QpProblem& qp, QpSolution* solution,
                         int* repair);
  EqpOutcome SolveBlock(const QpProblem& qp, const std::vector<int>& rows,
                        QpSolution* solution, int* changes);
  Eigen::VectorXd SolveBlockDual(const QpProblem& qp,
                                 const std::vector<int>& rows,
                                 const Eigen::MatrixXd& m_matrix,
                                 const Eigen::VectorXd& v0) const;
  // The number of changes to the predicted active set.
  int Repair(const QpProblem& qp, const std::vector<char>& fixed,
             const std::vector<char>& dropped, const std::vector<double>& jd,
             double scale, const QpSolution& solution);
  bool SolveInteriorPoint(const QpProblem& qp, QpSolution* solution);
  void Finish(const QpProblem& qp, QpSolution* solution);
  bool FactorizeOnPredictedActiveSet(const QpProblem& qp);

  void HessianTimes(const double* hessian, const double* x, double* y) const;
  void JacobianTimes(const double* jacobian, const double* x, double* y) const;
  void JacobianTransposeTimes(const double* jacobian, const double* x,
                              double* y) const;
  // jd = J d and jty = J' y in one pass over J, each entry summed in the
  // order of the two products above.
  void JacobianProducts(const double* jacobian, const double* d,
                        const double* y, double* jd, double* jty) const;

  // The interior point's iterate: primal d, s (inequality rows), elastic
  // p, q; multipliers y and one per finite bound. Slacks of finite bounds
  // are kept as variables of their own: wl = d - l, wu = u - d,
  // wsl = s - c_l, wsu = c_u - s.
  struct IpState {
    std::vector<double> d, zl, zu, wl, wu;         // n
    std::vector<double> y, s, zsl, zsu, wsl, wsu;  // m
    std::vector<double> p, zp, q, zq;              // m
    void Resize(int n, int m);
  };
  // The interior point's iterates and work vectors, allocated once: on
  // 2000 nodes, allocating them for every QP (17 MB, zeroed and faulted
  // in) and copying the least-error iterate took a fifth of the time
  // outside evaluation and factorization (docs/performance.md).
  struct IpWorkspace {
    IpState x, dx, aff, least;
    std::vector<char> fixed, dropped;                        // n, m
    std::vector<double> rd, hd, jty, sigma_d, tl, tu;        // n
    std::vector<double> lin, rs, rp, rq, rc, jd, dual_diag;  // m
    std::vector<double> tsl, tsu, tp, tq, bp, bq, bs;        // m
    std::vector<double> sig_p, sig_q, sig_s;                 // m
    std::vector<double> rhs, sol;                            // n + m
    void Resize(int n, int m);
  };

  int n_ = 0, m_ = 0;
  QpOptions options_;
  SqpKktSystem* kkt_ = nullptr;

  std::vector<RowType> row_type_;
  std::vector<int> row_start_, row_entries_;  // Jacobian triplets by row
  std::vector<char> changed_rows_;  // by the repairs of the QP being solved
  std::vector<char> var_state_, row_state_;  // Activity, predicted
  bool have_active_set_ = false;
  bool last_was_shortcut_ = false;
  bool last_was_interior_point_ = false;
  double delta_w_ = 0.0;  // regularization of the QP being solved
  IpWorkspace ip_;
  std::string error_;
};

}  // namespace walkopt

#endif  // WALKOPT_SQP_QP_SOLVER_H_
