// walkopt: a study, the unit that `walkopt run` executes.
//
// A study is a name and a list of fully resolved cases: each case is one
// walking-step optimization (WalkingStepOptions) with a deterministic id and
// the values of the keys that make it differ from the others. A YAML config
// (docs/config.md) describes the base options, an optional explicit `cases:`
// list of overrides and an optional `sweep:` (a cartesian `grid` and/or a
// `zip` of equally long lists over numeric keys); LoadStudy expands it:
//
//   walkopt::Study study = walkopt::LoadStudy("configs/table1.yaml", {});
//   for (const walkopt::StudyCase& c : study.cases) {
//     std::cout << c.id << ": T = " << c.options.task.period << " s\n";
//   }
//
// LoadStudy throws ConfigError (config_error.h) for every bad input; a Study
// it returns has passed every check, case by case.
//
// Order and ids are deterministic: explicit cases in file order, and inside
// each the sweep points with the first grid key varying slowest and the zip
// (one axis) fastest. A case named in `cases:` keeps its id ("A"), with a
// sweep its points are "A-000", "A-001", ...; unnamed cases are "case-000",
// "case-001", ... by position in the expanded list.
//
// Sharding splits the cases into N disjoint parts (ShardCaseIndices): every
// case is in exactly one shard, whatever N. With warm starts on, a case is
// warm-started from its neighbour along the last sweep axis (or from the
// previous case of a `cases:` list); such a chain is never split across
// shards, so a sharded run solves every case from exactly the same start as
// a single run does.
#ifndef WALKOPT_STUDY_H_
#define WALKOPT_STUDY_H_

#include <string>
#include <vector>

#include "walkopt/config_error.h"
#include "walkopt/walking_step_options.h"

namespace walkopt {

// One number or boolean key (1 or 0) that a case sets differently from the
// base config.
struct SweptValue {
  std::string key;  // "task.period", "model.links.right_shank.mass", ...
  double value = 0.0;
};

struct StudyCase {
  // 1 to 64 characters of [A-Za-z0-9_.-], not "." or "..", unique in the
  // study: the case's folder name.
  std::string id;
  WalkingStepOptions options;
  // Keys set by the case's `cases:` entry, then by the sweep, in that order.
  std::vector<SweptValue> swept;
  // Index in Study::cases of an earlier case to warm-start from, or -1
  // (always -1 when Study::warm_start is false).
  int warm_start_source = -1;
};

struct Study {
  std::string name;         // `name:`, default: the config file's stem
  std::string description;  // `description:`, free text
  std::string source;       // the config file as given
  std::string output_dir;   // `output.dir:`, default "results/<name>"
  bool warm_start = false;  // `warm_start:`
  std::vector<StudyCase> cases;
  // What the config allows but likely does not mean, one line each: cases
  // whose model's mirrored links differ (PlanarModel::IsSymmetric), grouped
  // by the difference.
  std::vector<std::string> warnings;

  // Index of the case with this id, or -1.
  int FindCase(const std::string& id) const;
  // Every case id valid and unique (StudyCase::id) and every
  // warm_start_source -1 or an earlier case's index; else false with the
  // reason. LoadStudy's studies are; RunStudy refuses one that is not.
  bool IsValid(std::string* error) const;
};

// Loads and validates a study config. `overrides` are `key.path=value`
// strings (the CLI's --set), applied last to every case; overriding a key
// that the `cases:` list or the sweep sets is an error. Throws ConfigError.
Study LoadStudy(const std::string& path,
                const std::vector<std::string>& overrides);
// The same from text in memory; `source` names it in error messages.
Study LoadStudyFromString(const std::string& yaml_text,
                          const std::string& source,
                          const std::vector<std::string>& overrides);

// The resolved config of one case as a YAML study file of its own: the
// complete model and every option written out, and `cases: [{id: <id>}]`,
// so that `walkopt run` on it reruns exactly that case under the same id.
std::string CaseConfigYaml(const Study& study, const StudyCase& study_case);
// The same options as one JSON object (for solution.json).
std::string CaseConfigJson(const StudyCase& study_case);

// The K-th of N disjoint parts of a study; index is 1-based (1 <= K <= N).
struct Shard {
  int index = 1;
  int count = 1;
  // 1 <= index <= count; else false with the reason.
  bool IsValid(std::string* error) const;
};

// Parses "K/N" (1 <= K <= N). False, with a message, otherwise.
bool ParseShard(const std::string& text, Shard* shard, std::string* error);
// The shard of a Slurm job array task: SLURM_ARRAY_TASK_ID,
// SLURM_ARRAY_TASK_COUNT and, when set, SLURM_ARRAY_TASK_MIN and
// SLURM_ARRAY_TASK_STEP (so --array=1-8 and --array=0-14:2 both work).
// Returns false with *error empty when the variables are not set, and false
// with a message when they are set but inconsistent.
bool ShardFromEnvironment(Shard* shard, std::string* error);

// The indices (in study order) of the cases of `shard`. Cases are dealt
// round-robin, or whole warm-start chains when they are linked, so that
// every index appears in exactly one shard. Throws std::invalid_argument
// for a shard that is not valid.
std::vector<int> ShardCaseIndices(const Study& study, const Shard& shard);

}  // namespace walkopt

#endif  // WALKOPT_STUDY_H_
