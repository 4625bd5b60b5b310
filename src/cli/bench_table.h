// The results of `walkopt bench`: one row per case and backend, written as
// bench.csv and bench.md and printed as a table (docs/cli.md lists the
// columns).
#ifndef WALKOPT_SRC_CLI_BENCH_TABLE_H_
#define WALKOPT_SRC_CLI_BENCH_TABLE_H_

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace walkopt {
namespace cli {

// One repeat of one solve (the whole continuation).
struct BenchSample {
  double solver_seconds = 0.0;  // summed over the stages' SolverSummary
  double case_seconds = 0.0;    // SolveWalkingStep, setup and results too
  double evaluation_seconds = 0.0;
  double linear_solver_seconds = 0.0;
  double other_seconds = 0.0;
  // solver_seconds of the stages on the case's own grid (all of them
  // without grid sequencing).
  double own_grid_seconds = 0.0;
  int64_t peak_heap_bytes = -1;  // -1: not measured
};

struct BenchRow {
  std::string case_id;
  std::string backend;  // "sqp", "ipopt"
  std::string status;   // TerminationTypeToString of the last stage
  std::string message;  // the solve's reason for its status
  bool converged = false;
  std::string model;  // PlanarModel::name()
  int num_nodes = 0;  // the case's own grid
  int num_variables = 0;
  int repeats = 0;
  // Over every continuation stage.
  int iterations = 0;
  int own_grid_iterations = 0;  // of the stages on the case's own grid
  int factorizations = -1;      // -1: not reported (IPOPT)
  int objective_evaluations = 0;
  int constraint_evaluations = 0;
  int gradient_evaluations = 0;
  int jacobian_evaluations = 0;
  int hessian_evaluations = 0;
  // The median repeat's (the lower middle one for an even count) times.
  BenchSample median;
  double min_seconds = 0.0;  // solver seconds over the repeats
  double max_seconds = 0.0;
  int64_t peak_heap_bytes = -1;  // the largest over the repeats
  // Of the last stage; NaN when the case stopped before its first stage.
  double objective = std::numeric_limits<double>::quiet_NaN();
  double max_violation = std::numeric_limits<double>::quiet_NaN();  // unscaled
  // The case's solver.tolerance and solver.ipopt_bound_relax_factor, which
  // set how accurate IPOPT's objective is (SameOptimumSummary).
  double solver_tolerance = 0.0;
  double ipopt_bound_relax_factor = 0.0;
  // Against the case's other backend (NaN with only one): |f_a - f_b| /
  // max(|f_a|, |f_b|), and median time IPOPT / median time walkopt's SQP.
  double objective_relative_difference = 0.0;
  double time_ratio_ipopt_over_sqp = 0.0;
};

// Fills objective_relative_difference and time_ratio_ipopt_over_sqp of
// every row from the rows of the same case.
void CompareBackends(std::vector<BenchRow>* rows);

// The batch throughput run (--throughput).
struct ThroughputResult {
  int cases = 0;
  int failed_one_thread = 0, failed_two_threads = 0;
  double seconds_one_thread = 0.0, seconds_two_threads = 0.0;
};

const std::vector<std::string>& BenchColumns();
std::string BenchCsv(const std::vector<BenchRow>& rows);
// The table alone (printed), and the whole bench.md: `preamble` (prose,
// Markdown) before the table, the throughput section when `throughput`.
std::string BenchMarkdownTable(const std::vector<BenchRow>& rows);
std::string BenchMarkdown(const std::string& preamble,
                          const std::vector<BenchRow>& rows,
                          const ThroughputResult* throughput);
// Over the cases both backends solved: how many reach the same optimum
// (relative objective difference <= 1e-6) and, of those, how many with
// IPOPT at least 3 times slower; one sentence, empty unless the rows hold
// IPOPT's.
std::string SameOptimumSummary(const std::vector<BenchRow>& rows);
// For each backend and model with cases on two or more grids: how the time
// per iteration on the case's own grid and the peak heap grow from the
// coarsest grid to the finest, against the nodes (the target: at most
// 1.3 times linear); one sentence each, empty when no model has two grids.
std::string GridScalingSummary(const std::vector<BenchRow>& rows);
std::string ThroughputCsv(const ThroughputResult& throughput);
std::string ThroughputMarkdown(const ThroughputResult& throughput);

}  // namespace cli
}  // namespace walkopt

#endif  // WALKOPT_SRC_CLI_BENCH_TABLE_H_
