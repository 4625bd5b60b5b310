// walkopt: an Nlp built from templated functors, with exact first and second
// derivatives by automatic differentiation (ceres::Jet).
//
// A problem is a list of variables, objective terms and constraint blocks.
// Each term or block is a functor over a short, fixed list of variables; its
// derivatives are taken with Jets over those inputs only, so a large sparse
// NLP (a trajectory with thousands of nodes) is many small dense blocks.
// HS071 in full:
//
//   struct Hs071Objective {
//     template <class T>
//     bool operator()(const T* x, T* f) const {
//       f[0] = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
//       return true;
//     }
//   };
//   struct Hs071Constraints {
//     template <class T>
//     bool operator()(const T* x, T* c) const {
//       c[0] = x[0] * x[1] * x[2] * x[3];
//       c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
//       return true;
//     }
//   };
//
//   const double inf = std::numeric_limits<double>::infinity();
//   walkopt::AutoDiffNlp nlp;
//   // lower, upper, start; returns the index of the first variable (0).
//   const int x = nlp.AddVariables({1, 1, 1, 1}, {5, 5, 5, 5}, {1, 5, 5, 1});
//   nlp.AddObjectiveTerm<4>(Hs071Objective(), {x, x + 1, x + 2, x + 3});
//   nlp.AddConstraintBlock<4, 2>("hs071", Hs071Constraints(),
//                                {x, x + 1, x + 2, x + 3},
//                                {25, 40}, {inf, 40});
//   walkopt::SolveNlp(&nlp, options, walkopt::WarmStart(), &summary);
//
// Least squares. AddResidualTerm<kNumInputs, kNumResiduals>(functor, inputs)
// adds 1/2 sum_k r_k(u)^2 to the objective, r written by the functor, and
// declares r as residuals of the NLP, so that solvers can run the
// Gauss-Newton Hessian (HessianApproximation::kGaussNewton). Rosenbrock:
//
//   nlp.AddResidualTerm<2, 2>(
//       [](const auto* x, auto* r) {
//         using T = std::remove_cv_t<std::remove_pointer_t<decltype(x)>>;
//         r[0] = walkopt::Constant<T>(10.0) * (x[1] - x[0] * x[0]);
//         r[1] = walkopt::Constant<T>(1.0) - x[0];
//         return true;
//       },
//       {x, x + 1});
//
// f, its gradient J_r' r and its exact Hessian J_r' J_r + sum_k r_k Hess r_k
// follow from r, so exact and quasi-Newton Hessians work as for any other
// term. The NLP declares residuals (has_residuals()) only when every
// objective term is a residual term: one AddObjectiveTerm makes
// gauss_newton an invalid choice (write a square term as a residual).
//
// Functors.
// - A constraint block's functor has
//     template <class T> bool operator()(const T* inputs, T* outputs) const;
//   inputs[k] is variable input_indices[k]; it writes kNumOutputs outputs.
//   An objective term has the same form with one output, summed into f; a
//   residual term writes kNumResiduals residuals.
//   Return false when the functor cannot evaluate (outside its domain); the
//   NLP's Eval* then return false and solvers backtrack. Outputs that are not
//   finite are treated the same way.
// - T is double, ceres::Jet<double, kNumInputs> and
//   ceres::Jet<ceres::Jet<double, kNumInputs>, kNumInputs> (for the Hessian),
//   so write the functor entirely in T, with every double constant or model
//   parameter converted by Constant<T>: `Constant<T>(2.0) * x[0]`. Neither
//   `2.0 * x[0]` nor `T(2.0)` compiles for the nested Jet in Ceres 2.1 (its
//   constructor takes the inner Jet, and its operators do not mix in
//   doubles). Call math functions unqualified after `using std::sin;` (and
//   abs, sqrt, ...), so that argument-dependent lookup finds Ceres' Jet
//   overloads; never std::fabs. A generic lambda
//   `[](const auto* x, auto* y) {...}` works as a functor too.
// - Functors are copied into the NLP and must be const-callable and
//   side-effect free: they are evaluated many times, in any order.
//
// Structure. Each block contributes a dense kNumOutputs x kNumInputs
// Jacobian block and a dense lower triangle over its inputs to the Hessian
// of the Lagrangian. Finalize() builds both triplet patterns once (Hessian
// entries shared by several blocks merged into one slot); evaluations then
// only write values into those fixed slots. An input index may appear more
// than once in a block (its columns are merged). Finalize() is called
// automatically by the first Nlp query, and no variable or block can be
// added after it.
//
// Cost. Values cost one double evaluation of every functor; the Jacobian one
// evaluation with Jet<double, kNumInputs>; the Hessian one evaluation with
// nested Jets, for every block with a nonzero multiplier. The nested Jet
// costs about kNumInputs times the Jacobian (measured: a block of 19 inputs
// and 7 outputs with ~300 operations takes ~0.2 us for values, ~10 us for
// its Jacobian, ~560 us for its Hessian); a state block pays for kNumState
// instead (the same functor over 15 states: ~7 us and ~200 us, its cost
// term included), and with curved states (below) only for those, ~100 us
// (docs/performance.md). Those times are at GCC's default inlining limits,
// which stop inlining the nested Jets' operators partway through a large
// functor; the translation unit that adds the blocks instantiates the
// functors and may be compiled with --param=inline-unit-growth=1000
// --param=large-function-growth=400, as walkopt's own are (its node Hessians
// take 2.8 x less time so: "Derivative evaluation, fourth change"). Evaluations
// do not allocate: scratch is sized at Finalize() (nested-Jet scratch once
// per thread and block size).
// f, the gradient, c and the Jacobian are cached at the last point, so asking
// for f after the gradient at the same x (or c after the Jacobian) is free;
// so are the residuals and their Jacobian. A residual term's Hessian costs
// its Jacobian plus, where a residual is nonzero, one nested-Jet evaluation
// (its J'J part needs no second derivatives); the Gauss-Newton Hessian
// needs only the Jacobian.
//
// Blocks over a reduced state. Many functors read their inputs only through
// a fixed linear map: a trajectory node sees its B-spline control points
// only as q, qd, qdd = fixed basis weights times those points. Second
// derivatives cost the square of the number of differentiated values, so
// AddStateBlock differentiates the functor over the state z = A u instead
// (kNumState values) and maps back exactly by the chain rule:
// J_u = J_z A, H_u = A^T H_z A. The same block may also add one term to the
// objective (`adds_objective`): its functor then writes one more output, the
// last, summed into f; the Hessian evaluates the shared work (a node's
// dynamics) once for its constraints and its cost.
//
//   walkopt::StateBlockOptions block;
//   block.family = "dynamics";
//   block.inputs = {...};            // kNumInputs variable indices
//   block.state_map = {...};         // kNumState x kNumInputs, row-major
//   block.lower = {...};             // one per constraint row
//   block.upper = {...};
//   block.adds_objective = true;     // outputs: the rows, then the cost
//   nlp.AddStateBlock<19, 15, 8>(block, NodeFunctor{...});
//
// Curved states. A functor is often affine in part of its state: inverse
// dynamics in the accelerations and contact forces, jointly, for fixed
// positions and velocities. Second derivatives between two such states
// vanish, so the nested Jet needs outer derivatives over the others only:
// list them in `curved_states` and give their number as the fourth template
// argument (its inner Jet stays over every state). Every output must then
// be affine in the remaining states, the objective included; a sum of
// squares is not, but its residuals are: with `objective_residuals` = R the
// functor's last R outputs are residuals r and the block's objective term
// is 1/2 |r|^2, whose Hessian J_r' J_r + sum_k r_k H_rk needs second
// derivatives of r only over the curved states. A walking node (16 states,
// 9 curved, 4 torque residuals) costs ~100 us instead of ~200 us
// (docs/performance.md). Nothing checks the list at run time: a wrong one
// gives wrong second derivatives. Compare the Hessian with differences of
// the gradient when declaring one, as the tests do for the node functors
// (tests/walking_step_problem_test.cc; tests/gradient_battery_test.cc
// checks that their second derivatives between affine states vanish).
//
//   block.adds_objective = true;
//   block.objective_residuals = 4;            // the last 4 outputs
//   block.curved_states = {0, ..., 7, 14};    // q, qd, sl
//   nlp.AddStateBlock<20, 16, 16, 9>(block, NodeResidualsFunctor{...});
//
// Linear blocks. A block whose functor is affine in its inputs (a boundary
// condition on spline control points, a joint angle at a node, a linear
// penalty) has a constant Jacobian and a zero Hessian; declared with
// AddLinearConstraintBlock (or AddLinearObjectiveTerm for a term) it costs
// one double evaluation for its values and Jacobian together (the Jacobian
// is taken once, when the block is added) and nothing for the Hessian: it
// is never evaluated with nested Jets. Its pairs of inputs stay in the
// Hessian's pattern, as zeros, so that the pattern (and a solver's KKT
// matrix, its fill-reducing ordering and rounding) is that of an ordinary
// block: the results are those of AddConstraintBlock with the same functor,
// bit for bit. (Dropping them would change the ordering, and with it the
// rounding of every step; an SQP path on a hard problem can diverge from
// that.) Adding the block evaluates the functor at two points
// and throws std::invalid_argument when it is visibly not affine there (a
// non-constant Jacobian, or values off the plane through them).
//
//   nlp.AddLinearConstraintBlock<2, 1>(
//       "sum", [](const auto* u, auto* c) {
//         using T = std::remove_cv_t<std::remove_pointer_t<decltype(u)>>;
//         c[0] = walkopt::Scale(2.0, u[0]) + u[1] - walkopt::Constant<T>(1.0);
//         return true;
//       },
//       {x, x + 1}, {0.0}, {0.0});
//
// Errors. Building with bad arguments (an index out of range, sizes that do
// not match the template arguments, lower > upper, a NaN bound) throws
// std::invalid_argument with a message naming the block; adding after
// Finalize() throws std::logic_error. Evaluation itself never throws; an
// exception thrown by a functor passes through (SolveNlp and the solvers
// report it as kEvaluationError).
//
// Pitfalls.
// - sqrt(x) at x = 0 has an infinite derivative (a non-finite Jacobian, so
//   the evaluation fails); smooth it (sqrt(x*x + eps)) in functors.
// - A nested Jet over 40 inputs is 41*41 doubles (13 kB): keep functors'
//   temporaries few and avoid deep recursion when kNumInputs is large.
// - The NLP is not thread-safe: one solver at a time.
// - Model parameters used inside functors (lengths, masses) must be
//   converted with Constant<T> too, so templated model code called from a
//   functor must do the same. To multiply by one, write Scale(c, x)
//   (scalar.h) rather than Constant<T>(c) * x: the same result at a
//   fraction of a nested-Jet product's cost.
// - A block declared linear whose functor is affine only in the region the
//   check samples (a branch on an input) gets a wrong, constant Jacobian:
//   declare only functors that are affine everywhere.
#ifndef WALKOPT_AUTODIFF_NLP_H_
#define WALKOPT_AUTODIFF_NLP_H_

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "walkopt/nlp.h"
#include "walkopt/scalar.h"

namespace walkopt {

namespace internal {

// A functor over its gathered inputs, type-erased so that AutoDiffNlp's
// assembly (in autodiff_nlp.cc) is ordinary, non-template code.
class AutoDiffBlock {
 public:
  virtual ~AutoDiffBlock() = default;
  virtual int num_inputs() const = 0;
  virtual int num_outputs() const = 0;
  // All three return false when the functor fails or a result is not
  // finite. `inputs` has num_inputs() values.
  virtual bool Evaluate(const double* inputs, double* outputs) const = 0;
  // jacobian: row-major num_outputs() x num_inputs().
  virtual bool EvaluateJacobian(const double* inputs, double* outputs,
                                double* jacobian) const = 0;
  // hessian: the lower triangle (i >= j) of sum_r weights[r] * d2 y_r / du2,
  // packed row by row: entry (i, j) at i * (i + 1) / 2 + j. Outputs with a
  // zero weight are skipped, even if they are not finite.
  virtual bool EvaluateHessian(const double* inputs, const double* weights,
                               double* hessian) const = 0;
  // A linear (affine) block has a constant Jacobian and a zero Hessian: the
  // NLP never evaluates its Hessian.
  virtual bool is_linear() const { return false; }
  // Empty unless the block is declared linear and its functor is not.
  virtual std::string linearity_error() const { return std::string(); }
};

// Per-thread nested-Jet inputs and outputs, shared by every block of the
// same size: they are large (kNumInputs^2 doubles each) and would otherwise
// sit on the stack or be allocated per evaluation.
template <class Outer, int kNumInputs, int kNumOutputs>
struct NestedJetScratch {
  std::vector<Outer> inputs = std::vector<Outer>(kNumInputs);
  std::vector<Outer> outputs = std::vector<Outer>(kNumOutputs);

  static NestedJetScratch& ForThisThread() {
    static thread_local NestedJetScratch scratch;
    return scratch;
  }
};

inline bool AllFinite(const double* values, int count) {
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

// A functor over the state z = A u of the block's inputs u (AddStateBlock);
// derivatives are taken over z and mapped back to u with the fixed A.
//
// The nested Jet's outer derivatives run over the curved states only (all
// states unless StateBlockOptions::curved_states says otherwise): every
// output is affine in the other states jointly, so d2/dz_a dz_b = 0 for two
// affine states and the rows of the curved states give the whole H_z.
// When the objective is written as residuals (objective_residuals = R),
// the functor's last R outputs are r and the block's last output is
// 1/2 |r|^2, whose Hessian J_r' J_r + sum_k r_k H_rk needs second
// derivatives of r only where r is curved.
template <int kNumInputs, int kNumState, int kNumOutputs, int kNumCurved,
          class Functor>
class StateBlockImpl final : public AutoDiffBlock {
  static_assert(kNumState > 0, "a state block needs at least one state");
  static_assert(kNumOutputs > 0, "a block needs at least one output");
  static_assert(kNumCurved > 0 && kNumCurved <= kNumState,
                "need 0 < kNumCurved <= kNumState");
  using Inner = ceres::Jet<double, kNumState>;
  using Outer = ceres::Jet<Inner, kNumCurved>;  // over the curved states

 public:
  // `map` is kNumState x kNumInputs, row-major; its nonzeros are kept per
  // row and per column, since a typical map is mostly zeros. `curved` lists
  // at most kNumCurved distinct states (empty: all, if kNumCurved ==
  // kNumState); `residuals` is R.
  StateBlockImpl(Functor functor, const std::vector<double>& map,
                 const std::vector<int>& curved, int residuals)
      : functor_(std::move(functor)),
        num_rows_(kNumOutputs - residuals),
        num_residuals_(residuals) {
    for (int s = 0; s < kNumState; ++s) {
      for (int k = 0; k < kNumInputs; ++k) {
        const double a = map[s * kNumInputs + k];
        if (a != 0.0) entries_.push_back({s, k, a});
      }
    }
    if (curved.empty()) {
      for (int s = 0; s < kNumState; ++s) curved_.push_back(s);
    } else {
      curved_ = curved;
    }
    position_.fill(-1);
    for (size_t p = 0; p < curved_.size(); ++p) {
      position_[curved_[p]] = static_cast<int>(p);
    }
  }

  int num_inputs() const override { return kNumInputs; }
  int num_outputs() const override {
    return num_rows_ + (num_residuals_ > 0 ? 1 : 0);
  }

  bool Evaluate(const double* inputs, double* outputs) const override {
    double z[kNumState], y[kNumOutputs];
    MapInputs(inputs, z);
    if (!functor_(z, y) || !AllFinite(y, kNumOutputs)) return false;
    std::copy(y, y + num_rows_, outputs);
    if (num_residuals_ > 0) outputs[num_rows_] = HalfSquaredNorm(y);
    return true;
  }

  bool EvaluateJacobian(const double* inputs, double* outputs,
                        double* jacobian) const override {
    using Jet = ceres::Jet<double, kNumState>;
    double z[kNumState];
    MapInputs(inputs, z);
    std::array<Jet, kNumState> u;
    std::array<Jet, kNumOutputs> y;
    for (int s = 0; s < kNumState; ++s) u[s] = Jet(z[s], s);
    if (!functor_(u.data(), y.data())) return false;
    if (num_residuals_ > 0) {
      // The objective's row: sum_k r_k dr_k/dz, as a Jet.
      Jet objective(0.0);
      for (int k = num_rows_; k < kNumOutputs; ++k) {
        objective.a += 0.5 * y[k].a * y[k].a;
        objective.v += y[k].a * y[k].v;
      }
      y[num_rows_] = objective;
    }
    const int outputs_here = num_outputs();
    std::fill(jacobian, jacobian + outputs_here * kNumInputs, 0.0);
    for (int r = 0; r < outputs_here; ++r) {
      outputs[r] = y[r].a;
      double* row = jacobian + r * kNumInputs;
      for (const Entry& e : entries_) row[e.input] += y[r].v[e.state] * e.a;
    }
    return AllFinite(outputs, outputs_here) &&
           AllFinite(jacobian, outputs_here * kNumInputs);
  }

  bool EvaluateHessian(const double* inputs, const double* weights,
                       double* hessian) const override {
    auto& scratch =
        NestedJetScratch<Outer, kNumState, kNumOutputs>::ForThisThread();
    double z[kNumState];
    MapInputs(inputs, z);
    for (int s = 0; s < kNumState; ++s)
      scratch.inputs[s] = Outer(Inner(z[s], s));
    for (size_t p = 0; p < curved_.size(); ++p) {
      scratch.inputs[curved_[p]].v[p] = Inner(1.0);
    }
    if (!functor_(scratch.inputs.data(), scratch.outputs.data())) {
      return false;
    }
    // Per output, the weight of its second derivatives: y_r for a row,
    // sigma r_k for a residual (whose J'J part follows below).
    double w[kNumOutputs];
    for (int r = 0; r < kNumOutputs; ++r) {
      const double value = scratch.outputs[r].a.a;
      const double weight = r < num_rows_ ? weights[r] : weights[num_rows_];
      if (weight != 0.0 && !std::isfinite(value)) return false;
      w[r] = r < num_rows_ ? weight : weight * value;
    }
    double hz[kNumState][kNumState] = {};
    WeightedSecondDerivatives(scratch.outputs, w, hz);
    if (num_residuals_ > 0 && weights[num_rows_] != 0.0) {
      AddGaussNewton(scratch.outputs, weights[num_rows_], hz);
    }
    // B = H_z A and H_u = A^T B over the nonzeros of A only.
    double b[kNumState][kNumInputs] = {};
    for (int i = 0; i < kNumState; ++i) {
      for (const Entry& e : entries_) b[i][e.input] += hz[i][e.state] * e.a;
    }
    std::fill(hessian, hessian + kNumInputs * (kNumInputs + 1) / 2, 0.0);
    for (const Entry& e : entries_) {
      const double* row = b[e.state];
      double* packed = hessian + e.input * (e.input + 1) / 2;
      for (int j = 0; j <= e.input; ++j) packed[j] += e.a * row[j];
    }
    return AllFinite(hessian, kNumInputs * (kNumInputs + 1) / 2);
  }

 private:
  struct Entry {
    int state;
    int input;
    double a;
  };

  void MapInputs(const double* inputs, double* z) const {
    for (int s = 0; s < kNumState; ++s) z[s] = 0.0;
    for (const Entry& e : entries_) z[e.state] += e.a * inputs[e.input];
  }

  double HalfSquaredNorm(const double* y) const {
    double sum = 0.0;
    for (int k = num_rows_; k < kNumOutputs; ++k) sum += 0.5 * y[k] * y[k];
    return sum;
  }

  // hz = sum_r w_r d2 y_r / dz2 from the curved states' rows: the entries
  // between two curved states from the lower triangle of theirs, those
  // between a curved and an affine state mirrored, the rest zero.
  void WeightedSecondDerivatives(const std::vector<Outer>& out, const double* w,
                                 double (*hz)[kNumState]) const {
    for (size_t p = 0; p < curved_.size(); ++p) {
      const int i = curved_[p];
      for (int j = 0; j < kNumState; ++j) {
        const int q = position_[j];
        if (q > static_cast<int>(p)) continue;  // its own row writes (j, i)
        double h = 0.0;
        for (int r = 0; r < kNumOutputs; ++r) {
          if (w[r] != 0.0) h += w[r] * out[r].v[p].v[j];
        }
        hz[i][j] = hz[j][i] = h;
      }
    }
  }

  // sigma J_r' J_r over z, the first derivatives of the residuals.
  void AddGaussNewton(const std::vector<Outer>& out, double sigma,
                      double (*hz)[kNumState]) const {
    for (int k = num_rows_; k < kNumOutputs; ++k) {
      const auto& g = out[k].a.v;
      for (int i = 0; i < kNumState; ++i) {
        if (g[i] == 0.0) continue;
        for (int j = 0; j < kNumState; ++j) hz[i][j] += sigma * g[i] * g[j];
      }
    }
  }

  Functor functor_;
  std::vector<Entry> entries_;  // the nonzeros of A, row by row
  std::vector<int> curved_;     // outer derivative p is state curved_[p]
  std::array<int, kNumState> position_;  // p of each state, -1 if affine
  int num_rows_;                         // constraint rows, then num_residuals_
  int num_residuals_;
};

// Values and the row-major Jacobian of `functor` at `inputs`, by Jets over
// every input.
template <int kNumInputs, int kNumOutputs, class Functor>
bool JetJacobian(const Functor& functor, const double* inputs, double* outputs,
                 double* jacobian) {
  using Jet = ceres::Jet<double, kNumInputs>;
  std::array<Jet, kNumInputs> u;
  std::array<Jet, kNumOutputs> y;
  for (int k = 0; k < kNumInputs; ++k) u[k] = Jet(inputs[k], k);
  if (!functor(u.data(), y.data())) return false;
  for (int r = 0; r < kNumOutputs; ++r) {
    outputs[r] = y[r].a;
    for (int k = 0; k < kNumInputs; ++k) {
      jacobian[r * kNumInputs + k] = y[r].v[k];
    }
  }
  return AllFinite(outputs, kNumOutputs) &&
         AllFinite(jacobian, kNumOutputs * kNumInputs);
}

template <int kNumInputs, int kNumOutputs, class Functor>
class AutoDiffBlockImpl final : public AutoDiffBlock {
  static_assert(kNumInputs > 0, "a block needs at least one input");
  static_assert(kNumOutputs > 0, "a block needs at least one output");

 public:
  explicit AutoDiffBlockImpl(Functor functor) : functor_(std::move(functor)) {}

  int num_inputs() const override { return kNumInputs; }
  int num_outputs() const override { return kNumOutputs; }

  bool Evaluate(const double* inputs, double* outputs) const override {
    return functor_(inputs, outputs) && AllFinite(outputs, kNumOutputs);
  }

  bool EvaluateJacobian(const double* inputs, double* outputs,
                        double* jacobian) const override {
    return JetJacobian<kNumInputs, kNumOutputs>(functor_, inputs, outputs,
                                                jacobian);
  }

  bool EvaluateHessian(const double* inputs, const double* weights,
                       double* hessian) const override {
    using Inner = ceres::Jet<double, kNumInputs>;
    using Outer = ceres::Jet<Inner, kNumInputs>;
    auto& s = NestedJetScratch<Outer, kNumInputs, kNumOutputs>::ForThisThread();
    // Outer derivative k of the inner derivative k' is d2/du_k du_k'.
    for (int k = 0; k < kNumInputs; ++k) {
      s.inputs[k] = Outer(Inner(inputs[k], k), k);
    }
    if (!functor_(s.inputs.data(), s.outputs.data())) return false;
    // A non-finite value makes the point unusable even where its second
    // derivatives happen to be finite (a NaN constant has none).
    for (int r = 0; r < kNumOutputs; ++r) {
      if (weights[r] != 0.0 && !std::isfinite(s.outputs[r].a.a)) return false;
    }
    int p = 0;
    for (int i = 0; i < kNumInputs; ++i) {
      for (int j = 0; j <= i; ++j, ++p) {
        double h = 0.0;
        for (int r = 0; r < kNumOutputs; ++r) {
          if (weights[r] != 0.0) h += weights[r] * s.outputs[r].v[i].v[j];
        }
        hessian[p] = h;
      }
    }
    return AllFinite(hessian, kNumInputs * (kNumInputs + 1) / 2);
  }

 private:
  Functor functor_;
};

// A functor declared affine in its inputs (AddLinearConstraintBlock,
// AddLinearObjectiveTerm). Its Jacobian is taken once, by Jets at u = 0;
// values cost one double evaluation and the Hessian is zero, so no nested
// Jet is ever instantiated. The declaration is checked once, at a second,
// generic point u = p: the Jacobian there must be the same and the values
// must be f(0) + J p. A functor that is not affine fails that check (not a
// proof: it could in principle be affine at exactly these two points).
template <int kNumInputs, int kNumOutputs, class Functor>
class LinearBlockImpl final : public AutoDiffBlock {
  static_assert(kNumInputs > 0, "a block needs at least one input");
  static_assert(kNumOutputs > 0, "a block needs at least one output");

 public:
  explicit LinearBlockImpl(Functor functor)
      : functor_(std::move(functor)), error_(TakeJacobianAndCheck()) {}

  int num_inputs() const override { return kNumInputs; }
  int num_outputs() const override { return kNumOutputs; }
  bool is_linear() const override { return true; }
  std::string linearity_error() const override { return error_; }

  bool Evaluate(const double* inputs, double* outputs) const override {
    return functor_(inputs, outputs) && AllFinite(outputs, kNumOutputs);
  }

  bool EvaluateJacobian(const double* inputs, double* outputs,
                        double* jacobian) const override {
    if (!Evaluate(inputs, outputs)) return false;
    std::copy(jacobian_.begin(), jacobian_.end(), jacobian);
    return true;
  }

  bool EvaluateHessian(const double*, const double*,
                       double* hessian) const override {
    std::fill(hessian, hessian + kNumInputs * (kNumInputs + 1) / 2, 0.0);
    return true;
  }

 private:
  // Relative: an affine functor's Jet derivatives do not depend on the
  // point at all, and its values differ from f(0) + J p by rounding only.
  static constexpr double kTolerance = 1e-10;

  // A generic point, O(1) and different in every entry.
  static double ProbeInput(int k) {
    return (k % 2 == 0 ? 0.5 : -0.7) + 0.0371 * k;
  }

  // Takes jacobian_ at u = 0 and compares the functor at the probe point
  // with the plane through f(0); returns why it is not affine, or "".
  std::string TakeJacobianAndCheck() {
    double zero[kNumInputs] = {}, offset[kNumOutputs];
    if (!JetJacobian<kNumInputs, kNumOutputs>(functor_, zero, offset,
                                              jacobian_.data())) {
      return "its functor fails or is not finite at u = 0";
    }
    double probe[kNumInputs], values[kNumOutputs];
    std::array<double, kNumOutputs * kNumInputs> slopes;
    for (int k = 0; k < kNumInputs; ++k) probe[k] = ProbeInput(k);
    if (!JetJacobian<kNumInputs, kNumOutputs>(functor_, probe, values,
                                              slopes.data())) {
      return "its functor fails or is not finite at a test point";
    }
    for (int r = 0; r < kNumOutputs; ++r) {
      const std::string error =
          CheckRow(r, offset[r], probe, values[r], slopes.data());
      if (!error.empty()) return error;
    }
    return std::string();
  }

  // Row r at the probe point: the same slopes, and the value on the plane.
  std::string CheckRow(int r, double offset, const double* probe, double value,
                       const double* slopes) const {
    const std::string row = "output " + std::to_string(r);
    double plane = offset, scale = std::abs(offset);
    for (int k = 0; k < kNumInputs; ++k) {
      const double a = jacobian_[r * kNumInputs + k];
      const double b = slopes[r * kNumInputs + k];
      if (std::abs(a - b) > kTolerance * std::max(1.0, std::abs(a))) {
        return "its Jacobian is not constant (" + row + ", input " +
               std::to_string(k) + ")";
      }
      plane += a * probe[k];
      scale += std::abs(a * probe[k]);
    }
    if (std::abs(value - plane) > kTolerance * std::max(1.0, scale)) {
      return "its value is not affine (" + row + ")";
    }
    return std::string();
  }

  Functor functor_;
  // Declared before error_, whose initializer fills it.
  std::array<double, kNumOutputs* kNumInputs> jacobian_ = {};
  std::string error_;
};

}  // namespace internal

// A block of AddStateBlock: where it reads, how, and its rows' bounds.
struct StateBlockOptions {
  std::string family = "c";  // names the rows in reports
  std::vector<int> inputs;   // kNumInputs variable indices (may repeat)
  // A, kNumState x kNumInputs, row-major: the functor reads z = A u. Columns
  // of zeros are inputs the functor ignores (padding).
  std::vector<double> state_map;
  // One bound per constraint row: kNumOutputs, minus the outputs that make
  // the objective term (1, or objective_residuals).
  std::vector<double> lower, upper;
  bool adds_objective = false;
  // With adds_objective: the objective term is 1/2 sum_k r_k^2 of the
  // functor's last `objective_residuals` outputs r (0: the last output
  // itself). The block then has one objective output, that sum.
  int objective_residuals = 0;
  // The states in which the functor may be nonlinear, at most kNumCurved
  // distinct ones (empty: all; kNumCurved is kNumState by default). Every
  // output, rows and residuals, must be affine in the other states jointly
  // for fixed curved states; the Hessian then differentiates twice over
  // the curved states only. Not checked ("Curved states" above).
  std::vector<int> curved_states;
};

class AutoDiffNlp : public Nlp {
 public:
  AutoDiffNlp();
  ~AutoDiffNlp() override;
  AutoDiffNlp(const AutoDiffNlp&) = delete;
  AutoDiffNlp& operator=(const AutoDiffNlp&) = delete;

  // ---- Building -----------------------------------------------------------

  // Appends `count` variables with the same bounds and starting value and
  // returns the index of the first; the others follow contiguously. `name`
  // is reported as "name[k]" (or "name" for a single variable). Bounds may
  // be +-infinity; the start may lie outside them (solvers project it).
  int AddVariables(int count, double lower, double upper, double start,
                   const std::string& name = "x");
  // The same with one bound and start per variable (equal sizes).
  int AddVariables(const std::vector<double>& lower,
                   const std::vector<double>& upper,
                   const std::vector<double>& start,
                   const std::string& name = "x");
  // Changes one variable after it was added (also after Finalize()).
  void SetStartingPoint(int index, double value);
  void SetVariableBounds(int index, double lower, double upper);
  // Renames one constraint row in reports (constraint_family), for blocks
  // whose rows are of several kinds; also after Finalize(). Throws
  // std::invalid_argument for a row the NLP does not have.
  void SetConstraintFamily(int row, const std::string& family);

  // Appends kNumOutputs constraints lower[r] <= y_r(u) <= upper[r], where
  // u_k = x[input_indices[k]] and y = functor(u) (see the header comment),
  // and returns the index of the first constraint row; the block's rows
  // follow contiguously. `family` names the rows in reports ("dynamics").
  template <int kNumInputs, int kNumOutputs, class Functor>
  int AddConstraintBlock(const std::string& family, Functor functor,
                         std::vector<int> input_indices,
                         std::vector<double> lower, std::vector<double> upper) {
    return AddBlock(
        "AddConstraintBlock", family,
        std::make_unique<
            internal::AutoDiffBlockImpl<kNumInputs, kNumOutputs, Functor>>(
            std::move(functor)),
        std::move(input_indices), std::move(lower), std::move(upper));
  }

  // AddConstraintBlock for a functor that is affine in its inputs (see
  // "Linear blocks" above): the same rows, with a constant Jacobian taken
  // once and no Hessian entries. Throws std::invalid_argument, naming the
  // block, when the functor fails a linearity check.
  template <int kNumInputs, int kNumOutputs, class Functor>
  int AddLinearConstraintBlock(const std::string& family, Functor functor,
                               std::vector<int> input_indices,
                               std::vector<double> lower,
                               std::vector<double> upper) {
    return AddBlock(
        "AddLinearConstraintBlock", family,
        std::make_unique<
            internal::LinearBlockImpl<kNumInputs, kNumOutputs, Functor>>(
            std::move(functor)),
        std::move(input_indices), std::move(lower), std::move(upper));
  }

  // Adds functor(u) to the objective, u_k = x[input_indices[k]]; the
  // functor writes one value. Terms are summed; with none, f = 0.
  template <int kNumInputs, class Functor>
  void AddObjectiveTerm(Functor functor, std::vector<int> input_indices) {
    AddTerm(
        std::make_unique<internal::AutoDiffBlockImpl<kNumInputs, 1, Functor>>(
            std::move(functor)),
        std::move(input_indices));
  }

  // AddObjectiveTerm for a functor affine in its inputs (a constant
  // gradient, no Hessian entries); checked like AddLinearConstraintBlock.
  template <int kNumInputs, class Functor>
  void AddLinearObjectiveTerm(Functor functor, std::vector<int> input_indices) {
    AddTerm(std::make_unique<internal::LinearBlockImpl<kNumInputs, 1, Functor>>(
                std::move(functor)),
            std::move(input_indices));
  }

  // Adds 1/2 sum_k r_k(u)^2 to the objective, u_k = x[input_indices[k]],
  // r = functor(u) with kNumResiduals outputs, and declares the r_k as
  // residuals of the NLP (see "Least squares" above). Returns the index of
  // the first residual; the term's residuals follow contiguously.
  template <int kNumInputs, int kNumResiduals, class Functor>
  int AddResidualTerm(Functor functor, std::vector<int> input_indices) {
    return AddResidual(
        std::make_unique<
            internal::AutoDiffBlockImpl<kNumInputs, kNumResiduals, Functor>>(
            std::move(functor)),
        std::move(input_indices));
  }

  // Appends a block whose functor reads z = A u (see "Blocks over a reduced
  // state" above): `functor` has kNumState inputs and kNumOutputs outputs,
  // the last of which is added to the objective when
  // options.adds_objective (the last objective_residuals, as 1/2 |r|^2);
  // second derivatives run over kNumCurved curved states ("Curved
  // states"). Returns the index of the first constraint row
  // (num_constraints() before the call when the block has no rows).
  template <int kNumInputs, int kNumState, int kNumOutputs,
            int kNumCurved = kNumState, class Functor>
  int AddStateBlock(const StateBlockOptions& options, Functor functor) {
    CheckStateOptions(options, kNumInputs, kNumState, kNumOutputs, kNumCurved);
    return AddBlock(
        "AddStateBlock", options.family,
        std::make_unique<internal::StateBlockImpl<
            kNumInputs, kNumState, kNumOutputs, kNumCurved, Functor>>(
            std::move(functor), options.state_map, options.curved_states,
            options.objective_residuals),
        options.inputs, options.lower, options.upper, options.adds_objective);
  }

  // Builds the Jacobian and Hessian patterns and the scratch space.
  // Idempotent; called by the first Nlp query if not called before.
  void Finalize() { EnsureFinalized(); }
  bool is_finalized() const { return finalized_; }

  int num_constraint_blocks() const { return static_cast<int>(blocks_.size()); }
  int num_objective_terms() const { return static_cast<int>(terms_.size()); }
  int num_residual_terms() const { return static_cast<int>(residuals_.size()); }

  // ---- Nlp ----------------------------------------------------------------

  int num_variables() const override {
    return static_cast<int>(x_lower_.size());
  }
  int num_constraints() const override {
    return static_cast<int>(c_lower_.size());
  }
  void GetBounds(double* x_lower, double* x_upper, double* c_lower,
                 double* c_upper) const override;
  void GetStartingPoint(double* x) const override;

  bool EvalObjective(const double* x, double* f) override;
  bool EvalGradient(const double* x, double* gradient) override;
  bool EvalConstraints(const double* x, double* c) override;

  int num_jacobian_nonzeros() const override;
  void GetJacobianStructure(int* rows, int* cols) const override;
  bool EvalJacobian(const double* x, double* values) override;

  bool has_hessian() const override { return true; }
  int num_hessian_nonzeros() const override;
  void GetHessianStructure(int* rows, int* cols) const override;
  bool EvalHessian(const double* x, double objective_factor,
                   const double* multipliers, double* values) override;

  std::string constraint_family(int i) const override;
  std::string variable_name(int j) const override;

  // True when the objective is made of residual terms only (no objective
  // term, and no block that adds one).
  bool has_residuals() const override;
  int num_residuals() const override { return num_residuals_; }
  int num_residual_jacobian_nonzeros() const override;
  void GetResidualJacobianStructure(int* rows, int* cols) const override;
  bool EvalResiduals(const double* x, double* residuals) override;
  bool EvalResidualJacobian(const double* x, double* values) override;

 private:
  // A constraint block or objective term with its place in the NLP.
  // A constraint block's outputs are its rows, then (has_objective) one
  // objective term.
  struct Block {
    std::unique_ptr<internal::AutoDiffBlock> function;
    std::vector<int> inputs;
    int first_row = 0;  // constraint blocks only
    int num_rows = 0;
    bool has_objective = false;
    bool linear = false;  // skipped by EvalHessian (its slots stay zero)
  };

  // Where a block's derivatives go, filled by Finalize(). The Jacobian block
  // occupies the block's rows times num_unique_inputs columns from
  // jacobian_offset on, row-major; unique_position[k] is input k's column
  // among them (inputs may repeat).
  struct BlockLayout {
    std::vector<int> unique_position;
    int num_unique_inputs = 0;
    int jacobian_offset = 0;
    // Slot of local Hessian entry (i, j), i >= j, in packed order.
    std::vector<int> hessian_slots;
  };

  // One contiguous range of variables added together.
  struct VariableSet {
    int first = 0;
    int count = 0;
    std::string name;
  };

  // A cached evaluation: `values` hold at point `x` when `valid`.
  struct Cache {
    std::vector<double> x;
    std::vector<double> values;
    bool valid = false;
  };

  // The index of `family` in families_, added if new.
  int FamilyIndex(const std::string& family);
  // `method`: the public method that adds the block, for its errors.
  int AddBlock(const char* method, const std::string& family,
               std::unique_ptr<internal::AutoDiffBlock> function,
               std::vector<int> inputs, std::vector<double> lower,
               std::vector<double> upper, bool has_objective = false);
  void CheckStateOptions(const StateBlockOptions& options, int num_inputs,
                         int num_state, int num_outputs, int num_curved) const;
  void AddTerm(std::unique_ptr<internal::AutoDiffBlock> function,
               std::vector<int> inputs);
  int AddResidual(std::unique_ptr<internal::AutoDiffBlock> function,
                  std::vector<int> inputs);
  // Also rejects a block declared linear whose functor is not.
  void CheckInputs(const std::string& what, const internal::AutoDiffBlock& f,
                   const std::vector<int>& inputs) const;
  void CheckNotFinalized(const char* what) const;
  void EnsureFinalized() const;
  void BuildJacobianPattern() const;
  void BuildHessianPattern() const;
  void BuildResidualPattern() const;
  // Lays out the dense row blocks of `blocks` (rows from block.first_row,
  // one column per distinct input) and appends their triplets.
  static void LayOutRowBlocks(const std::vector<Block>& blocks,
                              std::vector<BlockLayout>* layouts,
                              std::vector<int>* rows, std::vector<int>* cols);
  // Adds the block's local Jacobian (local_jacobian_) into its slots.
  void ScatterJacobian(const Block& block, const BlockLayout& layout,
                       double* values) const;
  // Adds the block's packed local Hessian (local_hessian_) into its slots.
  void ScatterHessian(const Block& block, const BlockLayout& layout,
                      double* values) const;
  // The residual terms' part of f, the gradient (when not null) and of the
  // Hessian (packed into `values`, times sigma).
  bool AddResidualObjective(const double* x, double* f, double* gradient);
  bool AddResidualHessian(const double* x, double sigma, double* values);
  void SizeScratch() const;

  const double* Gather(const Block& block, const double* x);
  bool ComputeObjective(const double* x, double* f);
  bool ComputeObjectiveAndGradient(const double* x, double* f,
                                   double* gradient);
  bool ComputeConstraints(const double* x, double* c);
  bool ComputeConstraintsAndJacobian(const double* x, double* c,
                                     double* values);
  bool Cached(const Cache& cache, const double* x) const;
  void Store(Cache* cache, const double* x, const double* values, int count);

  std::vector<double> x_lower_, x_upper_, x_start_;
  std::vector<VariableSet> variable_sets_;
  std::vector<double> c_lower_, c_upper_;
  std::vector<int> row_family_;  // index into families_, per constraint row
  std::vector<std::string> families_;
  std::vector<Block> blocks_;     // constraint blocks, in row order
  std::vector<Block> terms_;      // objective terms
  std::vector<Block> residuals_;  // residual terms, first_row = residual
  int num_residuals_ = 0;

  // Patterns, layouts and scratch, built once by Finalize(). They are
  // mutable because the const Nlp queries finalize lazily.
  mutable bool finalized_ = false;
  mutable std::vector<int> jacobian_rows_, jacobian_cols_;
  mutable std::vector<int> hessian_rows_, hessian_cols_;
  mutable std::vector<BlockLayout> block_layouts_, term_layouts_;
  mutable std::vector<int> residual_rows_, residual_cols_;
  mutable std::vector<BlockLayout> residual_layouts_;
  mutable std::vector<double> local_inputs_, local_outputs_, local_jacobian_,
      local_hessian_, local_weights_;

  Cache objective_cache_, gradient_cache_, constraint_cache_, jacobian_cache_;
  Cache residual_cache_, residual_jacobian_cache_;
};

}  // namespace walkopt

#endif  // WALKOPT_AUTODIFF_NLP_H_
