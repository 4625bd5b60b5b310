// Reading a results folder (docs/results.md) for the report: only the files
// `walkopt run` wrote, never a solver object, so `walkopt report DIR`
// redraws a report without solving again.
//
//   StudyReportData study;
//   std::string error;
//   if (!ReadStudyReportData("results/table1", &study, &error)) ...
//   for (const CaseReportData& c : study.cases)
//     if (c.drawable) ... c.trajectory.Column("lambda_y") ...
//
// A case that is missing or unreadable does not fail the study: it is kept
// with available = false and the reason in `problem`, so the report can say
// so; its period still comes from its config.yaml when that is there. A
// case whose solution.json reads but whose trajectory.csv or nodes.csv does
// not is available (its summary) but not drawable (its figures), with the
// reason in `problem` too. Only a folder without a readable study.json is
// an error.
#ifndef WALKOPT_REPORT_DATA_H_
#define WALKOPT_REPORT_DATA_H_

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace walkopt {

// A numeric CSV table with a header line; "nan", "inf", "-inf" and empty
// fields read as NaN/Inf/NaN.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  // Index of a column, -1 when absent.
  int Find(const std::string& name) const;
  // The values of a column; empty when absent.
  std::vector<double> Column(const std::string& name) const;
};

// False with "<name>:<line>: reason" for a file that is not such a table
// (no header, a duplicate column, a row of the wrong length, a field that
// is not a number).
bool ParseCsv(const std::string& text, const std::string& name, CsvTable* table,
              std::string* error);

// A link of the resolved model, as far as drawing needs it.
struct ReportLink {
  std::string name;
  int parent = -1;  // index of the parent link, -1: the stance ankle P0
  double length = 0.0;
  double mass = 0.0;
  double mass_position = 0.0;
  // Not yet written by results_writer.cc (see docs/report.md); read when
  // present so that a trunk model's swing thigh starts at the hip.
  bool attach_to_parent_proximal = false;
  int mirror = -1;  // index of the link it maps to at T, -1: itself
};

struct ReportIteration {
  int iteration = 0;
  double objective = 0.0;
  double primal_infeasibility = 0.0;
  double dual_infeasibility = 0.0;
};

// One solve of solution.json's `stages`: a continuation stage, a restart of
// one, a solve at a raised complementarity penalty, or one on a finer grid.
struct ReportStage {
  double contact_sharpness = 0.0;  // a
  double sliding_sharpness = 0.0;  // b
  double complementarity_penalty =
      std::numeric_limits<double>::quiet_NaN();  // pi (NaN: not recorded)
  int restart = 0;    // k: the k-th restart at this pi
  int num_nodes = 0;  // the grid solved on (0: not recorded)
  std::string termination_type;
  int num_iterations = 0;
  std::vector<ReportIteration> iterations;
};

struct CaseReportData {
  std::string id;
  bool available = false;       // solution.json read, with a motion
  bool drawable = false;        // and trajectory.csv and nodes.csv: the figures
  std::string problem;          // why not available, or not drawable
  bool in_other_shard = false;  // no results here: run by another shard

  // solution.json
  std::string fingerprint;  // of the config it was solved from
  std::string status;       // termination type
  std::string message;
  std::string warm_start_from;  // the id of the case it started from, or ""
  // Its config.yaml poses the seed's problem but for the period and the
  // guess's half step: the seed's biped (PlanarModel::SeedBiped(), every
  // parameter the same, whatever its name) and the seed's Table 1 setting
  // of every other task and contact key. Only then, at the period and half
  // step of the seed's case of its id, is it compared with the seed's Table
  // 1. False without a readable config.yaml.
  bool seed_problem = false;
  double configured_sl_guess = 0.0;  // task.sl_guess of its config.yaml
  int num_samples = 0;  // num_trajectory_samples: 0 without a solution
  bool converged = false;
  double period = 0.0, sl_guess = 0.0, sl_lower = 0.0, sl = 0.0, speed = 0.0;
  double tc = 0.0, tc_percent = 0.0, f0 = 0.0, cot = 0.0;
  double max_violation = 0.0, total_mass = 0.0, solve_seconds = 0.0;
  int iterations = 0;
  std::vector<std::pair<std::string, double>> violations;
  std::vector<std::pair<std::string, double>> swept;
  // The choice keys (solver.backend, model.name, ...) whose values differ
  // between the study's cases, as the case's config has them: swept too,
  // though the summaries have no column for them.
  std::vector<std::pair<std::string, std::string>> choices;
  std::vector<ReportStage> stages;

  // config: the model and the figures' parameters
  std::string model_name;
  double gravity = 9.81;
  std::vector<ReportLink> links;
  int tip_link = -1;
  double clearance_height = 0.0;
  double contact_threshold = 0.1;

  // trajectory.csv (fine grid) and nodes.csv (optimization nodes)
  CsvTable trajectory, nodes;
};

struct StudyReportData {
  std::string name;
  std::string source;
  std::vector<CaseReportData> cases;  // in study order
  std::vector<std::string> warnings;  // study.json's (Study::warnings)
};

bool ReadStudyReportData(const std::string& run_dir, StudyReportData* study,
                         std::string* error);

// Reads one case folder (cases/<id>); false, with the reason in `problem`,
// unless it is drawable.
bool ReadCaseReportData(const std::string& case_dir, const std::string& id,
                        CaseReportData* data);

}  // namespace walkopt

#endif  // WALKOPT_REPORT_DATA_H_
