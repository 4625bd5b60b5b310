// The three cases of the seed's Table 1 (T = 0.4, 0.5, 0.6 s with initial
// guesses sl = 0.3, 0.4, 0.5 m and v_min = 0.5 m/s), solved one after the
// other and printed beside the seed's published values. The same study runs
// from configs/table1.yaml with `walkopt run`.
#include <cmath>
#include <cstdio>

#include "walkopt/walking_step.h"

namespace {

struct Case {
  const char* id;
  double period, sl_guess;
  // The seed's results (Table 1).
  double seed_sl, seed_tc_percent, seed_f0, seed_cot;
};

constexpr Case kCases[] = {
    {"A", 0.4, 0.3, 0.304, 77.8, 1.45e-1, 0.338},
    {"B", 0.5, 0.4, 0.355, 72.2, 8.99e-2, 0.246},
    {"C", 0.6, 0.5, 0.336, 72.2, 7.53e-2, 0.198},
};

}  // namespace

int main() {
  std::printf("%-4s %-5s %-7s %-15s %-8s %-14s %-18s %-16s %s\n", "case",
              "T(s)", "sl_LB", "sl", "v(m/s)", "t_c(%T)", "f0", "COT",
              "status");
  std::printf("%-4s %-5s %-7s %-15s %-8s %-14s %-18s %-16s\n", "", "", "",
              "ours / seed", "ours", "ours / seed", "ours / seed",
              "ours / seed");
  bool all_converged = true;
  for (const Case& c : kCases) {
    walkopt::WalkingStepOptions options;
    options.task.period = c.period;
    options.task.sl_guess = c.sl_guess;
    options.task.min_speed = 0.5;
    walkopt::WalkingStepResult r;
    all_converged &= walkopt::SolveWalkingStep(options, nullptr, &r);
    // "-": the swing foot's load stays below the contact threshold.
    char contact[16] = "    -";
    if (!std::isnan(r.contact_time_percent)) {
      std::snprintf(contact, sizeof(contact), "%5.1f", r.contact_time_percent);
    }
    char sl[24];
    std::snprintf(sl, sizeof(sl), "%.4f / %.3f", r.sl, c.seed_sl);
    std::printf(
        "%-4s %-5.2f %-7.3f %-15s %-8.4f %s / %-6.1f %.3e / %.2e "
        "%.3f / %.3f  %s\n",
        c.id, c.period, r.sl_lower, sl, r.speed, contact, c.seed_tc_percent,
        r.f0, c.seed_f0, r.cot, c.seed_cot,
        walkopt::TerminationTypeToString(r.termination_type));
  }
  return all_converged ? 0 : 1;
}
