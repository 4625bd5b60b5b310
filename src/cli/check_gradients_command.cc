// `walkopt check-gradients`: the gradient battery of the configured problem
// (walking_step_gradients.h, from the walking-step module), case by case.
#include <cstdio>
#include <iostream>

#include "cli/cli.h"
#include "walkopt/config_error.h"
#include "walkopt/study.h"
#include "walkopt/walking_step_gradients.h"

namespace walkopt {
namespace cli {

int CheckGradientsCommand(const GradientArguments& arguments) {
  Study study;
  try {
    study = LoadStudy(arguments.config, arguments.overrides);
    PrintWarnings(study);
  } catch (const ConfigError& error) {
    PrintError(error.what());
    return kExitUsage;
  }
  if (!arguments.case_id.empty() && study.FindCase(arguments.case_id) < 0) {
    PrintError("--case '" + arguments.case_id + "': no such case in " +
               arguments.config + " (see `walkopt validate`)");
    return kExitUsage;
  }
  GradientCheckOptions check;
  check.num_random_points = arguments.random_points;
  check.seed = arguments.seed;
  bool all_pass = true;
  for (const StudyCase& c : study.cases) {
    if (!arguments.case_id.empty() && c.id != arguments.case_id) continue;
    GradientCheckReport report;
    if (!CheckWalkingStepGradients(c.options, check, &report)) {
      std::cout << "case " << c.id << ": cannot check: " << report.message
                << "\n";
      all_pass = false;
      continue;
    }
    if (report.num_points == 1) {
      std::cout << "case " << c.id << " (1 point: the initial guess)\n";
    } else {
      std::cout << "case " << c.id << " (" << report.num_points
                << " points: the initial guess and " << report.num_points - 1
                << " random)\n";
    }
    std::printf("  %-24s %14s  %-5s %s\n", "family", "max rel error", "",
                "worst at");
    for (const GradientFamilyError& family : report.families) {
      const bool pass = family.max_relative_error <= arguments.tolerance;
      all_pass = all_pass && pass;
      std::printf(
          "  %-24s %14.3e  %-5s %s%s\n", family.family.c_str(),
          family.max_relative_error, pass ? "ok" : "FAIL",
          family.worst_point == 0
              ? "initial guess"
              : ("random point " + std::to_string(family.worst_point)).c_str(),
          family.worst_entry.empty() ? ""
                                     : (", " + family.worst_entry).c_str());
    }
  }
  std::fflush(stdout);
  return all_pass ? kExitSuccess : kExitNotConverged;
}

}  // namespace cli
}  // namespace walkopt
