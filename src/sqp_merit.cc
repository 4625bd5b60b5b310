#include "sqp_merit.h"

#include <algorithm>

namespace walkopt {
namespace {

constexpr double kReductionFraction = 0.1;  // r in N&W (18.36)
constexpr double kPenaltyMargin = 2.0;      // avoid many small increases

double ModelObjectiveChange(const MeritModel& model) {
  return model.gradient_step +
         (model.curvature > 0.0 ? 0.5 * model.curvature : 0.0);
}

}  // namespace

double PredictedReduction(const MeritModel& model, double penalty) {
  return -ModelObjectiveChange(model) +
         penalty * (model.violation - model.linearized_violation);
}

double UpdatePenalty(const MeritModel& model, double penalty,
                     double max_penalty) {
  const double decrease = model.violation - model.linearized_violation;
  if (decrease <= 0.0) return penalty;
  const double required =
      ModelObjectiveChange(model) / ((1.0 - kReductionFraction) * decrease);
  if (required <= penalty) return penalty;
  return std::min(max_penalty, std::max(kPenaltyMargin * penalty, required));
}

}  // namespace walkopt
