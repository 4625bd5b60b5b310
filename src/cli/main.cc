// walkopt: optimal walking steps with contact prediction, from YAML studies.
// See docs/cli.md, or `walkopt --help` and `walkopt <command> --help`.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <string>

#include "cli/cli.h"
#include "walkopt/version.h"

namespace {

// CLI11's message in walkopt's one-line form, naming the commands when the
// first word is none of them.
std::string UsageError(CLI::App& app, const CLI::ParseError& error, int argc,
                       char** argv) {
  std::string commands;
  bool known = false;
  for (const CLI::App* command :
       app.get_subcommands([](CLI::App*) { return true; })) {
    commands += (commands.empty() ? "" : ", ") + command->get_name();
    known = known || (argc > 1 && command->get_name() == argv[1]);
  }
  std::string message = error.what();
  if (argc < 2) {
    message = "no command given; allowed: " + commands;
  } else if (!known && argv[1][0] != '-') {
    message =
        "unknown command '" + std::string(argv[1]) + "'; allowed: " + commands;
  }
  const std::string help =
      known ? "walkopt " + std::string(argv[1]) : "walkopt";
  return message + " (see `" + help + " --help`)";
}

using walkopt::cli::ExitCodeHelp;

// What the interrupted command leaves: chosen with the command, before
// any work starts. Lock-free, so the handler may read it.
std::atomic<const char*> g_interrupt_message{
    "walkopt: interrupted; every file written is complete\n"};
static_assert(std::atomic<const char*>::is_always_lock_free);

// Says what an interrupt leaves, then dies of the signal as without the
// handler (exit 128 + signal in the shell). Every result file is written
// through a rename, so what is on disk is complete; temporaries go at the
// next run. Only a lock-free load, strlen(), write(2), signal() and
// raise() here: async-signal-safe.
extern "C" void OnInterrupt(int signal_number) {
  const char* message = g_interrupt_message.load(std::memory_order_relaxed);
  const ssize_t ignored = ::write(2, message, std::strlen(message));
  (void)ignored;
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

// `code`, unless what went to stdout (through iostreams or stdio) did not
// all get there: a full disk, a closed file or pipe behind it.
int OutputWritten(int code) {
  const bool written = static_cast<bool>(std::cout.flush()) &&
                       std::fflush(stdout) == 0 && !std::ferror(stdout);
  if (written) return code;
  walkopt::cli::PrintError("cannot write to the standard output");
  return walkopt::cli::kExitIo;
}

void AddOverrides(CLI::App* command, std::vector<std::string>* overrides) {
  command
      ->add_option("--set", *overrides,
                   "Override a config key for every case, e.g. "
                   "--set task.num_nodes=40 (repeatable)")
      ->type_name("KEY=VALUE")
      // One value per --set (so that `--set k=v CONFIG` leaves CONFIG
      // alone), which the help then shows without "...".
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
}

// CLI11's own number checks print their range's end as a 309-digit
// double; these say what is allowed in words.
template <typename T>
CLI::Validator AtLeast(T floor, bool strict, const std::string& allowed) {
  return CLI::Validator(
      [floor, strict, allowed](std::string& value) -> std::string {
        T number{};
        const bool ok = CLI::detail::lexical_cast(value, number) &&
                        std::isfinite(static_cast<double>(number)) &&
                        (strict ? number > floor : number >= floor);
        return ok ? std::string()
                  : "found '" + value + "'; allowed: " + allowed;
      },
      // No description: the help would append it to the option's type.
      "");
}

// int options: a value past INT_MAX fails the cast, so the range is stated.
const CLI::Validator kPositiveInteger =
    AtLeast(1, false, "an integer in [1, 2147483647]");
const CLI::Validator kCount =
    AtLeast(0, false, "an integer in [0, 2147483647]");
const CLI::Validator kPositiveNumber =
    AtLeast(0.0, true, "a finite number > 0");
const CLI::Validator kSeed =
    AtLeast(0u, false, "an integer in [0, 4294967295]");

// --out '' would fall back to the default folder unnoticed, --case '' to
// every case.
CLI::Validator NonEmpty(const std::string& allowed) {
  return CLI::Validator(
      [allowed](std::string& value) -> std::string {
        return value.empty() ? "found ''; allowed: " + allowed : "";
      },
      "");
}
const CLI::Validator kFolder = NonEmpty("a folder path");

}  // namespace

int main(int argc, char** argv) {
  namespace cli = walkopt::cli;
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  // A reader that goes away (`walkopt run -v | head`) must not stop a run
  // half way: its writes fail instead, and the exit code says so.
  std::signal(SIGPIPE, SIG_IGN);
  CLI::App app{
      "walkopt " WALKOPT_VERSION_STRING
      ": optimal motion planning of one walking step with the contact time "
      "predicted.\nStudies are YAML files (docs/config.md); results are "
      "folders of CSV and JSON files (docs/results.md).",
      "walkopt"};
  app.set_version_flag("--version", "walkopt " WALKOPT_VERSION_STRING);
  app.footer(ExitCodeHelp());
  app.require_subcommand(1);

  cli::RunArguments run;
  CLI::App* run_command = app.add_subcommand(
      "run", "Run every case of a study (or of one shard of it)");
  run_command->add_option("config", run.config, "Study config (YAML)")
      ->required()
      ->type_name("CONFIG");
  run_command
      ->add_option("--out,-o", run.output_dir,
                   "Results folder (default: the config's output.dir, "
                   "else results/<study name>)")
      ->check(kFolder)
      ->type_name("DIR");
  run_command
      ->add_option("--threads,-j", run.threads,
                   "Cases solved in parallel, one per thread (default: "
                   "every core)")
      ->check(kPositiveInteger)
      ->type_name("N");
  run_command
      ->add_option("--shard", run.shard,
                   "Run only the K-th of N disjoint parts (1 <= K <= N); "
                   "default: from SLURM_ARRAY_TASK_ID and "
                   "SLURM_ARRAY_TASK_COUNT when set")
      ->type_name("K/N");
  run_command->add_flag("--resume", run.resume,
                        "Keep finished cases of a previous run in the "
                        "folder; solve only the others");
  AddOverrides(run_command, &run.overrides);
  CLI::Option* verbose = run_command->add_flag(
      "--verbose,-v", run.verbose,
      "Print every case's per-iteration solver log on stdout");
  run_command
      ->add_flag("--quiet,-q", run.quiet,
                 "Print only warnings and errors (no progress, no summary)")
      ->excludes(verbose);
  run_command->footer(ExitCodeHelp());

  std::string validate_config;
  std::vector<std::string> validate_overrides;
  bool print_config = false;
  CLI::App* validate_command = app.add_subcommand(
      "validate",
      "Check a config and print the resolved cases, without solving");
  validate_command->add_option("config", validate_config, "Study config (YAML)")
      ->required()
      ->type_name("CONFIG");
  AddOverrides(validate_command, &validate_overrides);
  validate_command->add_flag("--print-config", print_config,
                             "Also print every case's resolved config");
  validate_command->footer(
      "Exit codes:\n  0  the config is valid\n  2  bad usage or bad config\n"
      "  3  the output could not be written\n");

  std::string keys_prefix;
  CLI::App* keys_command = app.add_subcommand(
      "keys",
      "List the config keys with their defaults, meanings and allowed "
      "values (every key, a section's, or one key)");
  keys_command
      ->add_option("prefix", keys_prefix,
                   "A section (task, contact, continuation, solver, output, "
                   "model) or a key such as solver.tolerance")
      ->type_name("SECTION|KEY");
  keys_command->footer(
      "Exit codes:\n  0  listed\n"
      "  2  bad usage, or no such section or key\n"
      "  3  the output could not be written\n");

  std::vector<std::string> merge_inputs;
  std::string merge_output;
  bool merge_quiet = false;
  CLI::App* merge_command = app.add_subcommand(
      "merge",
      "Merge the results folders of a sharded run into one, as if "
      "the study had run at once");
  merge_command
      ->add_option("dirs", merge_inputs, "Results folders of the shards")
      ->required()
      ->type_name("DIR...");
  merge_command->add_option("--out,-o", merge_output, "Merged results folder")
      ->required()
      ->check(kFolder)
      ->type_name("DIR");
  merge_command->add_flag("--quiet,-q", merge_quiet,
                          "Print only warnings and errors");
  merge_command->footer(ExitCodeHelp());

  std::string report_folder;
  CLI::App* report_command = app.add_subcommand(
      "report",
      "Regenerate DIR/report.html (and every figure's SVG) from a results "
      "folder, without solving again");
  report_command->add_option("dir", report_folder, "Results folder")
      ->required()
      ->type_name("DIR");
  report_command->footer(
      "Exit codes:\n  0  report written\n"
      "  2  bad usage, or not a results folder (no study.json)\n"
      "  3  a file could not be read or written\n");

  cli::GradientArguments gradients;
  CLI::App* gradients_command = app.add_subcommand(
      "check-gradients",
      "Compare the problem's derivatives with central finite differences at "
      "the initial guess and at random points; print the worst relative "
      "error per constraint family");
  gradients_command
      ->add_option("config", gradients.config, "Study config (YAML)")
      ->required()
      ->type_name("CONFIG");
  AddOverrides(gradients_command, &gradients.overrides);
  gradients_command
      ->add_option("--case", gradients.case_id,
                   "Check only this case (default: every case)")
      ->check(NonEmpty("a case id of the study"))
      ->type_name("ID");
  gradients_command
      ->add_option("--points", gradients.random_points,
                   "Random points besides the initial guess")
      ->check(kCount)
      ->capture_default_str();
  gradients_command->add_option("--seed", gradients.seed, "Random seed")
      ->check(kSeed)
      ->capture_default_str();
  gradients_command
      ->add_option("--tolerance", gradients.tolerance,
                   "Largest relative error that passes")
      ->check(kPositiveNumber)
      ->capture_default_str();
  gradients_command->footer(
      "Exit codes:\n  0  every family within the tolerance\n"
      "  1  some family above it, or a problem could not be checked\n"
      "  2  bad usage or bad config\n");

  cli::BenchArguments bench;
  CLI::App* bench_command = app.add_subcommand(
      "bench",
      "Solve every case with each backend on the identical NLP, several "
      "times on one thread; print and write the median times, counts, "
      "time split, peak memory and the backends' objectives side by side");
  bench_command->add_option("config", bench.config, "Study config (YAML)")
      ->required()
      ->type_name("CONFIG");
  bench_command
      ->add_option("--out,-o", bench.output_dir,
                   "Folder for bench.csv and bench.md (default: the "
                   "config's output.dir followed by -bench); checked at "
                   "the start, made when bench writes into it")
      ->check(kFolder)
      ->type_name("DIR");
  bench_command
      ->add_option("--repeats", bench.repeats,
                   "Solves of each case and backend; the median is reported")
      ->check(kPositiveInteger)
      ->capture_default_str()
      ->type_name("N");
  bench_command
      ->add_option("--backends", bench.backends,
                   "Comma-separated backends, each sqp or ipopt and at most "
                   "once; an empty item (sqp,,ipopt) is an error (default: "
                   "sqp, and ipopt when walkopt was built with it)")
      ->type_name("LIST")
      ->allow_extra_args(false);
  bench_command->add_flag(
      "--throughput", bench.throughput,
      "Also run the whole study with the study runner on 1 and on 2 "
      "threads and report cases per second and their ratio");
  AddOverrides(bench_command, &bench.overrides);
  bench_command->add_flag(
      "--quiet,-q", bench.quiet,
      "Print only warnings and errors (no progress, no table)");
  bench_command->footer(
      "Timings run on one thread (OpenMP limited to 1) except the 2-thread "
      "half of --throughput.\n" +
      std::string(ExitCodeHelp()));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return OutputWritten(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return OutputWritten(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return OutputWritten(app.exit(e));
  } catch (const CLI::ParseError& e) {
    cli::PrintError(UsageError(app, e, argc, argv));
    return cli::kExitUsage;
  }

  // What the commands do not catch themselves: memory that runs out (in
  // a report of a huge grid, say) or a bug. Every file is written through a
  // rename, so what is on disk is complete.
  const auto command = [&]() -> int {
    if (run_command->parsed()) {
      g_interrupt_message =
          "walkopt: interrupted; the cases already written are complete "
          "(`walkopt run --resume` solves the rest)\n";
      return cli::RunCommand(run);
    }
    if (validate_command->parsed()) {
      return cli::ValidateCommand(validate_config, validate_overrides,
                                  print_config);
    }
    if (report_command->parsed()) return cli::ReportCommand(report_folder);
    if (keys_command->parsed()) return cli::KeysCommand(keys_prefix);
    if (bench_command->parsed()) {
      g_interrupt_message =
          "walkopt: interrupted; bench writes its tables only after every "
          "solve, so this run's are not written\n";
      return cli::BenchCommand(bench);
    }
    if (merge_command->parsed()) {
      return cli::MergeCommand(merge_inputs, merge_output, merge_quiet);
    }
    return cli::CheckGradientsCommand(gradients);
  };
  try {
    return OutputWritten(command());
  } catch (const std::bad_alloc&) {
    cli::PrintError(
        "out of memory; every file written is complete (a smaller "
        "task.num_nodes or fewer cases at once, -j, need less)");
  } catch (const std::exception& e) {
    cli::PrintError(std::string("internal error: ") + e.what() +
                    "; every file written is complete");
  }
  return cli::kExitInternal;
}
