#include "cli/bench_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "number_format.h"

namespace walkopt {
namespace cli {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// What SameOptimumSummary counts as the same optimum, and as fast enough
// (its sentence states both).
constexpr double kSameOptimumTolerance = 1e-6;
constexpr double kTargetSpeedup = 3.0;
// IPOPT's objective is accurate to kSameOptimumTolerance at this
// solver.tolerance without its bound relaxation (docs/performance.md, "The
// same optimum"); SameOptimumSummary advises it where a solve ran looser.
constexpr double kSameOptimumSolverTolerance = 1e-12;
// What GridScalingSummary holds the growth per iteration against: this
// many times the growth of the nodes.
constexpr double kLinearAllowance = 1.3;

const BenchRow* FindRow(const std::vector<BenchRow>& rows,
                        const std::string& case_id,
                        const std::string& backend) {
  for (const BenchRow& row : rows) {
    if (row.case_id == case_id && row.backend == backend) return &row;
  }
  return nullptr;
}

// A fixed number of significant digits for the tables (the CSV keeps every
// digit).
std::string Short(double value, int digits = 3) {
  if (std::isnan(value)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof(text), "%.*g", digits, value);
  return text;
}

// Milliseconds from seconds: 3 significant digits, without an exponent up
// to hours.
std::string Milliseconds(double seconds) {
  const double ms = 1e3 * seconds;
  if (!(ms >= 1e3 && ms < 1e7)) return Short(ms);
  char text[32];
  std::snprintf(text, sizeof(text), "%.0f", ms);
  return text;
}

std::string Percent(double part, double whole) {
  if (!(whole > 0.0)) return "n/a";
  char text[16];
  std::snprintf(text, sizeof(text), "%.0f", 100.0 * part / whole);
  return text;
}

std::string Mebibytes(int64_t bytes) {
  if (bytes < 0) return "n/a";
  return Short(static_cast<double>(bytes) / (1024.0 * 1024.0));
}

// CSV: empty where a value is not available.
std::string CsvNumber(double value) {
  return std::isnan(value) ? "" : FormatDouble(value);
}
std::string CsvCount(int64_t value) {
  return value < 0 ? "" : std::to_string(value);
}

double SecondsPerIteration(const BenchRow& row) {
  return row.iterations > 0 ? row.median.solver_seconds / row.iterations : kNan;
}

double OwnGridSecondsPerIteration(const BenchRow& row) {
  return row.own_grid_iterations > 0
             ? row.median.own_grid_seconds / row.own_grid_iterations
             : kNan;
}

// The cases of one backend and model on one grid, pooled: seconds per
// iteration over all their iterations, and the largest peak heap.
struct GridPool {
  double seconds = 0.0;
  int iterations = 0;
  int64_t peak_heap_bytes = -1;  // -1: not measured
  double SecondsPerIteration() const {
    return iterations > 0 ? seconds / iterations : kNan;
  }
};

}  // namespace

void CompareBackends(std::vector<BenchRow>* rows) {
  for (BenchRow& row : *rows) {
    row.objective_relative_difference = kNan;
    row.time_ratio_ipopt_over_sqp = kNan;
    const BenchRow* sqp = FindRow(*rows, row.case_id, "sqp");
    const BenchRow* ipopt = FindRow(*rows, row.case_id, "ipopt");
    if (sqp == nullptr || ipopt == nullptr) continue;
    const double scale =
        std::max(std::abs(sqp->objective), std::abs(ipopt->objective));
    row.objective_relative_difference =
        scale > 0.0 ? std::abs(sqp->objective - ipopt->objective) / scale : 0.0;
    if (sqp->median.solver_seconds > 0.0) {
      row.time_ratio_ipopt_over_sqp =
          ipopt->median.solver_seconds / sqp->median.solver_seconds;
    }
  }
}

const std::vector<std::string>& BenchColumns() {
  static const std::vector<std::string> columns = {
      "case",
      "backend",
      "status",
      "converged",
      "variables",
      "repeats",
      "iterations",
      "factorizations",
      "objective_evaluations",
      "constraint_evaluations",
      "gradient_evaluations",
      "jacobian_evaluations",
      "hessian_evaluations",
      "median_seconds",
      "min_seconds",
      "max_seconds",
      "median_case_seconds",
      "seconds_per_iteration",
      "evaluation_seconds",
      "linear_solver_seconds",
      "other_seconds",
      "peak_heap_bytes",
      "objective",
      "max_violation",
      "objective_relative_difference",
      "time_ratio_ipopt_over_sqp",
      "nodes",
      "own_grid_iterations",
      "own_grid_seconds_per_iteration",
  };
  return columns;
}

std::string BenchCsv(const std::vector<BenchRow>& rows) {
  std::ostringstream out;
  const std::vector<std::string>& columns = BenchColumns();
  for (size_t k = 0; k < columns.size(); ++k) {
    out << (k == 0 ? "" : ",") << columns[k];
  }
  out << "\n";
  for (const BenchRow& r : rows) {
    out << r.case_id << "," << r.backend << "," << r.status << ","
        << (r.converged ? "true" : "false") << "," << r.num_variables << ","
        << r.repeats << "," << r.iterations << "," << CsvCount(r.factorizations)
        << "," << r.objective_evaluations << "," << r.constraint_evaluations
        << "," << r.gradient_evaluations << "," << r.jacobian_evaluations << ","
        << r.hessian_evaluations << "," << FormatDouble(r.median.solver_seconds)
        << "," << FormatDouble(r.min_seconds) << ","
        << FormatDouble(r.max_seconds) << ","
        << FormatDouble(r.median.case_seconds) << ","
        << CsvNumber(SecondsPerIteration(r)) << ","
        << FormatDouble(r.median.evaluation_seconds) << ","
        << FormatDouble(r.median.linear_solver_seconds) << ","
        << FormatDouble(r.median.other_seconds) << ","
        << CsvCount(r.peak_heap_bytes) << "," << FormatDouble(r.objective)
        << "," << FormatDouble(r.max_violation) << ","
        << CsvNumber(r.objective_relative_difference) << ","
        << CsvNumber(r.time_ratio_ipopt_over_sqp) << "," << r.num_nodes << ","
        << r.own_grid_iterations << ","
        << CsvNumber(OwnGridSecondsPerIteration(r)) << "\n";
  }
  return out.str();
}

std::string BenchMarkdownTable(const std::vector<BenchRow>& rows) {
  std::ostringstream out;
  out << "| case | backend | status | n | iter | fact | f+c evals | "
         "derivative evals (g/J/H) | median s (min-max) | ms/iter | "
         "eval/LA/rest % | peak heap MiB | objective | max violation | "
         "rel. obj. diff | IPOPT/SQP time |\n"
      << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
         "---:|---:|---:|\n";
  for (const BenchRow& r : rows) {
    const BenchSample& m = r.median;
    out << "| " << r.case_id << " | " << r.backend << " | " << r.status << " | "
        << r.num_variables << " | " << r.iterations << " | "
        << (r.factorizations < 0 ? "n/a" : std::to_string(r.factorizations))
        << " | " << r.objective_evaluations + r.constraint_evaluations << " | "
        << r.gradient_evaluations << "/" << r.jacobian_evaluations << "/"
        << r.hessian_evaluations << " | " << Short(m.solver_seconds) << " ("
        << Short(r.min_seconds) << "-" << Short(r.max_seconds) << ") | "
        << Milliseconds(SecondsPerIteration(r)) << " | "
        << Percent(m.evaluation_seconds, m.solver_seconds) << "/"
        << Percent(m.linear_solver_seconds, m.solver_seconds) << "/"
        << Percent(m.other_seconds, m.solver_seconds) << " | "
        << Mebibytes(r.peak_heap_bytes) << " | " << Short(r.objective, 7)
        << " | " << Short(r.max_violation, 2) << " | "
        << Short(r.objective_relative_difference, 2) << " | "
        << Short(r.time_ratio_ipopt_over_sqp) << " |\n";
  }
  return out.str();
}

std::string SameOptimumSummary(const std::vector<BenchRow>& rows) {
  auto has = [&rows](const char* backend) {
    return std::any_of(rows.begin(), rows.end(), [backend](const BenchRow& r) {
      return r.backend == backend;
    });
  };
  if (!has("ipopt") || !has("sqp")) return "";  // nothing to compare
  int both = 0, same = 0, fast = 0;
  bool tight = true;
  for (const BenchRow& sqp : rows) {
    if (sqp.backend != "sqp") continue;
    const BenchRow* ipopt = FindRow(rows, sqp.case_id, "ipopt");
    if (ipopt == nullptr || !sqp.converged || !ipopt->converged) continue;
    ++both;
    tight &= ipopt->solver_tolerance <= kSameOptimumSolverTolerance &&
             ipopt->ipopt_bound_relax_factor == 0.0;
    if (!(sqp.objective_relative_difference <= kSameOptimumTolerance)) continue;
    ++same;
    fast += sqp.time_ratio_ipopt_over_sqp >= kTargetSpeedup;
  }
  std::ostringstream out;
  out << "Both backends converged on " << Counted(both, "case") << "; on "
      << same
      << " of them they reach the same optimum (rel. obj. diff <= 1e-6), "
      << "and on " << fast
      << " of those walkopt's SQP is at least 3 times faster.";
  if (!tight) {
    out << " IPOPT stops within its tolerance of a barrier problem with "
           "relaxed bounds, which leaves its objective a few 1e-5 from the "
           "SQP's at the same optimum at the default solver.tolerance of "
           "1e-8; to compare optima to 1e-6 run with --set "
           "solver.tolerance="
        << Short(kSameOptimumSolverTolerance)
        << " --set solver.ipopt_bound_relax_factor=0 (docs/performance.md).";
  }
  out << "\n";
  return out.str();
}

std::string GridScalingSummary(const std::vector<BenchRow>& rows) {
  // backend, model -> nodes -> pool; in the order the rows first name them.
  std::vector<std::pair<std::string, std::string>> groups;
  std::map<std::pair<std::string, std::string>, std::map<int, GridPool>> pools;
  for (const BenchRow& row : rows) {
    const auto key = std::make_pair(row.backend, row.model);
    if (pools.count(key) == 0) groups.push_back(key);
    GridPool& pool = pools[key][row.num_nodes];
    pool.seconds += row.median.own_grid_seconds;
    pool.iterations += row.own_grid_iterations;
    pool.peak_heap_bytes = std::max(pool.peak_heap_bytes, row.peak_heap_bytes);
  }
  std::ostringstream out;
  for (const auto& key : groups) {
    const std::map<int, GridPool>& grids = pools[key];
    if (grids.size() < 2) continue;
    const auto& [coarse_nodes, coarse] = *grids.begin();
    const auto& [fine_nodes, fine] = *grids.rbegin();
    const double nodes = static_cast<double>(fine_nodes) / coarse_nodes;
    const double time =
        fine.SecondsPerIteration() / coarse.SecondsPerIteration();
    out << "Grid scaling (" << key.first << ", model " << key.second
        << "): the time per iteration on the case's own grid grows "
        << Short(time) << " x from N = " << coarse_nodes << " ("
        << Milliseconds(coarse.SecondsPerIteration())
        << " ms) to N = " << fine_nodes << " ("
        << Milliseconds(fine.SecondsPerIteration()) << " ms), for "
        << Short(nodes) << " x the nodes: " << Short(time / nodes)
        << " x linear (target at most " << Short(kLinearAllowance) << " x)";
    if (coarse.peak_heap_bytes > 0 && fine.peak_heap_bytes > 0) {
      out << "; the peak heap grows "
          << Short(static_cast<double>(fine.peak_heap_bytes) /
                   coarse.peak_heap_bytes)
          << " x";
    }
    out << ".\n";
  }
  return out.str();
}

std::string ThroughputCsv(const ThroughputResult& t) {
  std::ostringstream out;
  out << "threads,cases,failed,seconds,cases_per_second\n";
  out << "1," << t.cases << "," << t.failed_one_thread << ","
      << FormatDouble(t.seconds_one_thread) << ","
      << FormatDouble(t.cases / t.seconds_one_thread) << "\n";
  out << "2," << t.cases << "," << t.failed_two_threads << ","
      << FormatDouble(t.seconds_two_threads) << ","
      << FormatDouble(t.cases / t.seconds_two_threads) << "\n";
  return out.str();
}

std::string ThroughputMarkdown(const ThroughputResult& t) {
  const double one = t.cases / t.seconds_one_thread;
  const double two = t.cases / t.seconds_two_threads;
  std::ostringstream out;
  out << "| threads | cases | not converged | wall s | cases/s |\n"
      << "|---:|---:|---:|---:|---:|\n"
      << "| 1 | " << t.cases << " | " << t.failed_one_thread << " | "
      << Short(t.seconds_one_thread) << " | " << Short(one) << " |\n"
      << "| 2 | " << t.cases << " | " << t.failed_two_threads << " | "
      << Short(t.seconds_two_threads) << " | " << Short(two) << " |\n\n"
      << "Throughput ratio (2 threads / 1 thread): " << Short(two / one)
      << " (target >= 1.8).\n";
  return out.str();
}

std::string BenchMarkdown(const std::string& preamble,
                          const std::vector<BenchRow>& rows,
                          const ThroughputResult* throughput) {
  std::ostringstream out;
  out << preamble << "\n" << BenchMarkdownTable(rows);
  for (const std::string& summary :
       {SameOptimumSummary(rows), GridScalingSummary(rows)}) {
    if (!summary.empty()) out << "\n" << summary;
  }
  int failed = 0;
  for (const BenchRow& row : rows) failed += !row.converged;
  if (failed > 0) {
    out << "\n"
        << failed << " of " << rows.size()
        << " solves did not converge: their times, objectives and "
           "violations are those of the point where the solver stopped "
           "(status column), not of an optimum (none where the case stopped "
           "before its first solve: nan).\n\n";
    for (const BenchRow& row : rows) {
      if (row.converged) continue;
      out << "- " << row.case_id << " (" << row.backend << "): " << row.status
          << ": " << row.message << "\n";
    }
  }
  if (throughput != nullptr) {
    out << "\n## Batch throughput\n\n" << ThroughputMarkdown(*throughput);
  }
  return out.str();
}

}  // namespace cli
}  // namespace walkopt
