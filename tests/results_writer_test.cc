// The results layer: atomic files, exact number round trips, solution.json
// written and read back, and merge equal to a single write.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "folder_lock.h"
#include "json_writer.h"
#include "number_format.h"
#include "walkopt/config_error.h"
#include "walkopt/results.h"
#include "walkopt/study.h"

namespace walkopt {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/results_writer_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    names.push_back(fs::relative(entry.path(), dir).string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(NumberFormatTest, EveryDoubleRoundTrips) {
  std::mt19937_64 random(42);
  std::vector<double> values = {0.0,       -0.0,
                                0.1,       0.4,
                                1.0 / 3.0, 1e-300,
                                5e-324,    1.7976931348623157e308,
                                -2.5e-8,   123456789012345678.0};
  for (int i = 0; i < 20000; ++i) {
    uint64_t bits = random();
    double value;
    std::memcpy(&value, &bits, sizeof(value));
    if (std::isfinite(value)) values.push_back(value);
  }
  std::uniform_real_distribution<double> uniform(-10.0, 10.0);
  for (int i = 0; i < 20000; ++i) values.push_back(uniform(random));
  for (double value : values) {
    const std::string text = FormatDouble(value);
    double back = 0.0;
    ASSERT_TRUE(ParseDouble(text, &back)) << text;
    EXPECT_EQ(std::memcmp(&back, &value, sizeof(double)), 0) << text;
  }
  EXPECT_EQ(FormatDouble(80.0), "80");
  EXPECT_EQ(FormatDouble(0.4), "0.4");
  EXPECT_EQ(FormatDouble(1e-8), "1e-08");
  EXPECT_EQ(FormatDouble(-0.0), "-0");
  EXPECT_EQ(FormatDouble(std::nan("")), "nan");
  EXPECT_EQ(FormatDouble(-HUGE_VAL), "-inf");
}

TEST(AtomicWriteTest, WritesReplacesAndLeavesNoTemporary) {
  const std::string dir = FreshDir("atomic");
  const std::string path = dir + "/file.csv";
  WriteFileAtomically(path, "first\n");
  EXPECT_EQ(ReadWholeFile(path), "first\n");
  const std::string big(1 << 20, 'x');
  WriteFileAtomically(path, big);
  EXPECT_EQ(ReadWholeFile(path), big);
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"file.csv"}));
}

TEST(AtomicWriteTest, FailureThrowsAndKeepsTheOldState) {
  const std::string dir = FreshDir("atomic_failure");
  WriteFileAtomically(dir + "/plain", "a file\n");
  // A folder in the way of the rename: the write fails, the folder stays,
  // no temporary is left.
  fs::create_directories(dir + "/target");
  EXPECT_THROW(WriteFileAtomically(dir + "/target", "data"), IoError);
  EXPECT_TRUE(fs::is_directory(dir + "/target"));
  // A parent that is a regular file.
  try {
    WriteFileAtomically(dir + "/plain/child", "data");
    FAIL() << "no error";
  } catch (const IoError& error) {
    EXPECT_NE(std::string(error.what()).find(dir + "/plain/"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(MakeDirectories(dir + "/plain/sub"), IoError);
  EXPECT_EQ(ReadWholeFile(dir + "/plain"), "a file\n");
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"plain", "target"}));
}

TEST(AtomicWriteTest, ErrorsNameTheTargetAndTheReason) {
  const std::string dir = FreshDir("atomic_reasons");
  fs::create_directories(dir + "/target");
  try {
    WriteFileAtomically(dir + "/target", "data");
    FAIL() << "no error";
  } catch (const IoError& error) {
    EXPECT_EQ(std::string(error.what()),
              "cannot write '" + dir + "/target': Is a directory");
  }
  // A folder where a file is read: the reason, not std::ios_base::failure.
  try {
    ReadWholeFile(dir + "/target");
    FAIL() << "no error";
  } catch (const IoError& error) {
    EXPECT_EQ(std::string(error.what()),
              "cannot read '" + dir + "/target': Is a directory");
  }
  EXPECT_THROW(ReadWholeFile(dir + "/missing"), IoError);
  EXPECT_THROW(ReadWholeFile("/dev/null"), IoError);  // not a regular file
  // A FIFO is refused, not waited on for a writer.
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  EXPECT_THROW(ReadWholeFile(dir + "/fifo"), IoError);
}

TEST(AtomicWriteTest, PrepareRemovesTemporariesOfAKilledRun) {
  const std::string dir = FreshDir("stale");
  fs::create_directories(dir + "/cases/A");
  std::ofstream(dir + "/cases/A/.trajectory.csv.tmp.123.0") << "partial";
  std::ofstream(dir + "/.summary.csv.tmp.9.1") << "partial";
  std::ofstream(dir + "/cases/A/nodes.csv") << "t\n";
  RunFolder(dir).Prepare();
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"cases", "cases/A",
                                                    "cases/A/nodes.csv"}));
}

TEST(AtomicWriteTest, RemoveSummariesLeavesNoneOfAnEarlierRun) {
  const std::string dir = FreshDir("earlier");
  fs::create_directories(dir + "/cases/A");
  for (const char* name :
       {"summary.csv", "summary.md", "summary.json", "report.html"}) {
    std::ofstream(dir + "/" + name) << "earlier run";
  }
  std::ofstream(dir + "/cases/A/nodes.csv") << "t\n";
  RunFolder(dir).RemoveSummaries();
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"cases", "cases/A",
                                                    "cases/A/nodes.csv"}));
  RunFolder(dir).RemoveSummaries();  // nothing left to remove
}

// A folder where a summary goes fails the removal before any summary of
// the earlier run is gone.
TEST(AtomicWriteTest, RemoveSummariesRemovesNothingWhenOneIsAFolder) {
  const std::string dir = FreshDir("folder_in_the_way");
  for (const char* name : {"summary.csv", "summary.md", "summary.json"}) {
    std::ofstream(dir + "/" + name) << "earlier run";
  }
  fs::create_directories(dir + "/report.html/inside");
  EXPECT_THROW(RunFolder(dir).RemoveSummaries(), IoError);
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{
                              "report.html", "report.html/inside",
                              "summary.csv", "summary.json", "summary.md"}));
}

TEST(JsonWriterTest, OutputIsValidJsonThatReadsBack) {
  JsonWriter json;
  json.BeginObject();
  json.Field("text",
             std::string("quote \" backslash \\ newline \n tab \t \x01"));
  json.Field("number", 0.1);
  json.Field("nan", std::nan(""));
  json.Field("integer", 42);
  json.Field("flag", true);
  json.Key("empty_object");
  json.BeginObject();
  json.EndObject();
  json.Key("empty_array");
  json.BeginArray();
  json.EndArray();
  json.Key("numbers");
  json.NumberArray({1.5, -2.0, std::nan("")});
  json.Key("nested");
  json.Raw("{\n  \"a\": 1\n}\n");
  json.EndObject();
  const YAML::Node root = YAML::Load(json.str());
  EXPECT_EQ(root["text"].as<std::string>(),
            "quote \" backslash \\ newline \n tab \t \x01");
  EXPECT_EQ(root["number"].as<double>(), 0.1);
  EXPECT_TRUE(root["nan"].IsNull());
  EXPECT_EQ(root["integer"].as<int>(), 42);
  EXPECT_TRUE(root["flag"].as<bool>());
  EXPECT_TRUE(root["empty_object"].IsMap());
  EXPECT_EQ(root["empty_array"].size(), 0u);
  EXPECT_EQ(root["numbers"].size(), 3u);
  EXPECT_TRUE(root["numbers"][2].IsNull());
  EXPECT_EQ(root["nested"]["a"].as<int>(), 1);
}

// A result as SolveWalkingStep fills it, with awkward numbers.
WalkingStepResult MakeResult(const StudyCase& c, unsigned seed, bool success) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  WalkingStepResult r;
  r.termination_type =
      success ? TerminationType::kConverged : TerminationType::kIterationLimit;
  r.message = success ? "KKT point" : "iteration limit \"3000\" reached";
  r.total_mass = c.options.model.total_mass();
  r.sl_lower = c.options.task.min_speed * c.options.task.period;
  r.sl = r.sl_lower + u(random) / 3.0;
  r.speed = r.sl / c.options.task.period;
  r.contact_time = success ? 0.8 * c.options.task.period : std::nan("");
  r.contact_time_percent = success ? 80.0 : std::nan("");
  r.f0 = u(random) * 1e-3;
  r.cot = u(random);
  r.max_violation = 1e-9 * u(random);
  r.violations = {{"dynamics", 1e-10 * u(random)}, {"friction_cone", 0.0}};
  for (int s = 0; s < c.options.continuation.stages; ++s) {
    ContinuationStage stage;
    stage.contact_sharpness = 1e3 * (s + 1);
    stage.sliding_sharpness = 20.0 * (s + 1);
    stage.summary.backend = "sqp";
    stage.summary.termination_type = r.termination_type;
    stage.summary.num_iterations = 10 + s;
    for (int k = 0; k < 4; ++k) {
      stage.summary.x.push_back(u(random) - 0.5);
      stage.summary.constraint_multipliers.push_back(u(random) * 1e5);
      stage.summary.bound_multipliers.push_back(-u(random));
      IterationSummary it;
      it.iteration = k;
      it.objective = u(random);
      it.note = k == 2 ? "soc" : "";
      stage.summary.iterations.push_back(it);
    }
    r.stages.push_back(stage);
  }
  r.x = r.stages.back().summary.x;
  const int n = c.options.model.num_coordinates();
  for (int i = 0; i < c.options.task.num_nodes; ++i) {
    TrajectorySample sample;
    sample.t = c.options.task.period * i / (c.options.task.num_nodes - 1);
    for (int j = 0; j < n; ++j) {
      sample.q.push_back(u(random));
      sample.qd.push_back(u(random));
      sample.qdd.push_back(u(random));
      sample.tau.push_back(u(random));
    }
    sample.lambda_y = u(random) * 100.0;
    r.nodes.push_back(sample);
  }
  r.trajectory = r.nodes;
  r.solve_seconds = u(random);
  return r;
}

Study FiveCaseStudy() {
  return LoadStudyFromString(
      "name: five\nwarm_start: true\n"
      "task: {num_nodes: 5, num_control_points: 5}\nsweep:\n  zip:\n"
      "    task.period: [0.4, 0.45, 0.5, 0.55, 0.6]\n",
      "five.yaml", {});
}

TEST(RunFolderTest, SolutionJsonRoundTripsExactly) {
  const Study study = FiveCaseStudy();
  const std::string dir = FreshDir("round_trip");
  RunFolder folder(dir);
  folder.Prepare();
  for (int i = 0; i < 2; ++i) {
    const StudyCase& c = study.cases[i];
    const WalkingStepResult result = MakeResult(c, 7 + i, i == 0);
    folder.WriteCase(study, i, result, "iter objective\n", c.warm_start_source);
    StoredCase stored;
    std::string error;
    ASSERT_TRUE(folder.ReadCase(c.id, &stored, &error)) << error;
    EXPECT_EQ(SummaryCsv({stored.row}),
              SummaryCsv({MakeSummaryRow(c, result)}));
    EXPECT_EQ(SummaryJson("s", {stored.row}),
              SummaryJson("s", {MakeSummaryRow(c, result)}));
    EXPECT_EQ(stored.row.success, i == 0);
    EXPECT_EQ(stored.fingerprint, CaseFingerprint(study, i));
    EXPECT_EQ(stored.warm_start.x, result.x);
    EXPECT_EQ(stored.warm_start.constraint_multipliers,
              result.stages.back().summary.constraint_multipliers);
    EXPECT_EQ(stored.warm_start.bound_multipliers,
              result.stages.back().summary.bound_multipliers);
    if (i == 1) {
      EXPECT_TRUE(std::isnan(stored.row.tc));
    }
  }
  EXPECT_EQ(
      Listing(dir + "/cases/case-000"),
      (std::vector<std::string>{"config.yaml", "nodes.csv", "solution.json",
                                "solver.log", "trajectory.csv"}));
  EXPECT_EQ(ReadWholeFile(dir + "/cases/case-000/solver.log"),
            "iter objective\n");
  std::string error;
  StoredCase stored;
  EXPECT_FALSE(folder.ReadCase("case-004", &stored, &error));
  // A case that lost one of its files did not finish; one whose
  // solution.json cannot be read is an I/O failure.
  fs::remove(dir + "/cases/case-001/nodes.csv");
  EXPECT_FALSE(folder.ReadCase("case-001", &stored, &error));
  EXPECT_EQ(error, dir + "/cases/case-001/nodes.csv is missing or not a file");
  fs::remove(dir + "/cases/case-000/solution.json");
  fs::create_directories(dir + "/cases/case-000/solution.json");
  EXPECT_THROW(folder.ReadCase("case-000", &stored, &error), IoError);
}

TEST(RunFolderTest, StoredStudyNameIsStudyJsonsName) {
  const Study study = FiveCaseStudy();
  const std::string dir = FreshDir("stored_name");
  RunFolder folder(dir);
  EXPECT_EQ(folder.StoredStudyName(), "");
  folder.WriteManifest(study, {1, 1}, {0, 1});
  EXPECT_EQ(folder.StoredStudyName(), study.name);
  fs::remove(dir + "/study.json");
  fs::create_directories(dir + "/study.json");
  EXPECT_THROW(folder.StoredStudyName(), IoError);
}

TEST(RunFolderTest, SolutionJsonHoldsEveryResultField) {
  const Study study = FiveCaseStudy();
  const std::string dir = FreshDir("fields");
  RunFolder folder(dir);
  const WalkingStepResult result = MakeResult(study.cases[1], 3, true);
  folder.WriteCase(study, 1, result, "", /*warm_started_from=*/0);
  const YAML::Node root = YAML::LoadFile(folder.SolutionPath("case-001"));
  for (const char* key : {"termination_type",
                          "message",
                          "total_mass",
                          "sl",
                          "sl_lower",
                          "speed",
                          "contact_time",
                          "contact_time_percent",
                          "f0",
                          "cot",
                          "max_violation",
                          "violations",
                          "stages",
                          "x",
                          "solve_seconds",
                          "config",
                          "summary",
                          "warm_start_from",
                          "fingerprint",
                          "nodes",
                          "trajectory"}) {
    EXPECT_TRUE(root[key].IsDefined()) << key;
  }
  EXPECT_EQ(root["message"].as<std::string>(), result.message);
  EXPECT_EQ(root["total_mass"].as<double>(), 20.0);
  EXPECT_EQ(root["warm_start_from"].as<std::string>(), "case-000");
  EXPECT_EQ(root["violations"]["dynamics"].as<double>(),
            result.violations[0].max_violation);
  ASSERT_EQ(root["stages"].size(), result.stages.size());
  const YAML::Node last = root["stages"][result.stages.size() - 1];
  EXPECT_EQ(last["contact_sharpness"].as<double>(),
            result.stages.back().contact_sharpness);
  EXPECT_EQ(last["summary"]["iterations"].size(), 4u);
  EXPECT_EQ(last["summary"]["iterations"][2]["note"].as<std::string>(), "soc");
  EXPECT_EQ(root["config"]["task"]["period"].as<double>(), 0.45);
  EXPECT_EQ(root["config"]["model"]["links"].size(), 4u);
  // The resolved config next to it reloads to the same case.
  const Study again =
      LoadStudy(folder.CaseDir("case-001") + "/config.yaml", {});
  EXPECT_EQ(CaseConfigJson(again.cases[0]), CaseConfigJson(study.cases[1]));
  // ... as a study of its own, whose default folder is not the study's.
  EXPECT_EQ(again.name, study.name + "-case-001");
  EXPECT_NE(again.output_dir, study.output_dir);
}

TEST(TrajectoryCsvTest, ColumnsAreNamedAfterTheModel) {
  const std::vector<std::string> columns =
      TrajectoryColumns(PlanarModel::SeedBiped());
  std::string header;
  for (const std::string& c : columns)
    header += (header.empty() ? "" : ",") + c;
  EXPECT_EQ(header,
            "t,q_x0,q_y0,q_rot0,q_right_shank,q_right_thigh,q_left_thigh,"
            "q_left_shank,qd_x0,qd_y0,qd_rot0,qd_right_shank,qd_right_thigh,"
            "qd_left_thigh,qd_left_shank,qdd_x0,qdd_y0,qdd_rot0,"
            "qdd_right_shank,qdd_right_thigh,qdd_left_thigh,qdd_left_shank,"
            "tau_x0,tau_y0,tau_rot0,tau_right_shank,tau_right_thigh,"
            "tau_left_thigh,tau_left_shank,lambda_x,lambda_y,foot_x,foot_y,"
            "foot_xd,foot_yd,clearance,com_x,com_y,kinetic_energy");
  const Study study = FiveCaseStudy();
  const WalkingStepResult result = MakeResult(study.cases[0], 1, true);
  const std::string csv =
      TrajectoryCsv(study.cases[0].options.model, result.nodes);
  std::istringstream in(csv);
  std::string line;
  int rows = -1;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','),
              static_cast<long>(columns.size()) - 1);
    if (rows == 2) {
      double q0 = 0.0;
      const size_t first = line.find(',');
      ASSERT_TRUE(ParseDouble(
          line.substr(first + 1, line.find(',', first + 1) - first - 1), &q0));
      EXPECT_EQ(q0, result.nodes[1].q[0]);
    }
  }
  EXPECT_EQ(rows, 5);
}

TEST(SummaryTest, CsvHasTheDocumentedColumns) {
  EXPECT_EQ(SummaryCsv({}),
            "case,period,sl_guess,sl_lower,sl,speed,tc,tc_percent,f0,cot,"
            "status,iterations,solve_seconds,max_violation\n");
}

// Writes the cases `indices` of `study` into `dir` as one run would.
std::vector<SummaryRow> WriteRun(const Study& study, const std::string& dir,
                                 const Shard& shard) {
  RunFolder folder(dir);
  folder.Prepare();
  const std::vector<int> indices = ShardCaseIndices(study, shard);
  folder.WriteManifest(study, shard, indices);
  std::vector<SummaryRow> rows;
  for (int i : indices) {
    const WalkingStepResult result =
        MakeResult(study.cases[i], 100 + i, i != 3);
    folder.WriteCase(study, i, result, "log of " + study.cases[i].id + "\n",
                     study.cases[i].warm_start_source);
    rows.push_back(MakeSummaryRow(study.cases[i], result));
  }
  folder.WriteSummaries(study.name, rows);
  return rows;
}

// The problem of the ConfigError that `write` throws, "" when none.
template <class Write>
std::string ConfigProblem(Write write) {
  try {
    write();
  } catch (const ConfigError& error) {
    return error.problem();
  }
  return "";
}

// A run of a study of two cases (two periods) into `dir`.
void WriteTwoCaseRun(const std::string& dir) {
  const Study study = LoadStudyFromString(
      "name: two\nsweep:\n  grid:\n    task.period: [0.4, 0.5]\n",
      "two.yaml", {});
  WriteRun(study, dir, {1, 1});
}

// Another process's lock on a folder: a flock through a descriptor of its
// own, which conflicts with FolderLock's as another process's would.
class ForeignLock {
 public:
  explicit ForeignLock(const std::string& folder)
      : fd_(::open(folder.c_str(), O_RDONLY | O_DIRECTORY)) {
    EXPECT_GE(fd_, 0);
    EXPECT_EQ(::flock(fd_, LOCK_EX | LOCK_NB), 0);
  }
  ~ForeignLock() { ::close(fd_); }
  // Whether a foreign process could take the lock now.
  static bool Free(const std::string& folder) {
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
    const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    ::close(fd);
    return free;
  }

 private:
  int fd_;
};

// A folder another process holds is refused to merge before anything in it
// changes; once that process is done it is free.
TEST(FolderLockTest, AFolderAnotherProcessHoldsIsRefused) {
  const std::string base = FreshDir("folder_lock");
  WriteTwoCaseRun(base + "/a");
  const std::string out = base + "/out";
  fs::create_directories(out);
  {
    const ForeignLock other(out);
    EXPECT_EQ(ConfigProblem([&] { FolderLock mine(out); }), "folder in use");
    EXPECT_EQ(ConfigProblem([&] { MergeRuns({base + "/a"}, out); }),
              "folder in use");
    EXPECT_TRUE(fs::is_empty(out));
  }
  EXPECT_EQ(MergeRuns({base + "/a"}, out).size(), 2u);
  EXPECT_TRUE(ForeignLock::Free(out));
  // A file where the folder belongs is left to CheckOwner to refuse.
  std::ofstream(base + "/file") << "x";
  EXPECT_NO_THROW(FolderLock(base + "/file"));
}

// A merge that stops part way (here: a file where a case folder belongs)
// leaves no summaries of an earlier merge beside the cases it copied.
TEST(MergeTest, AStoppedMergeLeavesNoEarlierSummaries) {
  const std::string base = FreshDir("merge_stopped");
  WriteTwoCaseRun(base + "/a");
  const std::string out = base + "/out";
  ASSERT_EQ(MergeRuns({base + "/a"}, out).size(), 2u);
  ASSERT_TRUE(fs::exists(out + "/summary.csv"));
  fs::remove_all(out + "/cases/case-001");
  std::ofstream(out + "/cases/case-001") << "not a folder";
  EXPECT_THROW(MergeRuns({base + "/a"}, out), IoError);
  for (const char* name : {"/summary.csv", "/summary.md", "/summary.json"}) {
    EXPECT_FALSE(fs::exists(out + name)) << name;
  }
}

// RemoveRun takes what a run wrote, and nothing of the user's: a file
// beside the results refuses the removal before anything goes, and one in
// cases/ stays.
TEST(RunFolderTest, RemoveRunTakesOnlyTheRunsFiles) {
  const std::string dir = FreshDir("remove_run");
  WriteTwoCaseRun(dir);
  std::ofstream(dir + "/notes.txt") << "mine";
  const RunFolder folder(dir);
  EXPECT_EQ(ConfigProblem([&] { folder.RemoveRun(); }),
            "not only walkopt's results");
  EXPECT_TRUE(fs::exists(dir + "/study.json"));
  EXPECT_TRUE(fs::exists(folder.SolutionPath("case-000")));
  fs::remove(dir + "/notes.txt");
  std::ofstream(dir + "/cases/mine.txt") << "mine";
  folder.RemoveRun();
  std::vector<std::string> left;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    left.push_back(fs::relative(entry.path(), dir).string());
  }
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"cases", "cases/mine.txt"}));
}

// Within one process the lock nests (the command line holds it over a run
// and its report, RunStudy again), whatever path names the folder, and is
// released with its last holder; folders it created go again on request.
TEST(FolderLockTest, NestsWithinAProcessAndIsReleasedWithItsLastHolder) {
  const std::string base = FreshDir("folder_lock_nested");
  const std::string out = base + "/made/out";
  {
    FolderLock outer(out);
    EXPECT_TRUE(fs::is_directory(out));
    EXPECT_FALSE(ForeignLock::Free(out));
    {
      const FolderLock inner(base + "/made/../made/out/");
      EXPECT_FALSE(ForeignLock::Free(out));
    }
    EXPECT_FALSE(ForeignLock::Free(out));
    outer.RemoveCreatedFolders();
    EXPECT_FALSE(fs::exists(base + "/made"));
  }
  fs::create_directories(out);
  EXPECT_TRUE(ForeignLock::Free(out));
  // Without `create` a missing folder is neither made nor locked.
  EXPECT_NO_THROW(FolderLock(base + "/missing", /*create=*/false));
  EXPECT_FALSE(fs::exists(base + "/missing"));
}

// Only walkopt's own temporaries are removed by a run's start: a user's
// hidden file that contains ".tmp." stays, and a temporary that a run
// killed as it wrote study.json left does not make the folder foreign.
TEST(FolderLockTest, OnlyWalkoptsTemporariesAreRemoved) {
  const Study study = LoadStudyFromString("name: temps\n", "temps.yaml", {});
  const std::string dir = FreshDir("temporaries");
  fs::create_directories(dir + "/cases/mine/data");
  for (const char* name : {"/cases/.notes.tmp.txt", "/cases/mine/.backup.tmp.1",
                           "/cases/.x.tmp.12a.3",
                           "/cases/mine/data/.a.tmp.1.2", "/cases/..tmp.1.2"}) {
    std::ofstream(dir + name) << "mine";
  }
  std::ofstream(dir + "/.study.json.tmp.123.0") << "{";
  std::ofstream(dir + "/cases/mine/.nodes.csv.tmp.123.1") << "a,b";
  RunFolder folder(dir);
  EXPECT_NO_THROW(folder.CheckOwner(study.name));
  folder.Prepare();
  EXPECT_FALSE(fs::exists(dir + "/.study.json.tmp.123.0"));
  EXPECT_FALSE(fs::exists(dir + "/cases/mine/.nodes.csv.tmp.123.1"));
  // Even walkopt's pattern stays in a folder walkopt never writes.
  for (const char* name : {"/cases/.notes.tmp.txt", "/cases/mine/.backup.tmp.1",
                           "/cases/.x.tmp.12a.3",
                           "/cases/mine/data/.a.tmp.1.2", "/cases/..tmp.1.2"}) {
    EXPECT_TRUE(fs::exists(dir + name)) << name;
  }
}

TEST(MergeTest, ShardsMergeToTheSingleRun) {
  const Study study = LoadStudyFromString(
      "name: m\ntask: {num_nodes: 4, num_control_points: 4}\nsweep:\n  grid:\n "
      "   task.period: [0.4, "
      "0.5, 0.6]\n    contact.mu_static: [0.7, 0.9]\n",
      "m.yaml", {});
  const std::string base = FreshDir("merge");
  WriteRun(study, base + "/single", {1, 1});
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(base + "/shard" + std::to_string(k));
    WriteRun(study, shards.back(), {k, 3});
  }
  const std::vector<SummaryRow> rows = MergeRuns(shards, base + "/merged");
  EXPECT_EQ(rows.size(), 6u);
  for (const char* file :
       {"summary.csv", "summary.md", "summary.json", "study.json",
        "cases/case-004/solution.json", "cases/case-004/trajectory.csv",
        "cases/case-004/solver.log"}) {
    EXPECT_EQ(ReadWholeFile(base + "/merged/" + file),
              ReadWholeFile(base + "/single/" + file))
        << file;
  }
  EXPECT_EQ(Listing(base + "/merged"), Listing(base + "/single"));
}

TEST(MergeTest, RefusesIncompleteOrForeignFolders) {
  const Study study = LoadStudyFromString(
      "name: five\nsweep:\n  grid:\n    task.period: [0.4, 0.5, 0.6]\n",
      "five.yaml", {});
  const std::string base = FreshDir("merge_bad");
  WriteRun(study, base + "/a", {1, 2});
  try {
    MergeRuns({base + "/a"}, base + "/out");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.problem(), "incomplete merge");
    EXPECT_EQ(error.found(),
              "1 of 3 cases missing from every folder "
              "(case-001)");
  }
  EXPECT_FALSE(fs::exists(base + "/out"));
  try {
    MergeRuns({base + "/a", base + "/./a"}, base + "/out");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.problem(), "a folder given twice");
  }
  const Study other = LoadStudyFromString("name: other\n", "o.yaml", {});
  WriteRun(other, base + "/b", {1, 1});
  try {
    MergeRuns({base + "/a", base + "/b"}, base + "/out");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.problem(), "runs of different studies");
  }
  EXPECT_THROW(MergeRuns({base + "/nothing"}, base + "/out"), ConfigError);
  // Files that exist but cannot be read: I/O failures, not missing shards.
  WriteRun(study, base + "/c", {1, 1});
  fs::remove(base + "/c/cases/case-001/solution.json");
  fs::create_directories(base + "/c/cases/case-001/solution.json");
  EXPECT_THROW(MergeRuns({base + "/c"}, base + "/out"), IoError);
  fs::remove(base + "/c/study.json");
  fs::create_directories(base + "/c/study.json");
  EXPECT_THROW(MergeRuns({base + "/c"}, base + "/out"), IoError);
  EXPECT_FALSE(fs::exists(base + "/out"));
}

std::string MergeError(const std::vector<std::string>& inputs,
                       const std::string& output) {
  try {
    MergeRuns(inputs, output);
  } catch (const IoError& error) {
    return error.what();
  }
  return "no IoError";
}

// A case that is there but broken is named with its file; a study.json
// that walkopt did not write is refused before anything is written, its
// case ids above all, which become folder names under the output.
TEST(MergeTest, NamesBrokenCasesAndRefusesForeignManifests) {
  const Study study = LoadStudyFromString(
      "name: three\nsweep:\n  grid:\n    task.period: [0.4, 0.5, 0.6]\n",
      "three.yaml", {});
  const std::string base = FreshDir("merge_broken");
  WriteRun(study, base + "/a", {1, 1});
  const std::string out = base + "/out";
  const std::string nodes = base + "/a/cases/case-001/nodes.csv";
  fs::remove(nodes);
  EXPECT_EQ(MergeError({base + "/a"}, out),
            "case 'case-001' cannot be merged: " + nodes +
                " is missing or not a file");
  WriteRun(study, base + "/a", {1, 1});
  const std::string solution = base + "/a/cases/case-002/solution.json";
  std::ofstream(solution) << "{\"summary\": [1,";
  EXPECT_EQ(MergeError({base + "/a"}, out)
                .rfind("case 'case-002' cannot be merged: " + solution +
                           ":1:",
                       0),
            0u)
      << MergeError({base + "/a"}, out);
  EXPECT_NE(MergeError({base + "/a"}, out).find(": not valid JSON: "),
            std::string::npos);
  // Valid JSON of another layout: a summary that is no object.
  std::ofstream(solution) << "{\"case\": \"case-002\", \"summary\": [1]}";
  EXPECT_NE(MergeError({base + "/a"}, out)
                .find(solution + ": not laid out as walkopt writes it"),
            std::string::npos)
      << MergeError({base + "/a"}, out);
  EXPECT_FALSE(fs::exists(out));

  WriteRun(study, base + "/b", {1, 1});
  const std::string manifest = base + "/b/study.json";
  const std::string text = ReadWholeFile(manifest);
  std::string traversal = text;
  const size_t id = traversal.find("\"case-000\"");
  ASSERT_NE(id, std::string::npos);
  traversal.replace(id, 10, "\"../../X\"");
  std::ofstream(manifest) << traversal;
  EXPECT_EQ(MergeError({base + "/b"}, out),
            manifest +
                ": bad or duplicate case id '../../X' (allowed: 1 to 64 "
                "letters, digits, '_', '-', '.', other than '.' and '..', "
                "once each)");
  std::ofstream(manifest) << "";
  EXPECT_EQ(MergeError({base + "/b"}, out),
            manifest +
                ": not a study.json written by walkopt run (empty, or "
                "not an object)");
  std::ofstream(manifest) << "{\"study\": \"three\"}";
  EXPECT_EQ(MergeError({base + "/b"}, out),
            manifest +
                ": not a study.json written by walkopt run (no "
                "'source' entry)");
  std::string not_a_list = text;
  const size_t cases = not_a_list.find("\"cases\": [");
  ASSERT_NE(cases, std::string::npos);
  not_a_list.replace(cases, 10, "\"cases\": 5, \"unused\": [");
  std::ofstream(manifest) << not_a_list;
  EXPECT_EQ(MergeError({base + "/b"}, out),
            manifest +
                ": not a study.json written by walkopt run ('cases' "
                "is not a list)");
  // A file where a case folder, or the folder of the cases, belongs.
  std::ofstream(manifest) << text;
  fs::remove_all(base + "/b/cases/case-001");
  std::ofstream(base + "/b/cases/case-001") << "a file\n";
  EXPECT_EQ(MergeError({base + "/b"}, out),
            base + "/b/cases/case-001 is a file, not a folder of cases");
  fs::remove_all(base + "/b/cases");
  std::ofstream(base + "/b/cases") << "a file\n";
  EXPECT_EQ(MergeError({base + "/b"}, out),
            base + "/b/cases is a file, not a folder of cases");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(base + "/X"));
}

TEST(MergeTest, RefusesACaseSolvedFromAnotherConfig) {
  const Study study = LoadStudyFromString(
      "name: two\nsweep:\n  grid:\n    task.period: [0.4, 0.5]\n", "two.yaml",
      {});
  const std::string base = FreshDir("merge_foreign");
  WriteRun(study, base + "/a", {1, 1});
  // As a run of another config stopped after rewriting study.json leaves
  // it: case-001 still holds the old config's solution.
  const std::string solution = base + "/a/cases/case-001/solution.json";
  const std::string text = ReadWholeFile(solution);
  const std::string fingerprint = CaseFingerprint(study, 1);
  ASSERT_NE(text.find(fingerprint), std::string::npos);
  std::string edited = text;
  edited.replace(edited.find(fingerprint), fingerprint.size(),
                 std::string(fingerprint.size(), '0'));
  std::ofstream(solution) << edited;
  try {
    MergeRuns({base + "/a"}, base + "/out");
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.problem(), "results of another config");
    EXPECT_EQ(error.location().source, solution);
  }
  EXPECT_FALSE(fs::exists(base + "/out"));
  // A second folder with the right solution is taken instead.
  WriteRun(study, base + "/b", {1, 1});
  EXPECT_EQ(MergeRuns({base + "/a", base + "/b"}, base + "/out").size(), 2u);
  EXPECT_EQ(ReadWholeFile(base + "/out/cases/case-001/solution.json"),
            ReadWholeFile(base + "/b/cases/case-001/solution.json"));
}

}  // namespace
}  // namespace walkopt
