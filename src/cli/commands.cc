// The subcommands. Each catches the library's exceptions and maps them to
// the documented exit codes: ConfigError -> 2, IoError -> 3.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/cli.h"
#include "cli/progress.h"
#include "folder_lock.h"
#include "number_format.h"
#include "report_data.h"
#include "walkopt/config_error.h"
#include "walkopt/report.h"
#include "walkopt/results.h"
#include "walkopt/study.h"
#include "walkopt/study_runner.h"

namespace walkopt {
namespace cli {

const char* ExitCodeHelp() {
  return "Exit codes:\n"
         "  0  every case converged\n"
         "  1  some case did not converge (its results and reason are still "
         "written)\n"
         "  2  bad usage or bad config\n"
         "  3  an I/O failure (a results file could not be read or "
         "written)\n"
         "  4  out of memory, or an internal error (the files written are "
         "complete)\n"
         "  130, 143  interrupted (SIGINT, SIGTERM); the cases written are "
         "complete\n";
}

void PrintError(const std::string& message) {
  std::cerr << "walkopt: error: " << message << "\n";
}

void PrintWarnings(const Study& study) {
  for (const std::string& warning : study.warnings) {
    std::cerr << "walkopt: warning: " << warning << "\n";
  }
}

namespace {

std::string SweptText(const StudyCase& study_case) {
  std::string text;
  for (const SweptValue& value : study_case.swept) {
    text += (text.empty() ? "" : "  ") + value.key + "=" +
            FormatDouble(value.value);
  }
  return text;
}

bool ResolveShard(const std::string& text, Shard* shard) {
  std::string error;
  if (!text.empty()) {
    if (ParseShard(text, shard, &error)) return true;
    PrintError(error);
    return false;
  }
  if (ShardFromEnvironment(shard, &error)) return true;
  if (!error.empty()) {
    PrintError(error);
    return false;
  }
  *shard = Shard();
  return true;
}

// The study's report.html beside its results; a failure is an I/O error.
// The report's warnings are printed but for those `printed` already.
bool WriteReport(const std::string& folder, bool quiet,
                 const std::vector<std::string>& printed = {}) {
  ReportOutcome outcome;
  std::string error;
  if (!WriteStudyReport(folder, ReportOptions(), &outcome, &error)) {
    PrintError(error);
    return false;
  }
  for (const std::string& warning : outcome.warnings) {
    if (std::find(printed.begin(), printed.end(), warning) != printed.end()) {
      continue;
    }
    std::cerr << "walkopt: warning: " << warning << "\n";
  }
  if (!quiet) std::cerr << "walkopt: report in " << outcome.report_path << "\n";
  return true;
}

void PrintFinalLine(const RunReport& report, const std::string& folder) {
  std::cerr << "walkopt: "
            << Counted(static_cast<long>(report.rows.size()), "case") << ": "
            << report.rows.size() - report.num_failed << " converged, "
            << report.num_failed << " not converged";
  if (report.num_resumed > 0) {
    std::cerr << " (" << report.num_resumed << " from a previous run)";
  }
  std::cerr << "; results in " << folder << "\n";
}

// Runs `write` with `folder` locked from the start of the command to the
// end of its report, so that no other walkopt process writes between the
// results and their report; a folder the lock created is removed again,
// while empty, when the command is refused.
int WithFolderLocked(const std::string& folder,
                     const std::function<int()>& write) {
  FolderLock lock(folder);
  try {
    return write();
  } catch (...) {
    lock.RemoveCreatedFolders();
    throw;
  }
}

}  // namespace

int ExitCodeOf(const std::function<int()>& command) {
  try {
    return command();
  } catch (const ConfigError& error) {
    PrintError(error.what());
    return kExitUsage;
  } catch (const IoError& error) {
    PrintError(error.what());
    return kExitIo;
  }
}

int RunCommand(const RunArguments& arguments) {
  return ExitCodeOf([&]() -> int {
    const Study study = LoadStudy(arguments.config, arguments.overrides);
    PrintWarnings(study);
    RunOptions options;
    if (!ResolveShard(arguments.shard, &options.shard)) return kExitUsage;
    options.output_dir =
        arguments.output_dir.empty() ? study.output_dir : arguments.output_dir;
    options.threads = arguments.threads;
    options.resume = arguments.resume;
    options.verbose = arguments.verbose;
    options.quiet = arguments.quiet;
    return WithFolderLocked(options.output_dir, [&]() -> int {
      ProgressDisplay progress(::isatty(STDERR_FILENO) != 0);
      RunReport report =
          RunStudy(study, options, arguments.quiet ? nullptr : &progress);
      progress.Finish();
      if (!arguments.quiet) {
        std::cout << SummaryMarkdown(study.name, report.rows);
        PrintFinalLine(report, options.output_dir);
      }
      if (!WriteReport(options.output_dir, arguments.quiet, study.warnings)) {
        return kExitIo;
      }
      return report.num_failed == 0 ? kExitSuccess : kExitNotConverged;
    });
  });
}

int ValidateCommand(const std::string& config,
                    const std::vector<std::string>& overrides,
                    bool print_config) {
  try {
    const Study study = LoadStudy(config, overrides);
    PrintWarnings(study);
    std::cout << config << ": valid study '" << study.name << "', "
              << Counted(static_cast<long>(study.cases.size()), "case")
              << ", results in " << study.output_dir
              << (study.warm_start ? ", warm starts on" : "") << "\n";
    for (const StudyCase& c : study.cases) {
      std::cout << "  " << c.id;
      const std::string swept = SweptText(c);
      if (!swept.empty()) std::cout << "  " << swept;
      if (c.warm_start_source >= 0) {
        std::cout << "  (warm start from "
                  << study.cases[c.warm_start_source].id << ")";
      }
      std::cout << "\n";
    }
    if (print_config) {
      for (const StudyCase& c : study.cases) {
        std::cout << "---\n" << CaseConfigYaml(study, c);
      }
    }
    return kExitSuccess;
  } catch (const ConfigError& error) {
    PrintError(error.what());
    return kExitUsage;
  }
}

int MergeCommand(const std::vector<std::string>& inputs,
                 const std::string& output_dir, bool quiet) {
  return ExitCodeOf([&]() -> int {
    return WithFolderLocked(output_dir, [&]() -> int {
      const std::vector<SummaryRow> rows = MergeRuns(inputs, output_dir);
      int failed = 0;
      for (const SummaryRow& row : rows) failed += !row.success;
      if (!quiet) {
        std::cerr << "walkopt: merged " << inputs.size() << " folders: "
                  << Counted(static_cast<long>(rows.size()), "case") << ", "
                  << failed << " not converged; results in " << output_dir
                  << "\n";
      }
      if (!WriteReport(output_dir, quiet)) return kExitIo;
      return failed == 0 ? kExitSuccess : kExitNotConverged;
    });
  });
}

// A folder without study.json is no results folder: bad input (2, as for
// merge). A study.json that cannot be read, or a report that cannot be
// written, is an I/O failure (3).
int ReportCommand(const std::string& folder) {
  return ExitCodeOf([&]() -> int {
    const FolderLock lock(folder, /*create=*/false);
    StudyReportData study;
    std::string error;
    if (!ReadStudyReportData(folder, &study, &error)) {
      PrintError(error);
      // A study.json that is there, or whose presence cannot be told (a
      // folder on its path that cannot be searched), does not read.
      std::error_code code;
      const bool results = std::filesystem::exists(
          std::filesystem::path(folder) / "study.json", code);
      return results || code ? kExitIo : kExitUsage;
    }
    return WriteReport(folder, /*quiet=*/false) ? kExitSuccess : kExitIo;
  });
}

}  // namespace cli
}  // namespace walkopt
