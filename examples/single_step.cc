// The smallest complete use of walkopt: one walking step of the seed's biped
// with the contact time predicted, then the figures of Table 1.
//
//   build/bin/single_step [period_s] [sl_guess_m]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "walkopt/walking_step.h"

int main(int argc, char** argv) {
  // Every input has a documented default (walking_step_options.h): the
  // seed's 4-link biped with RABBIT's legs, 19 nodes, 9 control points per
  // joint, mu_S = 0.8, mu_D = 0.6, a = 1e5, b = 100, walkopt's SQP.
  walkopt::WalkingStepOptions options;
  options.task.period = argc > 1 ? std::atof(argv[1]) : 0.5;    // T, s
  options.task.sl_guess = argc > 2 ? std::atof(argv[2]) : 0.4;  // m
  options.task.min_speed = 0.5;                                 // sl >= v_min T

  // SolveWalkingStep builds the NLP, guesses a symmetric step, runs the
  // continuation on the contact smoothing and never throws for a failed
  // solve: the outcome is in the result.
  walkopt::WalkingStepResult result;
  walkopt::SolveWalkingStep(options, /*warm_start=*/nullptr, &result);

  for (const walkopt::ContinuationStage& stage : result.stages) {
    std::printf("a = %-8.3g b = %-6.3g %s\n", stage.contact_sharpness,
                stage.sliding_sharpness, stage.summary.BriefReport().c_str());
  }
  std::printf("\nstatus   %s (%s)\n",
              walkopt::TerminationTypeToString(result.termination_type),
              result.message.c_str());
  if (result.x.empty()) return 1;
  std::printf("sl       %.4f m (lower bound %.4f m)\n", result.sl,
              result.sl_lower);
  std::printf("speed    %.4f m/s\n", result.speed);
  if (std::isnan(result.contact_time)) {
    std::printf("t_c      - (the swing foot's load stays below %g N)\n",
                options.contact.contact_threshold);
  } else {
    std::printf("t_c      %.4f s (%.1f %% of T)\n", result.contact_time,
                result.contact_time_percent);
  }
  std::printf("f0       %.4e\n", result.f0);
  std::printf("COT      %.4f\n", result.cot);
  std::printf("max violation %.2e\n", result.max_violation);
  return result.converged() ? 0 : 1;
}
