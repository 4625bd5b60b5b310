// SolveWalkingStep's contract for bad input: a reported status and message,
// never an exception.
#include "walkopt/walking_step.h"

#include <gtest/gtest.h>

namespace walkopt {
namespace {

TEST(WalkingStepTest, ReportsInvalidInputWithoutThrowing) {
  WalkingStepOptions options;
  options.task.period = -1.0;
  WalkingStepResult result;
  EXPECT_FALSE(SolveWalkingStep(options, nullptr, &result));
  EXPECT_EQ(result.termination_type, TerminationType::kInvalidInput);
  EXPECT_NE(result.message.find("task.period"), std::string::npos)
      << result.message;

  options = WalkingStepOptions();
  options.task.sl_guess = 5.0;  // longer than the legs
  EXPECT_FALSE(SolveWalkingStep(options, nullptr, &result));
  EXPECT_EQ(result.termination_type, TerminationType::kInvalidInput);
  EXPECT_NE(result.message.find("sl_guess"), std::string::npos)
      << result.message;

  options = WalkingStepOptions();
  options.model = PlanarModel::DoublePendulum();  // not a biped
  EXPECT_FALSE(SolveWalkingStep(options, nullptr, &result));
  EXPECT_EQ(result.termination_type, TerminationType::kInvalidInput);
}

}  // namespace
}  // namespace walkopt
