// The `walkopt` executable, driven as a user would: exit codes, messages,
// and the run/shard/merge/resume guarantees of docs/cli.md on real solves of
// tests/data/cli_study.yaml (Table 1 on a coarse grid).
//
// The binary is $WALKOPT_CLI, or the WALKOPT_CLI_PATH the build defines
// ($<TARGET_FILE:walkopt_cli>).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <spawn.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "walkopt/version.h"

extern char** environ;

namespace walkopt {
namespace {

namespace fs = std::filesystem;

std::string SourceDir() {
  const char* dir = std::getenv("WALKOPT_SOURCE_DIR");
  return dir != nullptr ? dir : "..";
}

std::string CliPath() {
  if (const char* path = std::getenv("WALKOPT_CLI")) return path;
#ifdef WALKOPT_CLI_PATH
  return WALKOPT_CLI_PATH;
#else
  return "";
#endif
}

std::string Table1() { return SourceDir() + "/configs/table1.yaml"; }
// What the run tests solve: Table 1's cases, small enough to run in seconds.
std::string SmallStudy() { return SourceDir() + "/tests/data/cli_study.yaml"; }

// Per process: CTest runs the tests of this program in parallel processes,
// each of which makes its own reference run.
std::string Scratch(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/cli_test_" +
                          std::to_string(::getpid()) + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(fs::path(dir).parent_path());
  return dir;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int Count(const std::string& text, const std::string& part) {
  int count = 0;
  for (size_t at = text.find(part); at != std::string::npos;
       at = text.find(part, at + part.size())) {
    ++count;
  }
  return count;
}

void WriteFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

// The environment without Slurm variables (a CI machine may be a Slurm
// node), plus `extra`.
std::vector<std::string> Environment(
    const std::map<std::string, std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::string(*e).rfind("SLURM_", 0) != 0) env.push_back(*e);
  }
  for (const auto& item : extra) env.push_back(item.first + "=" + item.second);
  return env;
}

// The strings as a null-terminated array for exec (they must outlive it).
std::vector<char*> Pointers(std::vector<std::string>* strings) {
  std::vector<char*> pointers;
  for (std::string& s : *strings) pointers.push_back(&s[0]);
  pointers.push_back(nullptr);
  return pointers;
}

pid_t Spawn(const std::vector<std::string>& args,
            const std::map<std::string, std::string>& extra_env,
            const std::string& out_path, const std::string& err_path) {
  std::vector<std::string> argv_strings = {CliPath()};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv = Pointers(&argv_strings);
  std::vector<std::string> env_strings = Environment(extra_env);
  std::vector<char*> envp = Pointers(&env_strings);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int status =
      posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  return status == 0 ? pid : -1;
}

int Wait(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

Outcome Walkopt(const std::vector<std::string>& args,
                const std::map<std::string, std::string>& extra_env = {}) {
  static int counter = 0;
  const std::string base = ::testing::TempDir() + "/cli_test_output_" +
                           std::to_string(::getpid()) + "_" +
                           std::to_string(counter++);
  Outcome outcome;
  const pid_t pid = Spawn(args, extra_env, base + ".out", base + ".err");
  if (pid < 0) return outcome;
  outcome.exit_code = Wait(pid);
  outcome.out = ReadFile(base + ".out");
  outcome.err = ReadFile(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return outcome;
}

// ---------------------------------------------------------------------------
// Without solving.

TEST(CliTest, BinaryIsThere) {
  ASSERT_FALSE(CliPath().empty())
      << "set WALKOPT_CLI or define WALKOPT_CLI_PATH to the walkopt binary";
  EXPECT_TRUE(fs::exists(CliPath())) << CliPath();
}

TEST(CliTest, VersionAndHelp) {
  const Outcome version = Walkopt({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out, "walkopt " WALKOPT_VERSION_STRING "\n");
  const Outcome help = Walkopt({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* text :
       {"run", "validate", "keys", "merge",
        "Exit codes:", "0  every case converged",
        "1  some case did not converge", "2  bad usage or bad config",
        "3  an I/O failure", "4  out of memory"}) {
    EXPECT_NE(help.out.find(text), std::string::npos) << text;
  }
  const Outcome run_help = Walkopt({"run", "--help"});
  EXPECT_EQ(run_help.exit_code, 0);
  for (const char* text : {"--out", "--threads", "--shard", "--resume", "--set",
                           "--verbose", "--quiet", "SLURM_ARRAY_TASK_ID",
                           "Exit codes:", "-o,--out DIR ", "-j,--threads N "}) {
    EXPECT_NE(run_help.out.find(text), std::string::npos) << text;
  }
  // The options' types stand alone, without their checks' descriptions.
  EXPECT_EQ(run_help.out.find("DIR:"), std::string::npos) << run_help.out;
  EXPECT_EQ(run_help.out.find("N:"), std::string::npos) << run_help.out;
  // One KEY=VALUE per --set, as the parser takes it.
  EXPECT_EQ(run_help.out.find("KEY=VALUE ..."), std::string::npos)
      << run_help.out;
  // As docs/cli.md says: a folder without study.json is bad input.
  const Outcome report_help = Walkopt({"report", "--help"});
  EXPECT_NE(report_help.out.find("2  bad usage, or not a results folder"),
            std::string::npos)
      << report_help.out;
}

TEST(CliTest, BadNumbersSayWhatIsAllowed) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"run", Table1(), "--threads", "0"},
       "--threads: found '0'; allowed: an integer in [1, 2147483647]"},
      {{"run", Table1(), "-j", "1.5"},
       "--threads: found '1.5'; allowed: an integer in [1, 2147483647]"},
      {{"run", Table1(), "--threads", "2147483648"},
       "--threads: found '2147483648'; allowed: an integer in [1, "
       "2147483647]"},
      {{"bench", Table1(), "--repeats", "0"},
       "--repeats: found '0'; allowed: an integer in [1, 2147483647]"},
      {{"check-gradients", Table1(), "--tolerance", "-1"},
       "--tolerance: found '-1'; allowed: a finite number > 0"},
      {{"check-gradients", Table1(), "--tolerance", "inf"},
       "--tolerance: found 'inf'; allowed: a finite number > 0"},
      {{"check-gradients", Table1(), "--case", ""},
       "--case: found ''; allowed: a case id of the study"},
      {{"check-gradients", Table1(), "--points", "-2"},
       "--points: found '-2'; allowed: an integer in [0, 2147483647]"},
      {{"check-gradients", Table1(), "--seed", "-1"},
       "--seed: found '-1'; allowed: an integer in [0, 4294967295]"},
      {{"run", Table1(), "--out", ""},
       "--out: found ''; allowed: a folder path"},
      {{"merge", "a", "--out", ""}, "--out: found ''; allowed: a folder path"},
  };
  for (const auto& [args, message] : cases) {
    const Outcome outcome = Walkopt(args);
    EXPECT_EQ(outcome.exit_code, 2) << message;
    EXPECT_EQ(outcome.err, "walkopt: error: " + message + " (see `walkopt " +
                               args[0] + " --help`)\n");
  }
}

TEST(CliTest, BadUsageExitsWithTwo) {
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"frobnicate"},
      {"run"},
      {"run", Table1(), "--threads", "many"},
      {"run", Table1(), "--verbose", "--quiet"},
      {"run", Table1(), "--bogus"},
      {"merge", "a"},
      {"validate"},
  };
  for (const auto& args : cases) {
    const Outcome outcome = Walkopt(args);
    std::string joined;
    for (const std::string& a : args) joined += a + " ";
    EXPECT_EQ(outcome.exit_code, 2) << joined << "\n" << outcome.err;
    // One line in walkopt's error form.
    EXPECT_EQ(outcome.err.rfind("walkopt: error: ", 0), 0u) << outcome.err;
    EXPECT_EQ(outcome.err.find('\n'), outcome.err.size() - 1) << outcome.err;
  }
  EXPECT_EQ(Walkopt({"frobnicate"}).err,
            "walkopt: error: unknown command 'frobnicate'; allowed: run, "
            "validate, keys, merge, report, check-gradients, bench (see "
            "`walkopt --help`)\n");
  const std::string out = Scratch("bad_shard");
  const Outcome shard =
      Walkopt({"run", Table1(), "--shard", "4/3", "--out", out});
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_EQ(shard.err, "walkopt: error: --shard '4/3': need 1 <= K <= N\n");
  EXPECT_FALSE(fs::exists(out));
  const Outcome slurm =
      Walkopt({"run", Table1(), "--out", out},
              {{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_COUNT", "3"}});
  EXPECT_EQ(slurm.exit_code, 2);
  EXPECT_NE(slurm.err.find("inconsistent Slurm array variables"),
            std::string::npos)
      << slurm.err;
  EXPECT_FALSE(fs::exists(out));
}

struct BadConfig {
  const char* file;
  const char* yaml;
  const char* message;  // after "walkopt: error: <dir>/"
};

TEST(CliTest, BadConfigsExitWithTwoAndOneExactMessage) {
  const BadConfig bad[] = {
      {"negative.yaml", "task:\n  period: -0.4\n",
       "negative.yaml:2:11: task.period: value out of range: found -0.4; "
       "allowed: a number >= 0.001 (s)"},
      {"typo.yaml", "contact:\n  mu_statik: 0.8\n",
       "typo.yaml:2:3: contact.mu_statik: unknown key: found 'mu_statik'; "
       "allowed: mu_static, mu_dynamic, contact_sharpness, "
       "sliding_sharpness, contact_threshold, complementarity_penalty, "
       "max_complementarity_penalty (did you mean 'mu_static'?)"},
      {"duplicate.yaml", "task:\n  num_nodes: 19\n  num_nodes: 21\n",
       "duplicate.yaml:3:3: task.num_nodes: duplicate key: found 'num_nodes' "
       "again (first at line 2, column 3); allowed: each key once per map"},
      {"type.yaml", "task:\n  num_control_points: many\n",
       "type.yaml:2:23: task.num_control_points: wrong type: found 'many'; "
       "allowed: an integer in [4, 10000]"},
      {"nan.yaml", "task:\n  sl_guess: .NaN\n",
       "nan.yaml:2:13: task.sl_guess: not a finite number: found '.NaN'; "
       "allowed: a number > 0 (m)"},
      {"syntax.yaml", "task: {period: 0.4\n",
       "syntax.yaml:2:1: YAML syntax error: end of map flow not found; "
       "allowed: well-formed YAML (https://yaml.org/spec/1.2/)"},
      {"empty.yaml", "",
       "empty.yaml: empty file: found no YAML content; allowed: a study "
       "config (docs/config.md)"},
  };
  const std::string dir = Scratch("bad_configs");
  fs::create_directories(dir);
  for (const BadConfig& config : bad) {
    const std::string path = dir + "/" + config.file;
    WriteFile(path, config.yaml);
    const std::string expected =
        "walkopt: error: " + dir + "/" + config.message + "\n";
    const Outcome validate = Walkopt({"validate", path});
    EXPECT_EQ(validate.exit_code, 2) << config.file;
    EXPECT_EQ(validate.err, expected);
    EXPECT_EQ(validate.out, "");
    const std::string out = dir + "/results_" + config.file;
    const Outcome run = Walkopt({"run", path, "--out", out});
    EXPECT_EQ(run.exit_code, 2) << config.file;
    EXPECT_EQ(run.err, expected);
    EXPECT_FALSE(fs::exists(out)) << "a bad config must not start a run";
  }
  const Outcome missing = Walkopt({"validate", dir + "/missing.yaml"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "walkopt: error: " + dir +
                             "/missing.yaml: cannot read file: found No such "
                             "file or directory; allowed: a readable YAML "
                             "file\n");
  const Outcome set =
      Walkopt({"validate", Table1(), "--set", "task.sl_guess=1"});
  EXPECT_EQ(set.exit_code, 2);
  EXPECT_EQ(set.err,
            "walkopt: error: --set task.sl_guess=1: task.sl_guess: cannot "
            "override a key that varies between cases: found 'task.sl_guess' "
            "set by cases[2]; allowed: a key that the cases list and the sweep "
            "leave alone (edit the config instead)\n");
}

TEST(CliTest, ValidateEveryShippedConfig) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(SourceDir() + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const Outcome outcome = Walkopt({"validate", entry.path().string()});
    EXPECT_EQ(outcome.exit_code, 0) << entry.path() << "\n" << outcome.err;
  }
  EXPECT_GE(count, 5);
  const Outcome table1 = Walkopt({"validate", Table1()});
  EXPECT_EQ(table1.out,
            Table1() +
                ": valid study 'table1', 3 cases, results in results/table1\n"
                "  A  task.period=0.4  task.sl_guess=0.3\n"
                "  B  task.period=0.5  task.sl_guess=0.4\n"
                "  C  task.period=0.6  task.sl_guess=0.5\n");
}

// `key = default` lines of `walkopt keys`, and `  key: value` lines of a
// resolved config's scalar sections, both as "section.key".
std::map<std::string, std::string> ListedDefaults(const std::string& keys) {
  std::map<std::string, std::string> defaults;
  std::istringstream in(keys);
  for (std::string line; std::getline(in, line);) {
    const size_t equals = line.find(" = ");
    if (line.empty() || line[0] == ' ' || equals == std::string::npos) {
      continue;
    }
    defaults[line.substr(0, equals)] = line.substr(equals + 3);
  }
  return defaults;
}
std::map<std::string, std::string> ResolvedValues(const std::string& config) {
  std::map<std::string, std::string> values;
  std::istringstream in(config);
  std::string section;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != ' ' && line.back() == ':') {
      section = line.substr(0, line.size() - 1);
    } else if (line.rfind("  ", 0) == 0 && line[2] != ' ' &&
               section != "model" && section != "cases") {
      const size_t colon = line.find(": ");
      if (colon != std::string::npos) {
        values[section + "." + line.substr(2, colon - 2)] =
            line.substr(colon + 2);
      }
    }
  }
  return values;
}

// The listing's defaults are what a config that sets nothing resolves to,
// key for key, as the config writer spells them.
TEST(CliTest, KeysListsWhatAnEmptyConfigResolvesTo) {
  const std::string dir = Scratch("keys");
  fs::create_directories(dir);
  WriteFile(dir + "/empty.yaml", "name: empty\n");
  const Outcome keys = Walkopt({"keys"});
  ASSERT_EQ(keys.exit_code, 0) << keys.err;
  const Outcome resolved =
      Walkopt({"validate", dir + "/empty.yaml", "--print-config"});
  ASSERT_EQ(resolved.exit_code, 0) << resolved.err;
  std::map<std::string, std::string> expected = ResolvedValues(resolved.out);
  EXPECT_GE(expected.size(), 30u);
  EXPECT_EQ(ListedDefaults(keys.out), expected);
  EXPECT_NE(keys.out.find("solver.tolerance = 1e-08\n    scaled KKT "
                          "tolerance\n    allowed: a number > 0\n"),
            std::string::npos)
      << keys.out;
}

TEST(CliTest, KeysOfASectionOrOneKey) {
  const Outcome solver = Walkopt({"keys", "solver"});
  EXPECT_EQ(solver.exit_code, 0) << solver.err;
  const std::map<std::string, std::string> listed = ListedDefaults(solver.out);
  EXPECT_GE(listed.size(), 10u);
  for (const auto& entry : listed) {
    EXPECT_EQ(entry.first.rfind("solver.", 0), 0u) << entry.first;
  }
  const Outcome one = Walkopt({"keys", "task.period"});
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out,
            "task.period = 0.5\n    step period T\n"
            "    allowed: a number >= 0.001 (s)\n");
  const Outcome model = Walkopt({"keys", "model"});
  EXPECT_EQ(model.exit_code, 0) << model.err;
  EXPECT_NE(model.out.find("model.links.<link>.<field>"), std::string::npos);
  const Outcome typo = Walkopt({"keys", "solver.tolernce"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_TRUE(typo.out.empty()) << typo.out;
  EXPECT_EQ(typo.err,
            "walkopt: error: unknown key or section 'solver.tolernce'; "
            "allowed: a section (task, contact, continuation, solver, "
            "output, model) or a key of docs/config.md (did you mean "
            "'solver.tolerance'?)\n");
  // The study's own keys are listed with what they are.
  const Outcome name = Walkopt({"keys", "name"});
  EXPECT_EQ(name.exit_code, 0) << name.err;
  EXPECT_EQ(
      name.out.rfind("Study keys (docs/config.md):\n  name: study name", 0), 0u)
      << name.out;
  EXPECT_NE(
      Walkopt({"keys", "output"}).out.find("  output.dir: results folder"),
      std::string::npos);
  EXPECT_NE(Walkopt({"keys", "sweep.zip"}).out.find("  sweep: sweep.grid"),
            std::string::npos);
  // Rules against other keys, the model's numeric keys, and suggestions
  // for a key without its section or in capitals.
  EXPECT_NE(Walkopt({"keys", "task.num_control_points"})
                .out.find("allowed: an integer in [4, 10000], and <= "
                          "task.num_nodes\n"),
            std::string::npos);
  EXPECT_EQ(Walkopt({"keys", "model.gravity"}).out,
            "model.gravity = 9.81\n    gravity, acting along -y\n    "
            "allowed: a number in [0.01, 1000] (m/s^2)\n");
  EXPECT_NE(Walkopt({"keys", "model.links.left_shank.mass"})
                .out.find("allowed: a number in [0, 1000000] (kg)"),
            std::string::npos);
  EXPECT_NE(Walkopt({"keys", "mu_static"})
                .err.find("(did you mean 'contact.mu_static'?)"),
            std::string::npos);
  EXPECT_NE(Walkopt({"keys", "SOLVER"}).err.find("(did you mean 'solver'?)"),
            std::string::npos);
  // The model's keys: the structured ones are described, and misspelt
  // ones get the nearest, a link field's with its link.
  for (const char* key :
       {"model.preset", "model.name", "model.tip_link", "model.links"}) {
    const Outcome described = Walkopt({"keys", key});
    EXPECT_EQ(described.exit_code, 0) << key << ": " << described.err;
    EXPECT_NE(described.out.find(std::string("  ") + key + ": "),
              std::string::npos)
        << described.out;
  }
  EXPECT_NE(Walkopt({"keys", "model.gravty"})
                .err.find("(did you mean 'model.gravity'?)"),
            std::string::npos);
  EXPECT_NE(Walkopt({"keys", "model.links.left_shank.mas"})
                .err.find("(did you mean 'model.links.left_shank.mass'?)"),
            std::string::npos);
}

// A study whose legs differ is valid, and says why it may not mean it.
TEST(CliTest, ValidateWarnsOfLegsThatDiffer) {
  const std::string dir = Scratch("uneven_legs");
  fs::create_directories(dir);
  WriteFile(dir + "/legs.yaml",
            "model:\n  preset: seed_biped\n  links:\n    - {name: left_shank, "
            "mass: 4.0}\n");
  const Outcome outcome = Walkopt({"validate", dir + "/legs.yaml"});
  EXPECT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_EQ(outcome.err,
            "walkopt: warning: case case-000: links 'right_shank' and "
            "'left_shank' are mirrors but differ in mass: the legs differ, so "
            "the step's symmetry rows describe no periodic gait of this model "
            "(docs/model.md, Mirror data)\n");
  EXPECT_TRUE(Walkopt({"validate", Table1()}).err.empty());
  // A run says it once, and keeps it for the report and a later merge.
  const Outcome run =
      Walkopt({"run", dir + "/legs.yaml", "-o", dir + "/out", "-q", "--set",
               "solver.max_iterations=1", "--set", "continuation.stages=1"});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(Count(run.err, "the legs differ"), 1) << run.err;
  EXPECT_NE(ReadFile(dir + "/out/study.json").find("the legs differ"),
            std::string::npos);
  EXPECT_NE(ReadFile(dir + "/out/report.html").find("the legs differ"),
            std::string::npos);
  const Outcome report = Walkopt({"report", dir + "/out"});
  EXPECT_EQ(Count(report.err, "walkopt: warning: case case-000: links"), 1)
      << report.err;
}

// An output that cannot be written is an I/O failure, not a silent 0.
TEST(CliTest, AFullStandardOutputExitsWithThree) {
  const std::string dir = Scratch("full_stdout");
  fs::create_directories(dir);
  const std::string err = dir + "/err";
  // Through iostreams and through stdio (check-gradients' table), to a
  // full disk and to a closed descriptor, help included.
  for (const std::string& command :
       {std::string("keys > /dev/full"), std::string("--help > /dev/full"),
        "check-gradients '" + Table1() + "' --case A --points 0 >&-"}) {
    const int status = std::system(
        ("'" + CliPath() + "' " + command + " 2> '" + err + "'").c_str());
    ASSERT_TRUE(WIFEXITED(status)) << command;
    EXPECT_EQ(WEXITSTATUS(status), 3) << command;
    EXPECT_EQ(ReadFile(err),
              "walkopt: error: cannot write to the standard output\n")
        << command;
  }
}

// Memory that runs out outside a solve (setting up the derivative check of
// a huge grid here) is a message and exit 4, not an abort. Under
// AddressSanitizer an address-space limit stops the program at its start.
TEST(CliTest, OutOfMemoryExitsWithFour) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "an address-space limit and AddressSanitizer exclude "
                  "each other";
#endif
  const std::string dir = Scratch("out_of_memory");
  fs::create_directories(dir);
  WriteFile(dir + "/one.yaml", "name: one\n");
  const std::string err = dir + "/err";
  const int status = std::system(
      ("ulimit -v 400000; exec '" + CliPath() + "' check-gradients '" + dir +
       "/one.yaml' --set task.num_nodes=20000 --set "
       "task.num_control_points=2000 --points 0 > /dev/null 2> '" +
       err + "'")
          .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 4);
  EXPECT_EQ(ReadFile(err).rfind("walkopt: error: out of memory; every file "
                                "written is complete",
                                0),
            0u)
      << ReadFile(err);
}

TEST(CliTest, IoFailuresExitWithThree) {
  const std::string dir = Scratch("io");
  fs::create_directories(dir);
  WriteFile(dir + "/a_file", "not a folder\n");
  const Outcome run =
      Walkopt({"run", Table1(), "--out", dir + "/a_file/results"});
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("walkopt: error: cannot create folder '" + dir +
                         "/a_file/results'"),
            std::string::npos)
      << run.err;
  // A run folder whose study.json is corrupt cannot be read.
  WriteFile(dir + "/broken/study.json", "{\"study\": [unterminated\n");
  const Outcome merge =
      Walkopt({"merge", dir + "/broken", "--out", dir + "/m"});
  EXPECT_EQ(merge.exit_code, 3) << merge.err;
  // A folder that is not a run at all is bad usage.
  fs::create_directories(dir + "/empty_folder");
  const Outcome not_run =
      Walkopt({"merge", dir + "/empty_folder", "--out", dir + "/m"});
  EXPECT_EQ(not_run.exit_code, 2) << not_run.err;
  // So is an --out that is a file, as docs/cli.md has it (merge checks
  // its --out as run does); nothing is solved first.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", Table1(), "-o", dir + "/a_file"},
        {"bench", Table1(), "-o", dir + "/a_file"}}) {
    const Outcome outcome = Walkopt(args);
    EXPECT_EQ(outcome.exit_code, 2) << args[0] << ": " << outcome.err;
    EXPECT_NE(outcome.err.find(dir + "/a_file"), std::string::npos)
        << outcome.err;
  }
  EXPECT_EQ(ReadFile(dir + "/a_file"), "not a folder\n");
}

// ---------------------------------------------------------------------------
// With solves of tests/data/cli_study.yaml.

// The columns of summary.csv, with solve_seconds blanked: everything else
// must be byte-identical between runs.
std::string WithoutTiming(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    std::string field;
    while (std::getline(row, field, ',')) fields.push_back(field);
    if (fields.size() == 14) fields[12] = "";
    for (size_t i = 0; i < fields.size(); ++i)
      out += (i ? "," : "") + fields[i];
    out += "\n";
  }
  return out;
}

std::string JsonWithoutTiming(const std::string& json) {
  std::istringstream in(json);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("\"solve_seconds\"") == std::string::npos) out += line + "\n";
  }
  return out;
}

std::string MarkdownWithoutTiming(const std::string& md) {
  std::istringstream in(md);
  std::string line, out;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '|') {
      std::vector<std::string> cells;
      std::stringstream row(line);
      std::string cell;
      while (std::getline(row, cell, '|')) cells.push_back(cell);
      if (cells.size() >= 14) cells[cells.size() - 2] = "";  // time (s)
      line.clear();
      for (const std::string& c : cells) line += c + "|";
    }
    out += line + "\n";
  }
  return out;
}

void ExpectSameSummaries(const std::string& a, const std::string& b) {
  EXPECT_EQ(WithoutTiming(ReadFile(a + "/summary.csv")),
            WithoutTiming(ReadFile(b + "/summary.csv")));
  EXPECT_EQ(JsonWithoutTiming(ReadFile(a + "/summary.json")),
            JsonWithoutTiming(ReadFile(b + "/summary.json")));
  EXPECT_EQ(MarkdownWithoutTiming(ReadFile(a + "/summary.md")),
            MarkdownWithoutTiming(ReadFile(b + "/summary.md")));
}

// Exit code 0 exactly when every row converged.
int ExpectedExitCode(const std::string& summary_csv) {
  std::istringstream in(summary_csv);
  std::string line;
  std::getline(in, line);
  int code = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    std::string field;
    while (std::getline(row, field, ',')) fields.push_back(field);
    if (fields.size() != 14) return -1;
    if (fields[10] != "converged" && fields[10] != "acceptable") code = 1;
  }
  return code;
}

// The single-threaded reference run, made once.
const std::string& Reference() {
  static const std::string* dir = [] {
    auto* path = new std::string(Scratch("reference"));
    const Outcome outcome =
        Walkopt({"run", SmallStudy(), "--out", *path, "--threads", "1"});
    EXPECT_EQ(outcome.exit_code,
              ExpectedExitCode(ReadFile(*path + "/summary.csv")))
        << outcome.err;
    return path;
  }();
  return *dir;
}

TEST(CliRunTest, WritesTheDocumentedFolder) {
  const std::string& dir = Reference();
  const std::string csv = ReadFile(dir + "/summary.csv");
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "case,period,sl_guess,sl_lower,sl,speed,tc,tc_percent,f0,cot,"
            "status,iterations,solve_seconds,max_violation");
  std::vector<std::string> ids;
  while (std::getline(in, line)) ids.push_back(line.substr(0, line.find(',')));
  EXPECT_EQ(ids, (std::vector<std::string>{"A", "B", "C"}));
  for (const std::string& id : ids) {
    const std::string c = dir + "/cases/" + id;
    for (const char* file : {"config.yaml", "trajectory.csv", "nodes.csv",
                             "solver.log", "solution.json"}) {
      EXPECT_TRUE(fs::exists(c + "/" + file)) << c << "/" << file;
    }
    const YAML::Node solution = YAML::LoadFile(c + "/solution.json");
    EXPECT_EQ(solution["case"].as<std::string>(), id);
    EXPECT_DOUBLE_EQ(solution["total_mass"].as<double>(), 20.0);
    EXPECT_FALSE(solution["termination_type"].as<std::string>().empty());
    EXPECT_GE(solution["stages"].size(), 1u);
    const std::string nodes = ReadFile(c + "/nodes.csv");
    // tests/data/cli_study.yaml: 7 nodes; the default 201 trajectory samples.
    EXPECT_EQ(std::count(nodes.begin(), nodes.end(), '\n'), 7 + 1);
    const std::string trajectory = ReadFile(c + "/trajectory.csv");
    EXPECT_EQ(std::count(trajectory.begin(), trajectory.end(), '\n'), 201 + 1);
    EXPECT_EQ(nodes.substr(0, nodes.find(',')), "t");
  }
  EXPECT_TRUE(fs::exists(dir + "/summary.md"));
  EXPECT_TRUE(fs::exists(dir + "/summary.json"));
  EXPECT_TRUE(fs::exists(dir + "/study.json"));
}

// A folder where a summary goes refuses the run before the folder changes:
// study.json and the earlier summaries stay as they were.
TEST(CliRunTest, AFolderInASummarysPlaceChangesNothing) {
  const std::string dir = Scratch("summary_in_the_way");
  fs::copy(Reference(), dir, fs::copy_options::recursive);
  fs::remove(dir + "/report.html");
  fs::create_directories(dir + "/report.html/inside");
  const std::string manifest = ReadFile(dir + "/study.json");
  const Outcome outcome = Walkopt({"run", SmallStudy(), "-o", dir, "-q"});
  EXPECT_EQ(outcome.exit_code, 3) << outcome.err;
  EXPECT_NE(outcome.err.find("a folder where walkopt writes a file"),
            std::string::npos)
      << outcome.err;
  EXPECT_EQ(ReadFile(dir + "/study.json"), manifest);
  EXPECT_TRUE(fs::exists(dir + "/summary.csv"));
}

// A folder walkopt did not write, or wrote for another study, is refused
// before anything in it changes: results never overwrite a user's files
// or mix with another study's.
TEST(CliRunTest, RunRefusesAFolderOfOtherFiles) {
  const std::string dir = Scratch("user_folder");
  WriteFile(dir + "/summary.csv", "the user's own table\n");
  const Outcome user = Walkopt({"run", SmallStudy(), "-o", dir, "-q"});
  EXPECT_EQ(user.exit_code, 2) << user.err;
  EXPECT_NE(user.err.find("not a results folder"), std::string::npos)
      << user.err;
  EXPECT_NE(user.err.find("holds 'summary.csv', but no study.json"),
            std::string::npos)
      << user.err;
  EXPECT_EQ(ReadFile(dir + "/summary.csv"), "the user's own table\n");
  EXPECT_FALSE(fs::exists(dir + "/study.json"));
  EXPECT_FALSE(fs::exists(dir + "/cases"));

  const std::string other = Scratch("other_study");
  fs::copy(Reference(), other, fs::copy_options::recursive);
  const std::string manifest = ReadFile(other + "/study.json");
  const Outcome renamed =
      Walkopt({"run", SmallStudy(), "--set", "name=other", "-o", other, "-q"});
  EXPECT_EQ(renamed.exit_code, 2) << renamed.err;
  EXPECT_NE(renamed.err.find("results of another study"), std::string::npos)
      << renamed.err;
  EXPECT_EQ(ReadFile(other + "/study.json"), manifest);
  EXPECT_TRUE(fs::exists(other + "/summary.csv"));
}

// On a terminal the bar is redrawn in place: every drawing fits in one
// line of the terminal's width (here 50 columns), so that none wraps.
TEST(CliRunTest, ProgressBarFitsANarrowTerminal) {
  const std::string dir = Scratch("narrow_terminal");
  std::vector<std::string> argv_strings = {
      CliPath(), "run", SmallStudy(), "--out", dir, "--threads", "1"};
  std::vector<char*> argv = Pointers(&argv_strings);
  std::vector<std::string> env_strings = Environment({});
  std::vector<char*> envp = Pointers(&env_strings);
  winsize size{};
  size.ws_row = 24;
  size.ws_col = 50;
  int terminal = -1;
  const pid_t pid = forkpty(&terminal, nullptr, nullptr, &size);
  ASSERT_GE(pid, 0) << "forkpty: " << std::strerror(errno);
  if (pid == 0) {
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  std::string output;
  char buffer[4096];
  for (ssize_t n; (n = read(terminal, buffer, sizeof(buffer))) > 0;) {
    output.append(buffer, n);
  }
  close(terminal);
  EXPECT_EQ(Wait(pid), ExpectedExitCode(ReadFile(dir + "/summary.csv")))
      << output;
  const std::string redraw = "\r\033[K";
  int bars = 0;
  for (size_t at = output.find(redraw); at != std::string::npos;
       at = output.find(redraw, at + 1)) {
    const size_t begin = at + redraw.size();
    const std::string line =
        output.substr(begin, output.find_first_of("\r\n", begin) - begin);
    if (line.find(" done, ") == std::string::npos) continue;
    ++bars;
    EXPECT_LE(line.size(), 49u) << line;
  }
  EXPECT_GT(bars, 0) << output;
}

TEST(CliRunTest, ThreadCountDoesNotChangeTheResults) {
  const std::string dir = Scratch("threads3");
  const Outcome outcome =
      Walkopt({"run", SmallStudy(), "--out", dir, "--threads", "3", "--quiet"});
  EXPECT_EQ(outcome.exit_code,
            ExpectedExitCode(ReadFile(Reference() + "/summary.csv")));
  EXPECT_EQ(outcome.out, "");  // --quiet
  ExpectSameSummaries(dir, Reference());
  for (const char* id : {"A", "B", "C"}) {
    const std::string a = std::string("/cases/") + id;
    EXPECT_EQ(ReadFile(dir + a + "/trajectory.csv"),
              ReadFile(Reference() + a + "/trajectory.csv"));
    EXPECT_EQ(ReadFile(dir + a + "/nodes.csv"),
              ReadFile(Reference() + a + "/nodes.csv"));
  }
}

// A config's solver.verbose prints its log as --verbose does (one block
// per case with several threads, never interleaved), and --quiet silences
// it; the solver.log files hold the log either way.
TEST(CliRunTest, ConfigVerboseFollowsTheRunsOutputRules) {
  for (const bool quiet : {false, true}) {
    const std::string dir = Scratch(quiet ? "verbose_quiet" : "verbose_j2");
    std::vector<std::string> args = {"run", SmallStudy(), "--out", dir};
    args.insert(args.end(), {"--threads", "2", "--set", "solver.verbose=true"});
    if (quiet) args.push_back("--quiet");
    const Outcome outcome = Walkopt(args);
    EXPECT_EQ(outcome.exit_code,
              ExpectedExitCode(ReadFile(dir + "/summary.csv")))
        << outcome.err;
    const std::string a_log = ReadFile(dir + "/cases/A/solver.log");
    EXPECT_NE(a_log.find("walkopt SQP"), std::string::npos);
    if (quiet) {
      EXPECT_EQ(outcome.out, "");
      continue;
    }
    auto count = [](const std::string& text) {
      int n = 0;
      for (size_t at = text.find("walkopt SQP:"); at != std::string::npos;
           at = text.find("walkopt SQP:", at + 1)) {
        ++n;
      }
      return n;
    };
    int solves = 0;
    for (const char* id : {"A", "B", "C"}) {
      const std::string log = ReadFile(dir + "/cases/" + id + "/solver.log");
      const std::string block =
          std::string("==== case ") + id + " ====\n" + log;
      EXPECT_NE(outcome.out.find(block), std::string::npos) << id;
      solves += count(log);
    }
    EXPECT_EQ(count(outcome.out), solves) << "each log once, in its block";
  }
}

TEST(CliRunTest, ThreeShardsMergeToTheSingleRun) {
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(Scratch("shard" + std::to_string(k)));
    const Outcome outcome =
        Walkopt({"run", SmallStudy(), "--out", shards.back(), "--shard",
                 std::to_string(k) + "/3"});
    EXPECT_EQ(outcome.exit_code,
              ExpectedExitCode(ReadFile(shards.back() + "/summary.csv")))
        << outcome.err;
    // Round-robin: shard k holds exactly the k-th case.
    const std::string csv = ReadFile(shards.back() + "/summary.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << csv;
  }
  const std::string merged = Scratch("merged");
  const Outcome merge =
      Walkopt({"merge", shards[0], shards[1], shards[2], "--out", merged});
  EXPECT_EQ(merge.exit_code,
            ExpectedExitCode(ReadFile(Reference() + "/summary.csv")))
      << merge.err;
  ExpectSameSummaries(merged, Reference());
  EXPECT_EQ(ReadFile(merged + "/study.json"),
            ReadFile(Reference() + "/study.json"));
  // The Slurm variables select the same shard as --shard.
  const std::string slurm = Scratch("slurm");
  const Outcome outcome =
      Walkopt({"run", SmallStudy(), "--out", slurm},
              {{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "3"}});
  EXPECT_EQ(outcome.exit_code,
            ExpectedExitCode(ReadFile(slurm + "/summary.csv")));
  ExpectSameSummaries(slurm, shards[1]);
  EXPECT_EQ(ReadFile(slurm + "/study.json"),
            ReadFile(shards[1] + "/study.json"));
  // Nor does a merge write into a folder of other files.
  const std::string user = Scratch("merge_into_user_folder");
  WriteFile(user + "/notes.txt", "mine\n");
  const Outcome refused =
      Walkopt({"merge", shards[0], shards[1], shards[2], "--out", user});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("not a results folder"), std::string::npos)
      << refused.err;
  EXPECT_EQ(ReadFile(user + "/notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(user + "/cases"));
  // Merging an incomplete set is refused.
  const Outcome incomplete =
      Walkopt({"merge", shards[0], shards[2], "--out", Scratch("incomplete")});
  EXPECT_EQ(incomplete.exit_code, 2);
  EXPECT_NE(incomplete.err.find("incomplete merge"), std::string::npos);
}

bool HasTemporaries(const std::string& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name[0] == '.' && name.find(".tmp.") != std::string::npos) return true;
  }
  return false;
}

TEST(CliRunTest, KillThenResumeEqualsOneRun) {
  const std::string dir = Scratch("killed");
  const std::string base = Scratch("killed_output");
  const pid_t pid = Spawn({"run", SmallStudy(), "--out", dir, "--threads", "1"},
                          {}, base + ".out", base + ".err");
  ASSERT_GT(pid, 0);
  const std::string first = dir + "/cases/A/solution.json";
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::minutes(5);
  int status = 0;
  bool exited = false;
  while (!fs::exists(first) && std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(fs::exists(first)) << ReadFile(base + ".err");
  // Whatever the moment of the kill, every visible solution.json is whole.
  for (const auto& entry : fs::directory_iterator(dir + "/cases")) {
    const std::string solution = entry.path().string() + "/solution.json";
    if (fs::exists(solution)) {
      EXPECT_NO_THROW(YAML::LoadFile(solution));
    }
  }
  const std::string solved_before_kill = ReadFile(first);
  const Outcome resumed =
      Walkopt({"run", SmallStudy(), "--out", dir, "--resume"});
  EXPECT_EQ(resumed.exit_code,
            ExpectedExitCode(ReadFile(Reference() + "/summary.csv")))
      << resumed.err;
  ExpectSameSummaries(dir, Reference());
  EXPECT_EQ(ReadFile(first), solved_before_kill)
      << "--resume solved a finished case again";
  EXPECT_FALSE(HasTemporaries(dir));
  // Resuming a finished run solves nothing and rewrites the same bytes,
  // timings included.
  const std::string summary = ReadFile(dir + "/summary.csv");
  const std::string json = ReadFile(dir + "/summary.json");
  const Outcome again =
      Walkopt({"run", SmallStudy(), "--out", dir, "--resume"});
  EXPECT_EQ(again.exit_code, resumed.exit_code);
  EXPECT_NE(again.err.find("walkopt: 0 cases to run (3 of 3 already done)\n"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(ReadFile(dir + "/summary.csv"), summary);
  EXPECT_EQ(ReadFile(dir + "/summary.json"), json);
  // Resuming with a different config is refused, and changes nothing.
  const std::string manifest = ReadFile(dir + "/study.json");
  const Outcome changed = Walkopt({"run", SmallStudy(), "--out", dir,
                                   "--resume", "--set", "task.num_nodes=21"});
  EXPECT_EQ(changed.exit_code, 2);
  EXPECT_NE(changed.err.find("results of another config"), std::string::npos)
      << changed.err;
  EXPECT_EQ(ReadFile(dir + "/study.json"), manifest);
  EXPECT_EQ(ReadFile(dir + "/summary.csv"), summary);
}

// SIGTERM during a solve: walkopt says what is left and dies of the
// signal (exit 143 in the shell); resuming that folder as another study is
// refused.
TEST(CliRunTest, InterruptSaysSoAndLeavesCompleteFiles) {
  const std::string dir = Scratch("interrupted");
  const std::string base = Scratch("interrupted_output");
  const pid_t pid = Spawn({"run", SourceDir() + "/configs/table1.yaml", "--out",
                           dir, "--threads", "1"},
                          {}, base + ".out", base + ".err");
  ASSERT_GT(pid, 0);
  // study.json is written just before the first solve, which takes far
  // longer than this loop's step.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (!fs::exists(dir + "/study.json") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGTERM);
  EXPECT_EQ(Wait(pid), 128 + SIGTERM);
  EXPECT_NE(ReadFile(base + ".err").find("walkopt: interrupted"),
            std::string::npos)
      << ReadFile(base + ".err");
  EXPECT_FALSE(fs::exists(dir + "/summary.csv"));
  std::error_code none;  // cases/ may not exist yet
  for (const auto& entry : fs::directory_iterator(dir + "/cases", none)) {
    const std::string solution = entry.path().string() + "/solution.json";
    if (fs::exists(solution)) {
      EXPECT_NO_THROW(YAML::LoadFile(solution));
    }
  }
  const std::string manifest = ReadFile(dir + "/study.json");
  const Outcome other =
      Walkopt({"run", SourceDir() + "/configs/table1.yaml", "--out", dir,
               "--resume", "--set", "name=other"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("the folder holds study 'table1', not 'other'"),
            std::string::npos)
      << other.err;
  EXPECT_EQ(ReadFile(dir + "/study.json"), manifest);
}

TEST(CliRunTest, NonConvergedCasesExitWithOneAndAreStillWritten) {
  const std::string dir = Scratch("iteration_limit");
  const Outcome outcome = Walkopt({"run", SmallStudy(), "--out", dir, "--set",
                                   "solver.max_iterations=1", "--quiet"});
  EXPECT_EQ(outcome.exit_code, 1) << outcome.err;
  const std::string csv = ReadFile(dir + "/summary.csv");
  EXPECT_EQ(ExpectedExitCode(csv), 1);
  EXPECT_NE(csv.find("iteration_limit"), std::string::npos) << csv;
  for (const char* id : {"A", "B", "C"}) {
    const YAML::Node solution =
        YAML::LoadFile(dir + "/cases/" + id + "/solution.json");
    EXPECT_FALSE(solution["converged"].as<bool>());
    EXPECT_FALSE(solution["message"].as<std::string>().empty());
  }
}

TEST(CliRunTest, ReportIsWrittenByRunAndRegeneratedIdentically) {
  const std::string& dir = Reference();
  const std::string report = ReadFile(dir + "/report.html");
  EXPECT_NE(report.find("<svg"), std::string::npos);
  for (const char* id : {"A", "B", "C"}) {
    EXPECT_TRUE(fs::exists(dir + "/cases/" + id + "/figures")) << id;
  }
  const Outcome regenerated = Walkopt({"report", dir});
  EXPECT_EQ(regenerated.exit_code, 0) << regenerated.err;
  EXPECT_EQ(ReadFile(dir + "/report.html"), report);
  const Outcome not_results = Walkopt({"report", Scratch("no_results")});
  EXPECT_EQ(not_results.exit_code, 2) << not_results.err;
  EXPECT_NE(not_results.err.find("is not a folder"), std::string::npos)
      << not_results.err;
  // A report that cannot be written is an I/O failure.
  fs::remove(dir + "/report.html");
  fs::create_directories(dir + "/report.html");
  const Outcome unwritable = Walkopt({"report", dir});
  EXPECT_EQ(unwritable.exit_code, 3) << unwritable.err;
}

// ---------------------------------------------------------------------------
// walkopt bench.

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream stream(text);
  std::string line;
  while (std::getline(stream, line)) lines.push_back(line);
  return lines;
}

TEST(CliBenchTest, WritesOneRowPerCaseAndBackend) {
  const std::string dir = Scratch("bench");
  const Outcome outcome =
      Walkopt({"bench", SmallStudy(), "--repeats", "1", "-o", dir});
  EXPECT_TRUE(outcome.exit_code == 0 || outcome.exit_code == 1)
      << outcome.exit_code << "\n"
      << outcome.err;
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/bench.csv"));
  ASSERT_FALSE(lines.empty());
  const std::vector<std::string> header = SplitCsvLine(lines[0]);
  const std::vector<std::string> expected_header = {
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
      "own_grid_seconds_per_iteration"};
  EXPECT_EQ(header, expected_header);

#ifdef WALKOPT_WITH_IPOPT
  const std::vector<std::string> backends = {"sqp", "ipopt"};
#else
  const std::vector<std::string> backends = {"sqp"};
#endif
  std::vector<std::string> expected_keys, keys;
  for (const char* id : {"A", "B", "C"}) {
    for (const std::string& backend : backends) {
      expected_keys.push_back(std::string(id) + "/" + backend);
    }
  }
  bool all_converged = true;
  std::map<std::string, int> converged_backends;
  std::vector<std::vector<std::string>> sqp_rows;
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> row = SplitCsvLine(lines[k]);
    converged_backends[row[0]] += row[3] == "true";
    if (row[1] == "sqp") sqp_rows.push_back(row);
    ASSERT_EQ(row.size(), header.size()) << lines[k];
    keys.push_back(row[0] + "/" + row[1]);
    EXPECT_EQ(row[5], "1") << lines[k];              // repeats
    EXPECT_GT(std::stod(row[6]), 0) << lines[k];     // iterations
    EXPECT_GT(std::stod(row[13]), 0.0) << lines[k];  // median_seconds
    EXPECT_EQ(row[13], row[14]) << "one repeat: median = min";
    EXPECT_EQ(row[13], row[15]) << "one repeat: median = max";
    all_converged &= row[3] == "true";
    // The time split adds up to the total.
    const double split =
        std::stod(row[18]) + std::stod(row[19]) + std::stod(row[20]);
    EXPECT_NEAR(split, std::stod(row[13]), 1e-6 + 1e-6 * std::stod(row[13]));
    // One grid, no sequencing: the own grid's columns are the whole solve's.
    EXPECT_EQ(row[26], "7") << lines[k];
    EXPECT_EQ(row[27], row[6]) << lines[k];
    EXPECT_EQ(row[28], row[17]) << lines[k];
    if (backends.size() == 2) {
      EXPECT_FALSE(row[24].empty()) << "relative objective difference";
      EXPECT_FALSE(row[25].empty()) << "time ratio";
    }
  }
  EXPECT_EQ(keys, expected_keys);
  EXPECT_EQ(outcome.exit_code, all_converged ? 0 : 1);
  const std::string md = ReadFile(dir + "/bench.md");
  EXPECT_NE(md.find("| case | backend | status |"), std::string::npos) << md;
  EXPECT_NE(outcome.out.find("| case | backend | status |"), std::string::npos);
  // The same-optimum count, from the rows of both backends.
  if (backends.size() == 2) {
    int both = 0, same = 0, fast = 0;
    for (const std::vector<std::string>& row : sqp_rows) {
      if (converged_backends[row[0]] != 2) continue;
      ++both;
      if (std::stod(row[24]) > 1e-6) continue;
      ++same;
      fast += std::stod(row[25]) >= 3.0;
    }
    const std::string summary =
        "Both backends converged on " + std::to_string(both) + " cases; on " +
        std::to_string(same) + " of them they reach the same optimum";
    EXPECT_NE(md.find(summary), std::string::npos) << summary << "\n" << md;
    EXPECT_NE(md.find("and on " + std::to_string(fast) + " of those"),
              std::string::npos)
        << md;
    EXPECT_NE(outcome.out.find(summary), std::string::npos) << outcome.out;
  } else {
    EXPECT_EQ(md.find("Both backends converged"), std::string::npos) << md;
  }
  // Every case on one grid: no grid scaling sentence.
  EXPECT_EQ(md.find("Grid scaling"), std::string::npos) << md;
  EXPECT_FALSE(HasTemporaries(dir));
}

// The grid scaling sentence: per model with two or more grids, the time per
// iteration on the case's own grid from the coarsest to the finest, as
// bench.csv's columns give it.
TEST(CliBenchTest, GridScalingComparesTheOwnGridsTimePerIteration) {
  const std::string dir = Scratch("bench_grid");
  const Outcome outcome =
      Walkopt({"bench", SourceDir() + "/tests/data/cli_grid_study.yaml",
               "--repeats", "1", "--backends", "sqp", "-o", dir});
  EXPECT_TRUE(outcome.exit_code == 0 || outcome.exit_code == 1)
      << outcome.exit_code << "\n"
      << outcome.err;
  const std::vector<std::string> lines = Lines(ReadFile(dir + "/bench.csv"));
  ASSERT_EQ(lines.size(), 4u);
  std::map<std::string, std::vector<std::string>> rows;
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> row = SplitCsvLine(lines[k]);
    ASSERT_EQ(row.size(), 29u) << lines[k];
    rows[row[0]] = row;
  }
  // N14 is sequenced from 7 nodes: its own grid has some of its iterations.
  EXPECT_EQ(rows["N7"][27], rows["N7"][6]);
  EXPECT_EQ(rows["N14"][26], "14");
  EXPECT_GT(std::stoi(rows["N14"][6]), std::stoi(rows["N14"][27]));
  EXPECT_GT(std::stoi(rows["N14"][27]), 0);
  const double growth = std::stod(rows["N14"][28]) / std::stod(rows["N7"][28]);
  char expected[160];
  std::snprintf(expected, sizeof(expected),
                "Grid scaling (sqp, model seed_biped): the time per iteration "
                "on the case's own grid grows %.3g x from N = 7",
                growth);
  const std::string md = ReadFile(dir + "/bench.md");
  EXPECT_NE(md.find(expected), std::string::npos) << expected << "\n" << md;
  // The command line as it was run, and no comparison of one backend.
  EXPECT_NE(md.find("/tests/data/cli_grid_study.yaml --repeats 1 --backends "
                    "sqp`.\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("once on one thread"), std::string::npos) << md;
  EXPECT_EQ(md.find("Both backends"), std::string::npos) << md;
  EXPECT_NE(md.find("to N = 14 ("), std::string::npos) << md;
  EXPECT_NE(md.find("for 2 x the nodes: "), std::string::npos) << md;
  EXPECT_NE(outcome.out.find(expected), std::string::npos) << outcome.out;
  // The five-link biped has one grid.
  EXPECT_EQ(md.find("model five_link"), std::string::npos) << md;
  EXPECT_FALSE(HasTemporaries(dir));
}

#ifdef WALKOPT_WITH_IPOPT
// The same-optimum sentence says how to compare optima to 1e-6 where the
// solves ran at IPOPT's default tolerance and bound relaxation, and drops
// that advice once they ran at the settings it gives.
TEST(CliBenchTest, AdvisesTightSettingsOnlyWhereTheyAreMissing) {
  const std::vector<std::string> tight = {"--set", "solver.tolerance=1e-12",
                                          "--set",
                                          "solver.ipopt_bound_relax_factor=0"};
  for (bool tightened : {false, true}) {
    const std::string dir = Scratch(tightened ? "bench_tight" : "bench_loose");
    std::vector<std::string> args = {
        "bench", SmallStudy(), "--repeats", "1",
        "-o",    dir,          "--set",     "solver.max_iterations=200"};
    if (tightened) args.insert(args.end(), tight.begin(), tight.end());
    const Outcome outcome = Walkopt(args);
    EXPECT_TRUE(outcome.exit_code == 0 || outcome.exit_code == 1)
        << outcome.exit_code << "\n"
        << outcome.err;
    const std::string md = ReadFile(dir + "/bench.md");
    // Some case converged on both backends, so the sentence compares optima.
    EXPECT_NE(md.find("Both backends converged on "), std::string::npos) << md;
    EXPECT_EQ(md.find("Both backends converged on 0 "), std::string::npos)
        << md;
    const bool advised = md.find(
                             "to compare optima to 1e-6 run with --set "
                             "solver.tolerance=1e-12") != std::string::npos;
    EXPECT_EQ(advised, !tightened) << md;
    EXPECT_EQ(outcome.out.find("to compare optima") != std::string::npos,
              !tightened);
  }
}
#endif

TEST(CliBenchTest, HelpListsTheOptions) {
  const Outcome help = Walkopt({"bench", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* text : {"--repeats", "--backends", "--out", "--set",
                           "--throughput", "one thread", "Exit codes:"}) {
    EXPECT_NE(help.out.find(text), std::string::npos) << text;
  }
  EXPECT_NE(Walkopt({"--help"}).out.find("bench"), std::string::npos);
}

TEST(CliBenchTest, BadArgumentsExitWithTwo) {
  const std::string dir = Scratch("bench_bad");
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{
           {"bench", SmallStudy(), "--repeats", "0", "-o", dir},
           {"bench", SmallStudy(), "--backends", "snopt", "-o", dir},
           {"bench", SmallStudy(), "--set", "task.num_nodes=1", "-o", dir},
           {"bench"}}) {
    const Outcome outcome = Walkopt(args);
    EXPECT_EQ(outcome.exit_code, 2) << args.back() << "\n" << outcome.err;
    EXPECT_FALSE(outcome.err.empty());
  }
  EXPECT_FALSE(fs::exists(dir + "/bench.csv"));
  EXPECT_EQ(
      Walkopt({"bench", SmallStudy(), "--backends", "sqp,snopt", "-o", dir})
          .err,
      "walkopt: error: --backends: found 'snopt'; allowed: sqp and "
      "ipopt, separated by single commas\n");
  // Twice, in one list or over two options.
  for (const std::vector<std::string>& lists :
       std::vector<std::vector<std::string>>{{"sqp,sqp"}, {"sqp", "sqp"}}) {
    std::vector<std::string> args = {"bench", SmallStudy(), "-o", dir};
    for (const std::string& list : lists) {
      args.push_back("--backends");
      args.push_back(list);
    }
    const Outcome outcome = Walkopt(args);
    EXPECT_EQ(outcome.exit_code, 2) << lists.size();
    EXPECT_EQ(outcome.err,
              "walkopt: error: --backends: found 'sqp' twice; allowed: each "
              "of sqp and ipopt at most once\n");
  }
}

// An empty item is refused as an unknown backend is, not dropped:
// `sqp,,ipopt` is a typo as much as `sqp,ipotp` is.
TEST(CliBenchTest, EmptyBackendIsRefused) {
  const std::string dir = Scratch("bench_empty_backend");
  for (const std::string list : {"sqp,,ipopt", "sqp,", ",sqp", ",", ""}) {
    fs::remove_all(dir);
    const Outcome outcome =
        Walkopt({"bench", SmallStudy(), "--backends", list, "--repeats", "1",
                 "--set", "solver.max_iterations=1", "-o", dir});
    EXPECT_EQ(outcome.exit_code, 2) << list;
    EXPECT_EQ(outcome.err,
              "walkopt: error: --backends: found an empty item in '" + list +
                  "'; allowed: sqp and ipopt, separated by single commas\n")
        << list;
    EXPECT_FALSE(fs::exists(dir)) << list;
  }
}

// A folder under `parent` that mkdir makes (its components are short) but
// whose files' paths are over PATH_MAX (4096 on Linux): nothing can be
// written into it.
std::string FolderTooDeepForItsFiles(const std::string& parent) {
  std::string path = parent;
  while (path.size() < 4070) {
    path += "/" + std::string(std::min<size_t>(200, 4074 - path.size()), 'd');
  }
  return path;
}

// bench checks at the start that it can write into its folder, so that one
// it cannot make or write into fails before the solves. It leaves none of
// the folders it made behind, and a folder that was there as it was.
TEST(CliBenchTest, AFailureLeavesNoEmptyFolderOfItsOwn) {
  const std::string parent = Scratch("bench_failed");
  fs::create_directories(parent + "/existing");
  for (const std::string& out :
       {parent + "/new/" + std::string(300, 'n'),  // new/ made, then refused
        FolderTooDeepForItsFiles(parent + "/new"),
        FolderTooDeepForItsFiles(parent + "/existing")}) {
    const Outcome outcome =
        Walkopt({"bench", SmallStudy(), "-o", out, "--backends", "sqp",
                 "--repeats", "1", "--set", "solver.max_iterations=1"});
    EXPECT_EQ(outcome.exit_code, 3) << outcome.err;
    EXPECT_EQ(outcome.err.rfind("walkopt: error: cannot ", 0), 0u)
        << outcome.err;
    // Refused before the first solve's progress line.
    EXPECT_EQ(outcome.err.find("walkopt bench: "), std::string::npos)
        << outcome.err;
    EXPECT_FALSE(fs::exists(parent + "/new")) << out.substr(0, 80);
  }
  EXPECT_TRUE(fs::is_directory(parent + "/existing"));
  EXPECT_TRUE(fs::is_empty(parent + "/existing"));
}

// SIGINT during bench: it says that its tables are not written, and
// leaves no empty folder of its own making; a folder that was there stays.
TEST(CliBenchTest, InterruptLeavesNoEmptyFolderOfItsOwn) {
  const std::string parent = Scratch("bench_interrupted");
  fs::create_directories(parent + "/existing");
  const std::string base = Scratch("bench_interrupted_output");
  for (const std::string& out :
       {parent + "/new/deeper", parent + "/existing"}) {
    const pid_t pid = Spawn({"bench", SmallStudy(), "-o", out, "--backends",
                             "sqp", "--repeats", "1000"},
                            {}, base + ".out", base + ".err");
    ASSERT_GT(pid, 0);
    // By the first solve's progress line bench has checked its folder (made
    // and removed it again), and the 2999 solves left take far longer than
    // this loop's step.
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::minutes(1);
    while (ReadFile(base + ".err").find("walkopt bench: ") ==
               std::string::npos &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill(pid, SIGINT);
    EXPECT_EQ(Wait(pid), 128 + SIGINT);
    EXPECT_NE(ReadFile(base + ".err")
                  .find("walkopt: interrupted; bench writes its tables only "
                        "after every solve, so this run's are not written\n"),
              std::string::npos)
        << ReadFile(base + ".err");
  }
  EXPECT_FALSE(fs::exists(parent + "/new"));
  EXPECT_TRUE(fs::is_directory(parent + "/existing"));
  EXPECT_TRUE(fs::is_empty(parent + "/existing"));
}

TEST(CliBenchTest, UnwritableFolderExitsWithThree) {
  const std::string file = Scratch("bench_not_a_folder");
  WriteFile(file, "a file, not a folder\n");
  const Outcome outcome = Walkopt({"bench", SmallStudy(), "--repeats", "1",
                                   "--backends", "sqp", "-o", file + "/bench"});
  EXPECT_EQ(outcome.exit_code, 3) << outcome.err;
  EXPECT_EQ(outcome.err.rfind("walkopt: error: ", 0), 0u) << outcome.err;
}

TEST(CliBenchTest, ThroughputComparesOneAndTwoThreads) {
  const std::string dir = Scratch("bench_throughput");
  const Outcome outcome =
      Walkopt({"bench", SmallStudy(), "--repeats", "1", "--backends", "sqp",
               "--throughput", "--quiet", "-o", dir});
  EXPECT_TRUE(outcome.exit_code == 0 || outcome.exit_code == 1) << outcome.err;
  EXPECT_TRUE(outcome.out.empty()) << "--quiet prints nothing on stdout";
  const std::vector<std::string> lines =
      Lines(ReadFile(dir + "/throughput.csv"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "threads,cases,failed,seconds,cases_per_second");
  EXPECT_EQ(lines[1].rfind("1,3,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("2,3,", 0), 0u) << lines[2];
  EXPECT_NE(ReadFile(dir + "/bench.md").find("Throughput ratio"),
            std::string::npos);
  // Both runs are ordinary results folders of the study runner.
  EXPECT_TRUE(fs::exists(dir + "/throughput-1/summary.csv"));
  EXPECT_TRUE(fs::exists(dir + "/throughput-2/summary.csv"));

  // A bench without --throughput into the same folder leaves no
  // throughput.csv of the earlier one beside its tables.
  const Outcome again = Walkopt({"bench", SmallStudy(), "--repeats", "1",
                                 "--backends", "sqp", "--quiet", "-o", dir});
  EXPECT_TRUE(again.exit_code == 0 || again.exit_code == 1) << again.err;
  EXPECT_TRUE(fs::exists(dir + "/bench.csv"));
  EXPECT_FALSE(fs::exists(dir + "/throughput.csv"));
  EXPECT_EQ(ReadFile(dir + "/bench.md").find("Throughput"), std::string::npos);
}

// bench.md says why each solve that did not converge stopped.
TEST(CliBenchTest, ListsTheReasonOfEverySolveThatDidNotConverge) {
  const std::string dir = Scratch("bench_not_converged");
  const Outcome outcome =
      Walkopt({"bench", SmallStudy(), "--repeats", "1", "--backends", "sqp",
               "--quiet", "--set", "solver.max_iterations=1", "-o", dir});
  EXPECT_EQ(outcome.exit_code, 1) << outcome.err;
  const std::string md = ReadFile(dir + "/bench.md");
  for (const char* id : {"A", "B", "C"}) {
    EXPECT_NE(md.find(std::string("\n- ") + id +
                      " (sqp): iteration_limit: stage 1/1 (restart 2): "
                      "iteration limit (1) reached"),
              std::string::npos)
        << md;
  }
}

TEST(CliBenchTest, AFolderInATablesPlaceExitsWithThree) {
  const std::string dir = Scratch("bench_folder_in_place");
  fs::create_directories(dir + "/bench.md");
  const Outcome outcome = Walkopt({"bench", SmallStudy(), "--repeats", "1",
                                   "--backends", "sqp", "-o", dir});
  EXPECT_EQ(outcome.exit_code, 3) << outcome.err;
  EXPECT_NE(outcome.err.find("a folder where walkopt writes a file"),
            std::string::npos)
      << outcome.err;
}

TEST(CliRunTest, CheckGradientsReportsEveryFamily) {
  const Outcome outcome = Walkopt(
      {"check-gradients", SmallStudy(), "--case", "B", "--points", "1"});
  // The exact derivatives pass at the default tolerance.
  EXPECT_EQ(outcome.exit_code, 0) << outcome.out << outcome.err;
  EXPECT_EQ(outcome.out.rfind("case B (2 points: the initial guess and 1 "
                              "random)\n",
                              0),
            0u)
      << outcome.out;
  EXPECT_NE(outcome.out.find("max rel error"), std::string::npos);
  for (const char* family :
       {"  friction ", "  objective ", "  lagrangian_hessian "}) {
    EXPECT_NE(outcome.out.find(family), std::string::npos) << family;
  }
  // Exit 1 exactly when some family is reported above the tolerance: at a
  // tolerance below the differences' own error every family fails.
  const Outcome strict =
      Walkopt({"check-gradients", SmallStudy(), "--case", "B", "--points", "1",
               "--tolerance", "1e-30"});
  EXPECT_EQ(strict.exit_code, 1) << strict.out;
  EXPECT_EQ(strict.out.find(" ok "), std::string::npos) << strict.out;
  const Outcome unknown =
      Walkopt({"check-gradients", SmallStudy(), "--case", "Z"});
  EXPECT_EQ(unknown.exit_code, 2);
}

}  // namespace
}  // namespace walkopt
