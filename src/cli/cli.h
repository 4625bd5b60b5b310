// The `walkopt` command line: one function per subcommand, each returning
// the process exit code (docs/cli.md).
#ifndef WALKOPT_SRC_CLI_CLI_H_
#define WALKOPT_SRC_CLI_CLI_H_

#include <functional>
#include <string>
#include <vector>

#include "walkopt/study.h"

namespace walkopt {
namespace cli {

enum ExitCode {
  kExitSuccess = 0,       // every case converged
  kExitNotConverged = 1,  // some case did not converge; results written
  kExitUsage = 2,         // bad usage or bad config
  kExitIo = 3,            // an I/O failure
  kExitInternal = 4,      // out of memory, or an internal error
};

// The "Exit codes" paragraph of every --help.
const char* ExitCodeHelp();

struct RunArguments {
  std::string config;
  std::string output_dir;  // empty: the study's output.dir
  int threads = 0;         // 0: every core
  std::string shard;       // "K/N"; empty: Slurm variables or 1/1
  bool resume = false;
  std::vector<std::string> overrides;
  bool verbose = false;
  bool quiet = false;
};
int RunCommand(const RunArguments& arguments);

int ValidateCommand(const std::string& config,
                    const std::vector<std::string>& overrides,
                    bool print_config);

// `walkopt report DIR`: regenerates DIR/report.html from the written files.
int ReportCommand(const std::string& folder);
int MergeCommand(const std::vector<std::string>& inputs,
                 const std::string& output_dir, bool quiet);

// `walkopt keys [PREFIX]`: every config key, or a section's or one key,
// with its default, meaning and allowed values.
int KeysCommand(const std::string& prefix);

struct GradientArguments {
  std::string config;
  std::vector<std::string> overrides;
  std::string case_id;  // empty: every case
  int random_points = 3;
  unsigned int seed = 1;
  double tolerance = 1e-5;
};
int CheckGradientsCommand(const GradientArguments& arguments);

struct BenchArguments {
  std::string config;
  std::vector<std::string> overrides;
  std::string output_dir;  // empty: <output.dir>-bench
  int repeats = 5;         // >= 1
  // The --backends values as given ("sqp,ipopt"); empty: sqp, and ipopt
  // when built.
  std::vector<std::string> backends;
  bool throughput = false;
  bool quiet = false;
};
// `walkopt bench CONFIG`: every case with every backend, `repeats` times.
int BenchCommand(const BenchArguments& arguments);

// "walkopt: error: ..." on stderr.
void PrintError(const std::string& message);
// "walkopt: warning: ..." on stderr, one line per Study::warnings entry.
void PrintWarnings(const Study& study);

// Runs a command and maps what it throws to the documented exit codes: a
// ConfigError to kExitUsage, an IoError to kExitIo (each printed).
int ExitCodeOf(const std::function<int()>& command);

}  // namespace cli
}  // namespace walkopt

#endif  // WALKOPT_SRC_CLI_CLI_H_
