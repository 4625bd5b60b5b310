// A Table 1 case solved end to end, and its optimum checked for physics
// with code independent of the transcription: the Lagrangian mass matrix and
// bias forces of forward_dynamics.h reproduce the written torques, the
// contact forces obey the unilateral and friction laws, and the swing foot
// carries load only on the ground, where it stays at x = sl (its velocity
// is free but at rest with task.soft_landing). Also the contract for
// bad input: a reported status and message, never an exception.
#include "walkopt/walking_step.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "walkopt/forward_dynamics.h"
#include "walkopt/kinematics.h"

namespace walkopt {
namespace {

// Slack for inequalities that hold to the solver's constraint tolerance.
constexpr double kFeasibility = 1e-6;

WalkingStepOptions TableOneCase(double period, double sl_guess) {
  WalkingStepOptions options;
  options.task.period = period;
  options.task.sl_guess = sl_guess;
  options.task.min_speed = 0.5;
  return options;
}

WalkingStepOptions TableOneCaseB() { return TableOneCase(0.5, 0.4); }

// One Table 1 case, solved once for all the tests of its fixture.
template <typename Case>
class TableOneCaseTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    options_ = new WalkingStepOptions(Case::Options());
    result_ = new WalkingStepResult();
    SolveWalkingStep(*options_, nullptr, result_);
  }
  static void TearDownTestSuite() {
    delete options_;
    delete result_;
  }
  static WalkingStepOptions* options_;
  static WalkingStepResult* result_;
};

template <typename Case>
WalkingStepOptions* TableOneCaseTest<Case>::options_ = nullptr;
template <typename Case>
WalkingStepResult* TableOneCaseTest<Case>::result_ = nullptr;

// Case C's optimum loads the landing foot before T. Case B's, like IPOPT's
// on the same NLP, lands the foot unloaded at T (docs/performance.md,
// "walkopt bench on Table 1"), so no contact time is read from it.
struct CaseB {
  static WalkingStepOptions Options() { return TableOneCaseB(); }
};
struct CaseC {
  static WalkingStepOptions Options() { return TableOneCase(0.6, 0.5); }
};
// Case B with the swing foot landing at rest (task.soft_landing).
struct CaseBSoftLanding {
  static WalkingStepOptions Options() {
    WalkingStepOptions options = TableOneCaseB();
    options.task.soft_landing = true;
    return options;
  }
};
struct CaseName {
  template <typename Case>
  static std::string GetName(int) {
    if (std::is_same<Case, CaseB>::value) return "B";
    return std::is_same<Case, CaseC>::value ? "C" : "BSoftLanding";
  }
};
using Cases = ::testing::Types<CaseB, CaseC, CaseBSoftLanding>;
TYPED_TEST_SUITE(TableOneCaseTest, Cases, CaseName);

TYPED_TEST(TableOneCaseTest, ConvergesToACertifiedKktPoint) {
  ASSERT_TRUE(this->result_->converged())
      << TerminationTypeToString(this->result_->termination_type) << ": "
      << this->result_->message;
  // Every stage ran (a failed last stage may add its restarts).
  EXPECT_GE(this->result_->stages.size(),
            static_cast<size_t>(this->options_->continuation.stages));
  EXPECT_LT(this->result_->max_violation, 1e-6);
  EXPECT_GE(this->result_->sl, this->result_->sl_lower - kFeasibility);
  EXPECT_NEAR(this->result_->speed,
              this->result_->sl / this->options_->task.period, 1e-12);
  EXPECT_GT(this->result_->f0, 0.0);
  EXPECT_GT(this->result_->cot, 0.0);
}

TYPED_TEST(TableOneCaseTest, TorquesMatchIndependentLagrangianDynamics) {
  ASSERT_FALSE(this->result_->nodes.empty());
  const PlanarModel& model = this->options_->model;
  const int nc = model.num_coordinates();
  for (const TrajectorySample& s : this->result_->nodes) {
    Eigen::MatrixXd M;
    Eigen::VectorXd bias;
    MassMatrix(model, s.q.data(), &M);
    BiasForces(model, s.q.data(), s.qd.data(), &bias);
    std::vector<double> jacobian(2 * nc);
    TipJacobian(model, s.q.data(), jacobian.data());
    const Eigen::Map<const Eigen::VectorXd> qdd(s.qdd.data(), nc);
    Eigen::VectorXd tau = M * qdd + bias;
    for (int k = 0; k < nc; ++k) {
      tau[k] -= jacobian[k] * s.lambda_x + jacobian[nc + k] * s.lambda_y;
    }
    for (int k = 0; k < nc; ++k) {
      EXPECT_NEAR(s.tau[k], tau[k], 1e-8 * (1.0 + std::abs(tau[k])))
          << "t = " << s.t << ", coordinate " << k;
    }
  }
}

TYPED_TEST(TableOneCaseTest, ContactForcesObeyTheContactLaws) {
  ASSERT_FALSE(this->result_->nodes.empty());
  const double mu = this->options_->contact.mu_static;
  // Above this height f1 < exp(-9): the foot is off the contact band.
  const double band =
      3.0 / std::sqrt(this->options_->contact.contact_sharpness);
  for (const TrajectorySample& s : this->result_->nodes) {
    const double normal = s.tau[1], tangential = s.tau[0];
    EXPECT_GE(s.lambda_y, -kFeasibility) << "t = " << s.t;
    if (s.t < this->options_->task.period) {
      EXPECT_GE(normal, -kFeasibility) << "t = " << s.t;
      EXPECT_GE(mu * mu * normal * normal - tangential * tangential,
                -kFeasibility * (1.0 + normal * normal))
          << "t = " << s.t;
    }
    EXPECT_GE(mu * mu * s.lambda_y * s.lambda_y - s.lambda_x * s.lambda_x,
              -kFeasibility * (1.0 + s.lambda_y * s.lambda_y))
        << "t = " << s.t;
    EXPECT_GE(s.foot_y, s.clearance - kFeasibility) << "t = " << s.t;
    if (s.foot_y > band) {
      EXPECT_LT(s.lambda_y, this->options_->contact.contact_threshold)
          << "load on a foot in the air at t = " << s.t;
    }
    if (s.lambda_y > this->options_->contact.contact_threshold) {
      EXPECT_NEAR(s.foot_x, this->result_->sl, 1e-5)
          << "a loaded foot slides at t = " << s.t;
    }
  }
}

TYPED_TEST(TableOneCaseTest, UnloadsTheStanceFootWhereTheSwingFootLands) {
  ASSERT_FALSE(this->result_->nodes.empty());
  const TrajectorySample& end = this->result_->nodes.back();
  const double weight =
      this->options_->model.total_mass() * this->options_->model.gravity();
  EXPECT_NEAR(end.tau[1], 0.0, 1e-5 * weight);
  EXPECT_NEAR(end.foot_x, this->result_->sl, 1e-6);
  EXPECT_NEAR(end.foot_y, 0.0, 1e-6);
}

using TableOneCaseCTest = TableOneCaseTest<CaseC>;
using SoftLandingTest = TableOneCaseTest<CaseBSoftLanding>;

// At rest at T, the foot needs no jump: the next step starts from the state
// this one ends in, and the mirrored state has the same kinetic energy.
TEST_F(SoftLandingTest, LandsAtRestWithoutAnEnergyJump) {
  ASSERT_TRUE(result_->converged()) << result_->message;
  ASSERT_FALSE(result_->nodes.empty());
  const TrajectorySample& start = result_->nodes.front();
  const TrajectorySample& end = result_->nodes.back();
  EXPECT_NEAR(end.foot_xd, 0.0, 1e-8);
  EXPECT_NEAR(end.foot_yd, 0.0, 1e-8);
  // The written energy against 1/2 qd' M(q) qd of the Lagrangian mass
  // matrix, at both ends: equal, as the mirrored state's at 0 is.
  const PlanarModel& model = options_->model;
  auto quadratic_form = [&model](const TrajectorySample& s) {
    Eigen::MatrixXd M;
    MassMatrix(model, s.q.data(), &M);
    const Eigen::Map<const Eigen::VectorXd> qd(s.qd.data(), s.qd.size());
    return 0.5 * qd.dot(M * qd);
  };
  const double kinetic_end = quadratic_form(end);
  EXPECT_NEAR(end.kinetic_energy, kinetic_end, 1e-12 * kinetic_end);
  EXPECT_NEAR(start.kinetic_energy, quadratic_form(start), 1e-12 * kinetic_end);
  EXPECT_NEAR(start.kinetic_energy, kinetic_end, 1e-7 * kinetic_end);
  // The rows of the landing at rest hold to the solver's tolerance.
  bool found = false;
  for (const ConstraintFamilyViolation& v : result_->violations) {
    if (v.family != "landing_velocity") continue;
    found = true;
    EXPECT_LT(v.max_violation, 1e-8);
  }
  EXPECT_TRUE(found);
}

TEST_F(TableOneCaseCTest, PredictsAContactTimeBeforeTheStepEnds) {
  ASSERT_FALSE(std::isnan(result_->contact_time)) << "no contact predicted";
  EXPECT_GT(result_->contact_time_percent, 0.0);
  EXPECT_LT(result_->contact_time_percent, 100.0);
}

// At pi = 0.1 the slack of case B does not vanish (the torques cost more
// than pi s): each tenfold raise solves the last stage again from the point
// before it, until s = 0 at pi = 1.
TEST(WalkingStepTest, RaisesTheComplementarityPenaltyUntilTheSlackVanishes) {
  WalkingStepOptions options = TableOneCaseB();
  options.contact.complementarity_penalty = 0.1;
  WalkingStepResult result;
  ASSERT_TRUE(SolveWalkingStep(options, nullptr, &result)) << result.message;
  EXPECT_LT(result.max_violation, options.solver.constraint_tolerance);
  const int stages = options.continuation.stages;
  ASSERT_GT(result.stages.size(), static_cast<size_t>(stages));
  double penalty = 0.1;
  for (size_t k = 0; k < result.stages.size(); ++k) {
    const ContinuationStage& stage = result.stages[k];
    if (k >= static_cast<size_t>(stages) && stage.restart == 0) {
      penalty *= 10.0;
    }
    EXPECT_DOUBLE_EQ(stage.complementarity_penalty, penalty) << "solve " << k;
  }
  EXPECT_LE(penalty, options.contact.max_complementarity_penalty);
  EXPECT_NE(result.message.find("complementarity penalty"), std::string::npos)
      << result.message;
}

TEST(WalkingStepTest, TheLastRaiseStopsAtTheLargestPenalty) {
  WalkingStepOptions options = TableOneCaseB();
  options.contact.complementarity_penalty = 0.1;
  options.contact.max_complementarity_penalty = 0.5;
  WalkingStepResult result;
  SolveWalkingStep(options, nullptr, &result);
  ASSERT_GT(result.stages.size(),
            static_cast<size_t>(options.continuation.stages));
  EXPECT_EQ(result.stages.back().complementarity_penalty, 0.5);
}

TEST(WalkingStepTest, ReportsASlackThatDoesNotVanishAtTheLargestPenalty) {
  WalkingStepOptions options = TableOneCaseB();
  options.contact.complementarity_penalty = 0.1;
  options.contact.max_complementarity_penalty = 0.1;
  WalkingStepResult result;
  EXPECT_FALSE(SolveWalkingStep(options, nullptr, &result));
  EXPECT_EQ(result.termination_type, TerminationType::kLocallyInfeasible);
  EXPECT_GT(result.max_violation, options.solver.constraint_tolerance);
  EXPECT_NE(result.message.find("raise contact.max_complementarity_penalty"),
            std::string::npos)
      << result.message;
  for (const ContinuationStage& stage : result.stages) {
    EXPECT_EQ(stage.complementarity_penalty, 0.1);
  }
}

int TotalIterations(const WalkingStepResult& result) {
  int iterations = 0;
  for (const ContinuationStage& stage : result.stages) {
    iterations += stage.summary.num_iterations;
  }
  return iterations;
}

// Tightening the tolerances to 1e-12 adds the iterations of the last digits:
// the elastic test of the steering rule stays above what the QP resolves,
// where it used to re-solve every QP near the solution with a tenfold
// penalty and the step (T = 0.4 s, sl_IG = 0.4 m, one NLP) took 1550
// iterations instead of 57.
TEST(WalkingStepTest, TightTolerancesAddOnlyTheLastIterations) {
  WalkingStepOptions options = TableOneCase(0.4, 0.4);
  options.continuation.stages = 1;
  WalkingStepResult standard;
  ASSERT_TRUE(SolveWalkingStep(options, nullptr, &standard))
      << standard.message;
  options.solver.tolerance = 1e-12;
  options.solver.constraint_tolerance = 1e-12;
  WalkingStepResult tight;
  ASSERT_TRUE(SolveWalkingStep(options, nullptr, &tight)) << tight.message;
  EXPECT_LT(tight.max_violation, 1e-11);
  EXPECT_LE(TotalIterations(tight), TotalIterations(standard) + 20);
}

// By default a grid finer than Table 1's is sequenced from it: the whole
// continuation on 19 nodes and 9 control points, then one solve on the
// task's grid. On Table 1's grid itself nothing changes.
TEST(WalkingStepTest, FineGridsStartFromTableOnesGridByDefault) {
  WalkingStepOptions options = TableOneCaseB();
  ASSERT_EQ(options.continuation.coarse_num_nodes, 19);
  ASSERT_EQ(options.continuation.coarse_num_control_points, 9);
  WalkingStepResult table_one;
  ASSERT_TRUE(SolveWalkingStep(options, nullptr, &table_one))
      << table_one.message;
  for (const ContinuationStage& stage : table_one.stages) {
    EXPECT_EQ(stage.num_nodes, 19);
    EXPECT_EQ(stage.num_control_points, 9);
  }

  options.task.num_nodes = 40;
  options.task.num_control_points = 20;
  WalkingStepResult fine;
  ASSERT_TRUE(SolveWalkingStep(options, nullptr, &fine)) << fine.message;
  EXPECT_FALSE(fine.warm_started);
  // The stages on 19 nodes (the continuation, any restarts), then those on
  // 40, and nothing between.
  size_t coarse = 0;
  while (coarse < fine.stages.size() && fine.stages[coarse].num_nodes == 19) {
    EXPECT_EQ(fine.stages[coarse].num_control_points, 9);
    ++coarse;
  }
  EXPECT_GE(coarse, static_cast<size_t>(options.continuation.stages));
  ASSERT_LT(coarse, fine.stages.size());
  for (size_t k = coarse; k < fine.stages.size(); ++k) {
    EXPECT_EQ(fine.stages[k].num_nodes, 40);
    EXPECT_EQ(fine.stages[k].num_control_points, 20);
  }
  EXPECT_EQ(fine.nodes.size(), 40u);
  EXPECT_LT(fine.max_violation, 1e-6);
}

// Grid sequencing: the seed's step on one NLP (no continuation) on 30 nodes,
// first solved on Table 1's 19, ends at a certified optimum of the 30-node
// problem; its stages record both grids. A warm start of the fine grid's
// size skips the coarse grid, and so does a coarse grid equal to the task's
// or finer.
TEST(WalkingStepTest, GridSequencingSolvesTheFineGridFromTheCoarseOne) {
  WalkingStepOptions options = TableOneCaseB();
  options.task.num_nodes = 30;
  options.task.num_control_points = 15;
  options.continuation.stages = 1;
  options.continuation.coarse_num_nodes = 19;
  options.continuation.coarse_num_control_points = 9;
  WalkingStepResult result;
  ASSERT_TRUE(SolveWalkingStep(options, nullptr, &result)) << result.message;
  EXPECT_LT(result.max_violation, 1e-6);
  EXPECT_EQ(result.nodes.size(), 30u);
  ASSERT_GE(result.stages.size(), 2u);
  EXPECT_EQ(result.stages.front().num_nodes, 19);
  EXPECT_EQ(result.stages.front().num_control_points, 9);
  EXPECT_EQ(result.stages.back().num_nodes, 30);
  EXPECT_EQ(result.stages.back().num_control_points, 15);
  EXPECT_NE(result.message.find("stage 2/2"), std::string::npos)
      << result.message;

  const WarmStart start{result.x, {}, {}};
  WalkingStepResult warm;
  ASSERT_TRUE(SolveWalkingStep(options, &start, &warm)) << warm.message;
  for (const ContinuationStage& stage : warm.stages) {
    EXPECT_EQ(stage.num_nodes, 30);
  }
  EXPECT_NEAR(warm.f0, result.f0, 1e-6 * result.f0);

  // Three levels: a grid between, geometric in nodes and control points
  // (sqrt(19 * 30) = 23.9, sqrt(9 * 15) = 11.6).
  options.continuation.grid_levels = 3;
  WalkingStepResult three;
  ASSERT_TRUE(SolveWalkingStep(options, nullptr, &three)) << three.message;
  std::vector<std::pair<int, int>> grids;
  for (const ContinuationStage& stage : three.stages) {
    const std::pair<int, int> grid{stage.num_nodes, stage.num_control_points};
    if (grids.empty() || grids.back() != grid) grids.push_back(grid);
  }
  EXPECT_EQ(grids,
            (std::vector<std::pair<int, int>>{{19, 9}, {24, 12}, {30, 15}}));
  EXPECT_NE(three.message.find("stage 3/3"), std::string::npos)
      << three.message;

  options.continuation.grid_levels = 2;
  options.continuation.coarse_num_nodes = 30;
  options.continuation.coarse_num_control_points = 15;
  WalkingStepResult same;
  SolveWalkingStep(options, nullptr, &same);
  for (const ContinuationStage& stage : same.stages) {
    EXPECT_EQ(stage.num_nodes, 30);
  }
  // A "coarse" grid finer than the task's (a sweep over num_nodes that
  // reaches below it) leaves the task's grid alone too.
  options.continuation.coarse_num_nodes = 50;
  options.continuation.coarse_num_control_points = 25;
  WalkingStepResult finer;
  SolveWalkingStep(options, nullptr, &finer);
  ASSERT_FALSE(finer.stages.empty());
  for (const ContinuationStage& stage : finer.stages) {
    EXPECT_EQ(stage.num_nodes, 30);
  }
}

// A warm start of the problem's size whose multipliers belong to other rows
// (joint limits off) starts from its x alone; one of another size is not
// used at all.
TEST(WalkingStepTest, AWarmStartUsesWhatFitsOfIt) {
  WalkingStepOptions options = TableOneCaseB();
  options.continuation.stages = 1;
  WalkingStepResult limited;
  ASSERT_TRUE(SolveWalkingStep(options, nullptr, &limited)) << limited.message;
  EXPECT_FALSE(limited.warm_started);
  const SolverSummary& last = limited.stages.back().summary;
  const WarmStart start{limited.x, last.constraint_multipliers,
                        last.bound_multipliers};

  const auto solve_from_start = [&start](const WalkingStepOptions& o) {
    WalkingStepResult result;
    SolveWalkingStep(o, &start, &result);
    EXPECT_NE(result.termination_type, TerminationType::kInvalidInput)
        << result.message;
    return result;
  };
  options.task.joint_limits = false;
  EXPECT_TRUE(solve_from_start(options).warm_started);

  // On 21 nodes the 19-node solution fits the coarse grid of the default
  // grid sequencing, and without sequencing nothing.
  options.task.num_nodes = 21;
  options.solver.max_iterations = 2;
  const WalkingStepResult coarse_grid = solve_from_start(options);
  EXPECT_TRUE(coarse_grid.warm_started);
  ASSERT_FALSE(coarse_grid.stages.empty());
  EXPECT_EQ(coarse_grid.stages.front().num_nodes, 19);
  EXPECT_EQ(coarse_grid.stages.back().num_nodes, 21);

  options.continuation.coarse_num_nodes = 0;
  EXPECT_FALSE(solve_from_start(options).warm_started);
}

// With more levels than the grids can differ by, neighbouring levels round
// to the same grid: each grid is solved once, finer in nodes than the one
// before, and none has more control points than nodes.
TEST(WalkingStepTest, GridSequencingSolvesEachGridOnce) {
  WalkingStepOptions options = TableOneCaseB();
  options.task.num_nodes = 24;
  options.task.num_control_points = 12;
  options.continuation.stages = 1;
  options.continuation.restarts = 0;
  options.continuation.coarse_num_nodes = 19;
  options.continuation.coarse_num_control_points = 9;
  options.continuation.grid_levels = 20;
  options.solver.max_iterations = 2;
  WalkingStepResult result;
  SolveWalkingStep(options, nullptr, &result);
  std::vector<int> nodes;  // of each grid's first solve
  for (const ContinuationStage& stage : result.stages) {
    EXPECT_LE(stage.num_control_points, stage.num_nodes);
    if (stage.restart == 0 && stage.complementarity_penalty ==
                                  options.contact.complementarity_penalty) {
      nodes.push_back(stage.num_nodes);
    }
  }
  EXPECT_EQ(nodes, (std::vector<int>{19, 20, 21, 22, 23, 24}));
  EXPECT_NE(result.message.find("/6"), std::string::npos) << result.message;
}

TEST(WalkingStepTest, ReportsInvalidInputWithoutThrowing) {
  struct BadInput {
    const char* named;  // in the message
    void (*spoil)(WalkingStepOptions*);
  };
  const BadInput inputs[] = {
      {"task.period", [](WalkingStepOptions* o) { o->task.period = -1.0; }},
      // longer than the legs
      {"max(task.sl_guess, task.min_speed * task.period) = 5 m",
       [](WalkingStepOptions* o) { o->task.sl_guess = 5.0; }},
      {"continuation.coarse_num_nodes",
       [](WalkingStepOptions* o) { o->continuation.coarse_num_nodes = 1; }},
      {"continuation.grid_levels",
       [](WalkingStepOptions* o) { o->continuation.grid_levels = 1; }},
      // more control points than nodes, on the task's grid or the coarse one
      {"task.num_control_points: found 20, allowed an integer <= "
       "task.num_nodes",
       [](WalkingStepOptions* o) { o->task.num_control_points = 20; }},
      {"continuation.coarse_num_control_points",
       [](WalkingStepOptions* o) { o->continuation.coarse_num_nodes = 7; }},
      // the ranges a config's keys have
      {"continuation.stages: found 101, allowed an integer in [1, 100]",
       [](WalkingStepOptions* o) { o->continuation.stages = 101; }},
      {"solver.max_iterations: found 0, allowed an integer in [1, 100000000]",
       [](WalkingStepOptions* o) { o->solver.max_iterations = 0; }},
      {"contact.mu_static: found nan",
       [](WalkingStepOptions* o) { o->contact.mu_static = std::nan(""); }},
      // the model's ranges, beyond which f0 leaves double precision
      {"model.gravity: found 1e+300, allowed a number in [0.01, 1000]",
       [](WalkingStepOptions* o) {
         o->model = PlanarModel(o->model.name(), o->model.links(),
                                o->model.tip_link(), 1e300);
       }},
      {"model.links.right_shank.mass: found 1e+300",
       [](WalkingStepOptions* o) {
         std::vector<Link> links = o->model.links();
         for (Link& link : links) {
           if (link.name == "right_shank") link.mass = 1e300;
         }
         o->model = PlanarModel("heavy", links, o->model.tip_link());
       }},
      {"model.links.right_shank.joint_max: found 1e+300, allowed a number "
       "in [-10000, 10000] or .inf/-.inf (rad)",
       [](WalkingStepOptions* o) {
         std::vector<Link> links = o->model.links();
         links[0].joint_max = 1e300;
         o->model = PlanarModel("loose", links, o->model.tip_link());
       }},
      {"model total mass: found 4e-300, allowed at least 1e-06 kg",
       [](WalkingStepOptions* o) {
         std::vector<Link> links = o->model.links();
         for (Link& link : links) link.mass = 1e-300;
         o->model = PlanarModel("light", links, o->model.tip_link());
       }},
      {"solver.ipopt_bound_relax_factor",
       [](WalkingStepOptions* o) { o->solver.ipopt_bound_relax_factor = 1; }},
      // the relations a config's loader checks, in the same words
      {"solver.acceptable_tolerance: found 1e-10, allowed a value >= "
       "solver.tolerance",
       [](WalkingStepOptions* o) { o->solver.acceptable_tolerance = 1e-10; }},
      {"solver.hessian: found gauss_newton, allowed exact | quasi_newton",
       [](WalkingStepOptions* o) {
         o->solver.hessian = HessianApproximation::kGaussNewton;
       }},
      {"name already used",
       [](WalkingStepOptions* o) {
         std::vector<Link> links = o->model.links();
         links[3].name = links[0].name;
         o->model = PlanarModel("twins", links, o->model.tip_link());
       }},
      // below the first pi
      {"max_complementarity_penalty",
       [](WalkingStepOptions* o) {
         o->contact.max_complementarity_penalty = 10.0;
       }},
      // not a biped: the message says which field makes one
      {"mirror_reversed: true", [](WalkingStepOptions* o) {
         o->model = PlanarModel::DoublePendulum();
       }}};
  for (const BadInput& input : inputs) {
    WalkingStepOptions options;
    input.spoil(&options);
    // Refused by IsValid itself, as a config file's options would be.
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << input.named;
    EXPECT_NE(error.find(input.named), std::string::npos) << error;
    WalkingStepResult result;
    EXPECT_FALSE(SolveWalkingStep(options, nullptr, &result)) << input.named;
    EXPECT_EQ(result.termination_type, TerminationType::kInvalidInput)
        << input.named;
    EXPECT_NE(result.message.find(input.named), std::string::npos)
        << result.message;
  }
  EXPECT_FALSE(SolveWalkingStep(WalkingStepOptions(), nullptr, nullptr));
}

}  // namespace
}  // namespace walkopt
