// `walkopt bench`: solves every case of a study with each backend on the
// identical NLP, several times, on one thread, and tabulates the median.
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "cli/bench_table.h"
#include "cli/cli.h"
#include "cli/heap_counter.h"
#include "folder_lock.h"
#include "number_format.h"
#include "walkopt/config_error.h"
#include "walkopt/nlp_solver.h"
#include "walkopt/results.h"
#include "walkopt/study.h"
#include "walkopt/study_runner.h"
#include "walkopt/version.h"
#include "walkopt/walking_step.h"

namespace walkopt {
namespace cli {
namespace {

namespace fs = std::filesystem;


// Makes `folder` and runs `write`; should either fail, the levels made here
// are removed again while still empty.
template <class Write>
void WriteInto(const std::string& folder, Write write) {
  const std::vector<fs::path> made = MissingLevels(folder);
  try {
    MakeDirectories(folder);
    write();
  } catch (...) {
    RemoveEmpty(made);
    throw;
  }
}

// Whether bench can write into `folder`, by making it and writing a file
// there; the file, and the folders made for it, go again.
void CheckFolderIsWritable(const std::string& folder) {
  std::error_code code;
  if (fs::exists(folder, code) && !fs::is_directory(folder, code)) {
    throw ConfigError({folder, 0, 0}, "", "not a folder",
                      "a file, not a folder",
                      "a folder for bench.csv and bench.md (choose another "
                      "--out)");
  }
  const std::vector<fs::path> made = MissingLevels(folder);
  // Named as walkopt's temporaries are, so that an interrupted bench leaves
  // nothing that a later run into the folder takes for a file of its own.
  const std::string probe =
      folder + "/.bench.csv.tmp." + std::to_string(::getpid()) + ".0";
  WriteInto(folder, [&] { WriteFileAtomically(probe, ""); });
  std::error_code ignored;
  fs::remove(probe, ignored);
  RemoveEmpty(made);
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// Timings on one core: OpenMP regions of the linear-algebra libraries
// (MUMPS, BLAS) would otherwise take the second core. Returns what was done.
std::string UseOneOpenMpThread() {
  using SetThreads = void (*)(int);
  void* symbol = dlsym(RTLD_DEFAULT, "omp_set_num_threads");
  if (symbol == nullptr) return "OpenMP not loaded";
  reinterpret_cast<SetThreads>(symbol)(1);
  return "OpenMP limited to 1 thread";
}

// The items of "sqp,ipopt", empty ones included (CLI11's own splitting
// drops them, so a stray comma would pass unnoticed).
std::vector<std::string> SplitAtCommas(const std::string& list) {
  std::vector<std::string> items;
  size_t start = 0;
  for (size_t comma; (comma = list.find(',', start)) != std::string::npos;
       start = comma + 1) {
    items.push_back(list.substr(start, comma - start));
  }
  items.push_back(list.substr(start));
  return items;
}

// The backend names of the --backends values; false (with a message) when
// one of them has an empty item.
bool BackendNames(const std::vector<std::string>& lists,
                  std::vector<std::string>* names) {
  for (const std::string& list : lists) {
    for (const std::string& name : SplitAtCommas(list)) {
      if (name.empty()) {
        PrintError("--backends: found an empty item in '" + list +
                   "'; allowed: sqp and ipopt, separated by single commas");
        return false;
      }
      names->push_back(name);
    }
  }
  return true;
}

// The backends to compare; false (with a message) for an empty item, an
// unknown or unavailable backend, or one named twice.
bool ResolveBackends(const std::vector<std::string>& lists,
                     std::vector<SolverBackend>* backends) {
  backends->clear();
  if (lists.empty()) {
    backends->push_back(SolverBackend::kSqp);
    if (IsBackendAvailable(SolverBackend::kIpopt)) {
      backends->push_back(SolverBackend::kIpopt);
    }
    return true;
  }
  std::vector<std::string> names;
  if (!BackendNames(lists, &names)) return false;
  for (const std::string& name : names) {
    SolverBackend backend;
    if (!StringToSolverBackend(name, &backend)) {
      PrintError("--backends: found '" + name +
                 "'; allowed: sqp and ipopt, separated by single commas");
      return false;
    }
    if (!IsBackendAvailable(backend)) {
      PrintError("--backends: walkopt was built without " + name);
      return false;
    }
    if (std::find(backends->begin(), backends->end(), backend) !=
        backends->end()) {
      // A typo as likely as not (sqp,sqp for sqp,ipopt): no silent fix.
      PrintError("--backends: found '" + name +
                 "' twice; allowed: each of sqp and ipopt at most once");
      return false;
    }
    backends->push_back(backend);
  }
  return true;
}

BenchSample SolveOnce(const WalkingStepOptions& options,
                      WalkingStepResult* result) {
  ResetHeapPeak();
  const int64_t base = HeapBytesInUse();
  const auto start = std::chrono::steady_clock::now();
  SolveWalkingStep(options, nullptr, result);
  BenchSample sample;
  sample.case_seconds = SecondsSince(start);
  if (HeapCounterAvailable()) sample.peak_heap_bytes = HeapPeakBytes() - base;
  for (const ContinuationStage& stage : result->stages) {
    const SolverSummary& s = stage.summary;
    sample.solver_seconds += s.total_seconds;
    if (stage.num_nodes == options.task.num_nodes) {
      sample.own_grid_seconds += s.total_seconds;
    }
    sample.evaluation_seconds += s.evaluation_seconds;
    sample.linear_solver_seconds += s.linear_solver_seconds;
    sample.other_seconds += s.other_seconds;
  }
  return sample;
}

// Counts and final values come from one result: they do not depend on the
// repeat (the solves are deterministic), only the times do.
BenchRow MakeRow(const StudyCase& study_case, SolverBackend backend,
                 const WalkingStepResult& result,
                 std::vector<BenchSample> samples) {
  BenchRow row;
  row.case_id = study_case.id;
  row.backend = SolverBackendToString(backend);
  row.status = TerminationTypeToString(result.termination_type);
  row.message = result.message;
  row.converged = result.converged();
  row.model = study_case.options.model.name();
  row.num_nodes = study_case.options.task.num_nodes;
  row.num_variables = static_cast<int>(result.x.size());
  row.solver_tolerance = study_case.options.solver.tolerance;
  row.ipopt_bound_relax_factor =
      study_case.options.solver.ipopt_bound_relax_factor;
  row.repeats = static_cast<int>(samples.size());
  for (const ContinuationStage& stage : result.stages) {
    const SolverSummary& s = stage.summary;
    row.iterations += s.num_iterations;
    if (stage.num_nodes == row.num_nodes) {
      row.own_grid_iterations += s.num_iterations;
    }
    if (s.num_factorizations >= 0) {
      row.factorizations =
          std::max(row.factorizations, 0) + s.num_factorizations;
    }
    row.objective_evaluations += s.num_objective_evaluations;
    row.constraint_evaluations += s.num_constraint_evaluations;
    row.gradient_evaluations += s.num_gradient_evaluations;
    row.jacobian_evaluations += s.num_jacobian_evaluations;
    row.hessian_evaluations += s.num_hessian_evaluations;
  }
  if (!result.stages.empty()) {
    const SolverSummary& last = result.stages.back().summary;
    row.objective = last.objective;
    row.max_violation = last.max_constraint_violation;
  }
  std::sort(samples.begin(), samples.end(),
            [](const BenchSample& a, const BenchSample& b) {
              return a.solver_seconds < b.solver_seconds;
            });
  row.median = samples[(samples.size() - 1) / 2];
  row.min_seconds = samples.front().solver_seconds;
  row.max_seconds = samples.back().solver_seconds;
  for (const BenchSample& sample : samples) {
    row.peak_heap_bytes = std::max(row.peak_heap_bytes, sample.peak_heap_bytes);
  }
  return row;
}

BenchRow BenchCase(const StudyCase& study_case, SolverBackend backend,
                   int repeats, bool quiet) {
  WalkingStepOptions options = study_case.options;
  options.solver.backend = backend;
  options.solver.verbose = false;
  options.solver.log = nullptr;
  std::vector<BenchSample> samples;
  WalkingStepResult result;
  for (int k = 0; k < repeats; ++k) {
    result = WalkingStepResult();
    samples.push_back(SolveOnce(options, &result));
    if (!quiet) {
      std::cerr << "walkopt bench: " << study_case.id << " "
                << SolverBackendToString(backend) << " " << k + 1 << "/"
                << repeats << ": "
                << TerminationTypeToString(result.termination_type) << ", "
                << samples.back().solver_seconds << " s\n";
    }
  }
  return MakeRow(study_case, backend, result, std::move(samples));
}

std::string ThroughputFolder(const std::string& folder, int threads) {
  return folder + "/throughput-" + std::to_string(threads);
}

// Locks the throughput folders that exist, for the whole bench, and
// removes an earlier bench's run of another study there, which RunStudy
// would refuse to mix with this one's: a bench refused there is refused
// before its solves.
std::vector<std::unique_ptr<FolderLock>> ClaimThroughputFolders(
    const Study& study, const std::string& folder) {
  std::vector<std::unique_ptr<FolderLock>> locks;
  for (int threads : {1, 2}) {
    const std::string dir = ThroughputFolder(folder, threads);
    locks.push_back(std::make_unique<FolderLock>(dir, /*create=*/false));
    const RunFolder earlier(dir);
    const std::string stored = earlier.StoredStudyName();
    if (!stored.empty() && stored != study.name) earlier.RemoveRun();
  }
  return locks;
}

// The whole study through the study runner with 1, then 2 threads.
ThroughputResult MeasureThroughput(const Study& study,
                                   const std::string& folder) {
  ThroughputResult t;
  t.cases = static_cast<int>(study.cases.size());
  for (int threads : {1, 2}) {
    RunOptions options;
    options.output_dir = ThroughputFolder(folder, threads);
    options.threads = threads;
    const auto start = std::chrono::steady_clock::now();
    const RunReport report = RunStudy(study, options, nullptr);
    const double seconds = SecondsSince(start);
    (threads == 1 ? t.seconds_one_thread : t.seconds_two_threads) = seconds;
    (threads == 1 ? t.failed_one_thread : t.failed_two_threads) =
        report.num_failed;
  }
  return t;
}

std::string Preamble(const BenchArguments& arguments, const Study& study,
                     const std::string& threads_note) {
  std::ostringstream out;
  out << "# walkopt bench: " << study.name << "\n\n"
      << "walkopt " << WALKOPT_VERSION_STRING << ", `walkopt bench "
      << arguments.config << " --repeats " << arguments.repeats;
  if (!arguments.backends.empty()) {
    out << " --backends ";
    for (size_t k = 0; k < arguments.backends.size(); ++k) {
      out << (k ? "," : "") << arguments.backends[k];
    }
  }
  if (arguments.throughput) out << " --throughput";
  for (const std::string& o : arguments.overrides) out << " --set " << o;
  out << "`.\n\nEvery case is solved from its automatic initial guess (warm "
         "starts off), the whole continuation (with grid sequencing, the "
         "coarse grid's solves are in every count and time), with each "
         "backend on the "
         "same NLP (same starting point, scaling, exact Hessian and "
         "options, the backend aside), "
      << (arguments.repeats == 1 ? std::string("once")
                                 : std::to_string(arguments.repeats) + " times")
      << " on one thread (" << threads_note << "; "
      << std::thread::hardware_concurrency()
      << " hardware threads). Times are solver wall times summed over the "
         "continuation stages: the median repeat, with min-max. ms/iter = "
         "median / iterations. eval/LA/rest = the solver's time split "
         "(derivative and function evaluation / KKT factorizations and "
         "solves / the rest). Peak heap = the largest rise of the "
         "process's live heap bytes during a solve (every malloc, new and "
         "Fortran allocation of every library), over the repeats"
      << (HeapCounterAvailable() ? "" : " (not measured in this build)")
      << ". fact = KKT factorizations (n/a: IPOPT does not report them). "
         "rel. obj. diff = |f_sqp - f_ipopt| / max(|f_sqp|, |f_ipopt|).\n";
  return out.str();
}

int Bench(const BenchArguments& arguments) {
  std::vector<SolverBackend> backends;
  if (!ResolveBackends(arguments.backends, &backends)) return kExitUsage;
  const Study study = LoadStudy(arguments.config, arguments.overrides);
  PrintWarnings(study);
  const std::string folder = arguments.output_dir.empty()
                                 ? study.output_dir + "-bench"
                                 : arguments.output_dir;
  // bench writes only at its end: a folder it cannot write into fails now,
  // before the solves, and is not left behind should bench not get there.
  CheckFolderIsWritable(folder);
  const std::vector<std::unique_ptr<FolderLock>> throughput_locks =
      arguments.throughput ? ClaimThroughputFolders(study, folder)
                           : std::vector<std::unique_ptr<FolderLock>>();
  const std::string threads_note = UseOneOpenMpThread();

  std::vector<BenchRow> rows;
  for (const StudyCase& study_case : study.cases) {
    for (SolverBackend backend : backends) {
      rows.push_back(
          BenchCase(study_case, backend, arguments.repeats, arguments.quiet));
    }
  }
  CompareBackends(&rows);

  ThroughputResult throughput;
  if (arguments.throughput) throughput = MeasureThroughput(study, folder);
  const ThroughputResult* measured =
      arguments.throughput ? &throughput : nullptr;
  WriteInto(folder, [&] {
    // An earlier bench's tables go first: none may stay beside this one's
    // (throughput.csv when this bench measures none), nor survive an
    // interrupt between two of its files.
    RemoveFiles(folder, {"bench.md", "bench.csv", "throughput.csv"});
    if (measured != nullptr) {
      WriteFileAtomically(folder + "/throughput.csv",
                          ThroughputCsv(throughput));
    }
    WriteFileAtomically(folder + "/bench.csv", BenchCsv(rows));
    WriteFileAtomically(folder + "/bench.md",
                        BenchMarkdown(Preamble(arguments, study, threads_note),
                                      rows, measured));
  });

  bool all_converged =
      throughput.failed_one_thread == 0 && throughput.failed_two_threads == 0;
  for (const BenchRow& row : rows) all_converged &= row.converged;
  if (!arguments.quiet) {
    std::cout << BenchMarkdownTable(rows);
    for (const std::string& summary :
         {SameOptimumSummary(rows), GridScalingSummary(rows)}) {
      if (!summary.empty()) std::cout << "\n" << summary;
    }
    if (measured != nullptr) std::cout << "\n" << ThroughputMarkdown(*measured);
    std::cerr << "walkopt bench: "
              << Counted(static_cast<long>(rows.size()), "solve") << " x "
              << Counted(arguments.repeats, "repeat") << "; results in "
              << folder << "\n";
  }
  return all_converged ? kExitSuccess : kExitNotConverged;
}

}  // namespace

int BenchCommand(const BenchArguments& arguments) {
  return ExitCodeOf([&] { return Bench(arguments); });
}

}  // namespace cli
}  // namespace walkopt
