// Micro-benchmarks of the walking-step problem's building blocks, for grids
// of N = 19 .. 2000 nodes (control points growing with N):
//   - one interior node's constraint block: values, Jacobian (Jet) and
//     Hessian (nested Jet), over its inputs and over its state;
//   - the assembled NLP's constraints, Jacobian and Hessian of the
//     Lagrangian;
//   - one KKT factorization and solve (CHOLMOD simplicial LDL') of the
//     SQP's regularized system;
//   - one SQP iteration.
//
//   make bench                    # or build/bin/walkopt_benchmarks
//   build/bin/walkopt_benchmarks --benchmark_filter=Hessian
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "kkt_solver.h"
#include "spline_fit.h"
#include "sqp_kkt_system.h"
#include "walking_step_blocks.h"
#include "walkopt/cubic_bspline.h"
#include "walkopt/sqp_solver.h"
#include "walkopt/walking_step_problem.h"

namespace walkopt {
namespace {

WalkingStepOptions GridOptions(int nodes) {
  WalkingStepOptions options;
  options.task.num_nodes = nodes;
  options.task.num_control_points = std::max(9, nodes / 2);
  return options;
}

std::unique_ptr<WalkingStepProblem> MakeProblem(int nodes) {
  const WalkingStepOptions options = GridOptions(nodes);
  return std::make_unique<WalkingStepProblem>(
      options, options.contact.contact_sharpness,
      options.contact.sliding_sharpness);
}

void GridArguments(benchmark::internal::Benchmark* b) {
  for (int n : {19, 50, 100, 200, 500, 1000, 2000}) b->Arg(n);
  b->Unit(benchmark::kMicrosecond);
}

// ---- One node --------------------------------------------------------------
//
// One interior node, evaluated the way the NLP does (AutoDiffBlock), in two
// forms: "Inputs" differentiates the node functor over its 19 inputs and
// its torque cost separately (as walkopt did before docs/performance.md's
// change), "State" over the node's 15 state values z = A u and maps back
// (AddStateBlock), "Merged" also carries the torque cost as one more
// output of the constraint block, so the dynamics are differentiated once,
// "Curved" (what the NLP runs) writes that cost as torque residuals and
// differentiates twice over the 9 curved states q, qd, sl only.

constexpr int kInputs = walking::kBipedNodeInputs;
constexpr int kState = walking::NodeStateSize(kInputs);
using Interior = walking::InteriorNodeConstraints;
using Cost = walking::NodeTorqueCost;
using Merged = walking::WithTorqueCost<Interior>;
constexpr int kLinks = 4;
using Residuals = walking::WithTorqueResiduals<Interior, kLinks>;

struct NodeFixture {
  WalkingStepOptions options;
  walking::NodeContext node;
  double inputs[kInputs];
  double weights[Merged::kNumOutputs];
  std::vector<double> hessian =
      std::vector<double>(kInputs * (kInputs + 1) / 2);
  std::vector<double> outputs = std::vector<double>(Merged::kNumOutputs);
  std::vector<double> jacobian =
      std::vector<double>(Merged::kNumOutputs * kInputs);

  NodeFixture() {
    const double T = options.task.period;
    CubicBSpline spline(options.task.num_control_points, T);
    node.model = &options.model;
    spline.Basis(0.3 * T, node.weights[0], node.weights[1], node.weights[2]);
    node.weight = options.model.total_mass() * options.model.gravity();
    node.length = 0.8;
    node.period = T;
    node.cost_weight = 1e-4;
    WalkingStepProblem problem(options, 1e5, 100.0);
    const std::vector<double> x = problem.InitialGuess();
    const int first = spline.FirstControlPoint(0.3 * T);
    for (int j = 0; j < 4; ++j) {
      for (int k = 0; k < 4; ++k) {
        inputs[4 * j + k] = x[problem.control_point_index(j, first + k)];
      }
    }
    inputs[16] = 0.05;
    inputs[17] = 0.3;
    inputs[18] = x[problem.sl_index()];
    for (int r = 0; r < Merged::kNumOutputs; ++r) weights[r] = 0.1 * (r + 1);
  }

  template <class F>
  auto InputsBlock(const F& f) const {
    using Layout = walking::NodeLayout<F>;
    constexpr int m = F::kNumOutputs;
    return internal::AutoDiffBlockImpl<kInputs, m, Layout>(Layout{f});
  }
  template <class F>
  auto StateBlock(const F& f) const {
    constexpr int m = F::kNumOutputs;
    return internal::StateBlockImpl<kInputs, kState, m, kState, F>(
        f, walking::NodeStateMap(node, kInputs, kState), {}, 0);
  }
  auto CurvedBlock() const {
    constexpr int m = Residuals::kNumOutputs;
    return internal::StateBlockImpl<kInputs, kState, m, 2 * kLinks + 1,
                                    Residuals>(
        Residuals{node}, walking::NodeStateMap(node, kInputs, kState),
        walking::NodeCurvedStates(node), kLinks);
  }
};

void BM_NodeDouble_Inputs(benchmark::State& state) {
  NodeFixture f;
  const auto block = f.InputsBlock(Interior{f.node});
  for (auto _ : state) {
    benchmark::DoNotOptimize(block.Evaluate(f.inputs, f.outputs.data()));
  }
}
BENCHMARK(BM_NodeDouble_Inputs);

void BM_NodeDouble_State(benchmark::State& state) {
  NodeFixture f;
  const auto block = f.StateBlock(Interior{f.node});
  for (auto _ : state) {
    benchmark::DoNotOptimize(block.Evaluate(f.inputs, f.outputs.data()));
  }
}
BENCHMARK(BM_NodeDouble_State);

void BM_NodeJacobian_Inputs(benchmark::State& state) {
  NodeFixture f;
  const auto block = f.InputsBlock(Interior{f.node});
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        block.EvaluateJacobian(f.inputs, f.outputs.data(), f.jacobian.data()));
  }
}
BENCHMARK(BM_NodeJacobian_Inputs);

void BM_NodeJacobian_State(benchmark::State& state) {
  NodeFixture f;
  const auto block = f.StateBlock(Interior{f.node});
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        block.EvaluateJacobian(f.inputs, f.outputs.data(), f.jacobian.data()));
  }
}
BENCHMARK(BM_NodeJacobian_State);

// The node's constraints and cost term: both Hessians, as the NLP adds them.
void BM_NodeHessian_Inputs(benchmark::State& state) {
  NodeFixture f;
  const auto rows = f.InputsBlock(Interior{f.node});
  const auto cost = f.InputsBlock(Cost{f.node});
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        rows.EvaluateHessian(f.inputs, f.weights, f.hessian.data()));
    benchmark::DoNotOptimize(cost.EvaluateHessian(
        f.inputs, f.weights + Interior::kNumOutputs, f.hessian.data()));
  }
}
BENCHMARK(BM_NodeHessian_Inputs)->Unit(benchmark::kMicrosecond);

void BM_NodeHessian_State(benchmark::State& state) {
  NodeFixture f;
  const auto rows = f.StateBlock(Interior{f.node});
  const auto cost = f.StateBlock(Cost{f.node});
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        rows.EvaluateHessian(f.inputs, f.weights, f.hessian.data()));
    benchmark::DoNotOptimize(cost.EvaluateHessian(
        f.inputs, f.weights + Interior::kNumOutputs, f.hessian.data()));
  }
}
BENCHMARK(BM_NodeHessian_State)->Unit(benchmark::kMicrosecond);

void BM_NodeHessian_Merged(benchmark::State& state) {
  NodeFixture f;
  const auto block = f.StateBlock(Merged{f.node});
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        block.EvaluateHessian(f.inputs, f.weights, f.hessian.data()));
  }
}
BENCHMARK(BM_NodeHessian_Merged)->Unit(benchmark::kMicrosecond);

void BM_NodeHessian_Curved(benchmark::State& state) {
  NodeFixture f;
  const auto block = f.CurvedBlock();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        block.EvaluateHessian(f.inputs, f.weights, f.hessian.data()));
  }
}
BENCHMARK(BM_NodeHessian_Curved)->Unit(benchmark::kMicrosecond);

// ---- The assembled NLP -----------------------------------------------------

void BM_Constraints(benchmark::State& state) {
  auto problem = MakeProblem(state.range(0));
  Nlp& nlp = problem->nlp();
  std::vector<double> x = problem->InitialGuess(), c(nlp.num_constraints());
  for (auto _ : state) {
    x[0] += 1e-12;  // defeat the evaluation cache
    benchmark::DoNotOptimize(nlp.EvalConstraints(x.data(), c.data()));
  }
}
BENCHMARK(BM_Constraints)->Apply(GridArguments);

void BM_Jacobian(benchmark::State& state) {
  auto problem = MakeProblem(state.range(0));
  Nlp& nlp = problem->nlp();
  std::vector<double> x = problem->InitialGuess(),
                      values(nlp.num_jacobian_nonzeros());
  for (auto _ : state) {
    x[0] += 1e-12;
    benchmark::DoNotOptimize(nlp.EvalJacobian(x.data(), values.data()));
  }
}
BENCHMARK(BM_Jacobian)->Apply(GridArguments);

void BM_Hessian(benchmark::State& state) {
  auto problem = MakeProblem(state.range(0));
  Nlp& nlp = problem->nlp();
  std::vector<double> x = problem->InitialGuess(),
                      y(nlp.num_constraints(), 0.1),
                      values(nlp.num_hessian_nonzeros());
  for (auto _ : state) {
    x[0] += 1e-12;
    benchmark::DoNotOptimize(
        nlp.EvalHessian(x.data(), 1.0, y.data(), values.data()));
  }
}
BENCHMARK(BM_Hessian)->Apply(GridArguments);

// ---- KKT factorization -----------------------------------------------------

// [H + I, J'; J, -1e-8 I] in the lower-triangle triplet form of kkt_solver.h,
// by the production backend and by cholmod_factorize itself, whose factor
// it reproduces to the bit.
template <KktBackend kBackend>
void BM_KktFactorizeAndSolve(benchmark::State& state) {
  auto problem = MakeProblem(state.range(0));
  Nlp& nlp = problem->nlp();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const std::vector<double> x = problem->InitialGuess();
  std::vector<int> rows, cols;
  std::vector<double> values;
  const int hnz = nlp.num_hessian_nonzeros(), jnz = nlp.num_jacobian_nonzeros();
  rows.resize(hnz);
  cols.resize(hnz);
  values.resize(hnz);
  nlp.GetHessianStructure(rows.data(), cols.data());
  const std::vector<double> y(m, 0.1);
  nlp.EvalHessian(x.data(), 1.0, y.data(), values.data());
  std::vector<int> jr(jnz), jc(jnz);
  std::vector<double> jv(jnz);
  nlp.GetJacobianStructure(jr.data(), jc.data());
  nlp.EvalJacobian(x.data(), jv.data());
  for (int k = 0; k < jnz; ++k) {
    rows.push_back(n + jr[k]);
    cols.push_back(jc[k]);
    values.push_back(jv[k]);
  }
  for (int i = 0; i < n + m; ++i) {
    rows.push_back(i);
    cols.push_back(i);
    values.push_back(i < n ? 1.0 : -1e-8);
  }
  std::unique_ptr<KktSolver> solver = CreateKktSolver(kBackend);
  if (!solver->Analyze(n + m, rows, cols)) {
    state.SkipWithError(solver->error().c_str());
    return;
  }
  std::vector<double> rhs(n + m, 1.0), solution(n + m);
  for (auto _ : state) {
    solver->Factorize(values.data());
    solver->Solve(rhs.data(), solution.data());
    benchmark::DoNotOptimize(solution.data());
  }
  state.counters["dimension"] = n + m;
}
BENCHMARK(BM_KktFactorizeAndSolve<KktBackend::kCholmod>)->Apply(GridArguments);
BENCHMARK(BM_KktFactorizeAndSolve<KktBackend::kCholmodReference>)
    ->Apply(GridArguments);

// An interior point's KKT systems differ from one another only in their
// diagonals: the full assembly (Hessian, Jacobian and diagonals gathered
// into CHOLMOD's matrix) against the diagonals alone (Values::same_blocks),
// each with its numeric factorization.
template <bool kSameBlocks>
void BM_KktSystemFactorize(benchmark::State& state) {
  auto problem = MakeProblem(state.range(0));
  Nlp& nlp = problem->nlp();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const int hnz = nlp.num_hessian_nonzeros(), jnz = nlp.num_jacobian_nonzeros();
  std::vector<int> hr(hnz), hc(hnz), jr(jnz), jc(jnz);
  std::vector<double> hv(hnz), jv(jnz);
  nlp.GetHessianStructure(hr.data(), hc.data());
  nlp.GetJacobianStructure(jr.data(), jc.data());
  const std::vector<double> x = problem->InitialGuess(), y(m, 0.1);
  nlp.EvalHessian(x.data(), 1.0, y.data(), hv.data());
  nlp.EvalJacobian(x.data(), jv.data());
  SqpKktSystem kkt;
  std::string error;
  if (!kkt.Initialize(n, m, hr, hc, jr, jc, KktRegularization(),
                      KktBackend::kCholmod, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<double> sigma(n, 1.0), d(m, 1e-6);
  SqpKktSystem::Values values;
  values.hessian = hv.data();
  values.jacobian = jv.data();
  values.primal_diagonal = sigma.data();
  values.dual_diagonal = d.data();
  if (!kkt.Factorize(values, 1.0)) {  // the blocks, once
    state.SkipWithError(kkt.error().c_str());
    return;
  }
  values.same_blocks = kSameBlocks;
  for (auto _ : state) {
    // delta_w = 1 needs no correction on these systems: one factorization.
    if (!kkt.Factorize(values, 1.0)) {
      state.SkipWithError(kkt.error().c_str());
      return;
    }
  }
  state.counters["factorizations"] = benchmark::Counter(
      kkt.num_factorizations() - 1, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_KktSystemFactorize<false>)->Apply(GridArguments);
BENCHMARK(BM_KktSystemFactorize<true>)->Apply(GridArguments);

// ---- The initial guess's spline fit ----------------------------------------
//
// One joint's least-squares fit on the grid's control points (factorization
// and solve), both methods side by side; SplineFit picks the dense QR up to
// kDenseMaxControlPoints. The dense QR stops at N = 1000: at N = 2000 one
// fit takes seconds.

template <SplineFit::Method kMethod>
void BM_SplineFit(benchmark::State& state) {
  const WalkingStepOptions options = GridOptions(state.range(0));
  const CubicBSpline spline(options.task.num_control_points,
                            options.task.period);
  const int samples = 20 * spline.num_control_points();
  Eigen::VectorXd values(samples);
  for (int s = 0; s < samples; ++s) values[s] = std::sin(0.01 * s);
  for (auto _ : state) {
    const SplineFit fit(spline, samples, kMethod);
    benchmark::DoNotOptimize(fit.Solve(values, {0.0, 0.0}, {0.0, 0.0}));
  }
}
BENCHMARK(BM_SplineFit<SplineFit::Method::kDenseQr>)
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (int n : {19, 50, 100, 200, 500, 1000}) b->Arg(n);
      b->Unit(benchmark::kMicrosecond);
    });
BENCHMARK(BM_SplineFit<SplineFit::Method::kNormalEquations>)
    ->Apply(GridArguments);

// ---- One SQP iteration -----------------------------------------------------

void BM_SqpIteration(benchmark::State& state) {
  auto problem = MakeProblem(state.range(0));
  SqpSolver::Options options;
  options.max_iterations = 1;
  SqpSolver solver(options);
  const WarmStart start{problem->InitialGuess(), {}, {}};
  SolverSummary summary;
  for (auto _ : state) {
    summary = SolverSummary();
    solver.Solve(&problem->nlp(), start, &summary);
    benchmark::DoNotOptimize(summary.objective);
  }
  // The QP's factorization count can change with N; time per
  // factorization separates that from the cost of each one.
  state.counters["factorizations"] = summary.num_factorizations;
  state.counters["per_factorization"] =
      benchmark::Counter(summary.num_factorizations,
                         benchmark::Counter::kIsIterationInvariantRate |
                             benchmark::Counter::kInvert);
}
BENCHMARK(BM_SqpIteration)->Apply(GridArguments);

}  // namespace
}  // namespace walkopt

BENCHMARK_MAIN();
