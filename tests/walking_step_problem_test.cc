// The assembled walking-step NLP: Jacobian and Hessian against central
// finite differences at random points of the full problem, and the
// sparsity patterns against every nonzero the differences find.
#include "walkopt/walking_step_problem.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "finite_difference.h"
#include "walkopt/walking_step_gradients.h"

namespace walkopt {
namespace {

// Richardson-extrapolated central differences with this relative step: the
// sharp contact terms (f1 with a = 1e5 1/m^2 varies over millimetres, f2
// with b = 100 s/m over centimetres per second) need a step well below the
// default eps^(1/5) for the O(h^4) truncation to vanish.
constexpr double kStep = 3e-5;

struct ProblemCase {
  const char* name;
  PlanarModel (*model)();
  double a, b;  // smoothing of f1 and f2
  int nodes;
};

// A point near the initial guess: perturbed control points, random forces
// and half step, so that every term of every node is exercised.
Eigen::VectorXd RandomPoint(WalkingStepProblem* problem, std::mt19937* rng) {
  std::vector<double> guess = problem->InitialGuess();
  std::uniform_real_distribution<double> angle(-0.05, 0.05);
  std::uniform_real_distribution<double> force(0.0, 1.0);  // units of M g
  Eigen::VectorXd x = Eigen::Map<Eigen::VectorXd>(guess.data(), guess.size());
  for (int j = 0; j < problem->num_joints(); ++j) {
    for (int k = 0; k < problem->options().task.num_control_points; ++k) {
      x[problem->control_point_index(j, k)] += angle(*rng);
    }
  }
  for (int h = 1; h < problem->num_nodes(); ++h) {
    x[problem->lambda_x_index(h)] = 0.3 * force(*rng) - 0.15;
    x[problem->lambda_y_index(h)] = force(*rng);
  }
  x[problem->sl_index()] = 0.3 + 0.1 * angle(*rng);
  return x;
}

Eigen::MatrixXd DenseFromTriplets(int rows, int cols, const std::vector<int>& r,
                                  const std::vector<int>& c,
                                  const std::vector<double>& v) {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(rows, cols);
  for (size_t k = 0; k < v.size(); ++k) dense(r[k], c[k]) += v[k];
  return dense;
}

class WalkingStepProblemTest : public ::testing::TestWithParam<ProblemCase> {
 protected:
  void SetUp() override {
    options_.model = GetParam().model();
    options_.task.num_nodes = GetParam().nodes;
    options_.task.num_control_points =
        std::min(options_.task.num_control_points, GetParam().nodes);
    problem_ = std::make_unique<WalkingStepProblem>(options_, GetParam().a,
                                                    GetParam().b);
  }
  WalkingStepOptions options_;
  std::unique_ptr<WalkingStepProblem> problem_;
};

TEST_P(WalkingStepProblemTest, JacobianMatchesFiniteDifferencesAndPattern) {
  Nlp& nlp = problem_->nlp();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const int nnz = nlp.num_jacobian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  nlp.GetJacobianStructure(rows.data(), cols.data());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = RandomPoint(problem_.get(), &rng);
    std::vector<double> values(nnz);
    ASSERT_TRUE(nlp.EvalJacobian(x.data(), values.data()));
    const Eigen::MatrixXd jacobian =
        DenseFromTriplets(m, n, rows, cols, values);
    auto constraints = [&nlp, m](const Eigen::VectorXd& point) {
      Eigen::VectorXd c(m);
      EXPECT_TRUE(nlp.EvalConstraints(point.data(), c.data()));
      return c;
    };
    const Eigen::MatrixXd reference =
        numdiff::RichardsonDifferenceJacobian(constraints, x, kStep);
    const double error = numdiff::RowRelativeError(jacobian, reference, 1e-6);
    RecordProperty("jacobian_relative_error", std::to_string(error));
    EXPECT_LT(error, 1e-6) << "trial " << trial;

    // Every nonzero the differences see lies in the fixed pattern.
    Eigen::MatrixXi in_pattern = Eigen::MatrixXi::Zero(m, n);
    for (int k = 0; k < nnz; ++k) in_pattern(rows[k], cols[k]) = 1;
    for (int i = 0; i < m; ++i) {
      const double scale =
          std::max(1.0, reference.row(i).cwiseAbs().maxCoeff());
      for (int j = 0; j < n; ++j) {
        if (!in_pattern(i, j)) {
          EXPECT_LT(std::abs(reference(i, j)), 1e-7 * scale)
              << "row " << i << " (" << nlp.constraint_family(i) << ") col "
              << j << " missing from the pattern";
        }
      }
    }
  }
}

TEST_P(WalkingStepProblemTest, HessianMatchesDifferencesOfTheGradient) {
  Nlp& nlp = problem_->nlp();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const int nnz = nlp.num_hessian_nonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  nlp.GetHessianStructure(rows.data(), cols.data());
  const int jnz = nlp.num_jacobian_nonzeros();
  std::vector<int> jrows(jnz), jcols(jnz);
  nlp.GetJacobianStructure(jrows.data(), jcols.data());
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 2; ++trial) {
    const Eigen::VectorXd x = RandomPoint(problem_.get(), &rng);
    Eigen::VectorXd y(m);
    for (int i = 0; i < m; ++i) y[i] = normal(rng);
    const double sigma = 0.7;
    std::vector<double> values(nnz);
    ASSERT_TRUE(nlp.EvalHessian(x.data(), sigma, y.data(), values.data()));
    Eigen::MatrixXd lower = DenseFromTriplets(n, n, rows, cols, values);
    for (int k = 0; k < nnz; ++k) {
      EXPECT_GE(rows[k], cols[k]) << "the pattern is the lower triangle";
    }
    const Eigen::MatrixXd hessian =
        lower + lower.transpose() -
        Eigen::MatrixXd(lower.diagonal().asDiagonal());

    // Gradient of the Lagrangian, sigma grad f + J^T y, from exact first
    // derivatives; its differences are the reference.
    auto lagrangian_gradient = [&](const Eigen::VectorXd& point) {
      Eigen::VectorXd g(n);
      std::vector<double> jv(jnz);
      EXPECT_TRUE(nlp.EvalGradient(point.data(), g.data()));
      EXPECT_TRUE(nlp.EvalJacobian(point.data(), jv.data()));
      g *= sigma;
      for (int k = 0; k < jnz; ++k) g[jcols[k]] += jv[k] * y[jrows[k]];
      return g;
    };
    const Eigen::MatrixXd reference =
        numdiff::CentralDifferenceJacobian(lagrangian_gradient, x, 1e-6);
    const double error = numdiff::RowRelativeError(hessian, reference, 1e-4);
    RecordProperty("hessian_relative_error", std::to_string(error));
    EXPECT_LT(error, 1e-5) << "trial " << trial;
  }
}

TEST_P(WalkingStepProblemTest, InitialGuessIsSymmetricAndOnTheGround) {
  const std::vector<double> x = problem_->InitialGuess();
  const double sl = x[problem_->sl_index()];
  const TrajectorySample start = problem_->Sample(x, 0.0);
  const TrajectorySample end = problem_->Sample(x, options_.task.period);
  EXPECT_NEAR(start.foot_x, -sl, 1e-3);
  EXPECT_NEAR(start.foot_y, 0.0, 1e-3);
  EXPECT_NEAR(end.foot_x, sl, 1e-3);
  EXPECT_NEAR(end.foot_y, 0.0, 1e-3);
  const TrajectorySample mid = problem_->Sample(x, 0.5 * options_.task.period);
  EXPECT_GT(mid.foot_y, 0.01) << "the guessed swing foot clears the ground";
  for (const ConstraintFamilyViolation& v : problem_->Violations(x)) {
    if (v.family == "symmetry_posture" || v.family == "symmetry_velocity") {
      EXPECT_LT(v.max_violation, 1e-2) << v.family;
    }
    if (v.family == "joint_limits" || v.family == "bounds") {
      EXPECT_EQ(v.max_violation, 0.0) << v.family;
    }
  }
}

// A user who passes InitialGuess as a warm start solves from the automatic
// starting point, the slack of the complementarity rows included.
TEST_P(WalkingStepProblemTest, InitialGuessIsTheNlpsStartingPoint) {
  const std::vector<double> guess = problem_->InitialGuess();
  std::vector<double> start(problem_->nlp().num_variables());
  problem_->nlp().GetStartingPoint(start.data());
  EXPECT_EQ(guess, start);
  EXPECT_EQ(guess[problem_->slack_index()],
            problem_->ComplementarityResidual(guess));
}

// Onto its own grid the refit is exact (the spline represents itself);
// onto a finer one it follows the motion to the fit's accuracy, and lambda is
// the source's piecewise-linear profile at the new nodes.
// A decision vector of another size is refused, not read out of bounds.
TEST_P(WalkingStepProblemTest, WrongSizeDecisionVectorsThrow) {
  const std::vector<double> x(3, 0.1);
  WalkingStepProblem& p = *problem_;
  EXPECT_THROW(p.Sample(x, 0.1), std::invalid_argument);
  EXPECT_THROW(p.TorqueCost(x), std::invalid_argument);
  EXPECT_THROW(p.CostOfTransport(x), std::invalid_argument);
  EXPECT_THROW(p.Violations(x), std::invalid_argument);
  EXPECT_THROW(p.ComplementarityResidual(x), std::invalid_argument);
  EXPECT_THROW(p.Resample(p, x), std::invalid_argument);
  const std::vector<double> guess = p.InitialGuess();
  EXPECT_THROW(p.Sample(guess, std::nan("")), std::invalid_argument);
  // A time outside [0, T] is clamped, and the sample says to what.
  const double period = options_.task.period;
  EXPECT_EQ(p.Sample(guess, -1.0).t, 0.0);
  EXPECT_EQ(p.Sample(guess, 7.0).t, period);
  EXPECT_EQ(p.Sample(guess, 7.0).q, p.Sample(guess, period).q);
  try {
    p.TorqueCost(x);
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "WalkingStepProblem::TorqueCost: x has 3 entries, the problem " +
                  std::to_string(p.nlp().num_variables()) + " variables");
  }
}

TEST_P(WalkingStepProblemTest, IndicesOutsideTheProblemThrow) {
  WalkingStepProblem& p = *problem_;
  const int joints = p.num_joints(), nodes = p.num_nodes();
  const int points = p.options().task.num_control_points;
  EXPECT_EQ(p.control_point_index(joints - 1, points - 1), joints * points - 1);
  EXPECT_EQ(p.lambda_x_index(0), -1);
  EXPECT_EQ(p.lambda_y_index(nodes - 1), joints * points + 2 * nodes - 3);
  EXPECT_THROW(p.control_point_index(joints, 0), std::out_of_range);
  EXPECT_THROW(p.control_point_index(0, points), std::out_of_range);
  EXPECT_THROW(p.control_point_index(-1, 0), std::out_of_range);
  EXPECT_THROW(p.lambda_x_index(nodes), std::out_of_range);
  EXPECT_THROW(p.lambda_y_index(-1), std::out_of_range);
  EXPECT_THROW(p.row_family(p.nlp().num_constraints()), std::out_of_range);
  EXPECT_FALSE(p.row_family(0).empty());
}

// Reports on the NLP (CheckNlpDerivatives) and on the problem
// (CheckWalkingStepGradients, Violations) name the rows alike.
TEST_P(WalkingStepProblemTest, TheNlpNamesEveryRowAsTheProblemDoes) {
  WalkingStepProblem& p = *problem_;
  std::set<std::string> names;
  for (int i = 0; i < p.nlp().num_constraints(); ++i) {
    EXPECT_EQ(p.nlp().constraint_family(i), p.row_family(i)) << "row " << i;
    names.insert(p.row_family(i));
  }
  EXPECT_TRUE(names.count("normal_force"));
  EXPECT_TRUE(names.count("stance_unilateral"));
  EXPECT_TRUE(names.count("symmetry_posture"));
  EXPECT_FALSE(names.count("node_contact"));
  EXPECT_FALSE(names.count("symmetry"));
}

TEST_P(WalkingStepProblemTest, ResampleCarriesTheMotionAcrossGrids) {
  std::mt19937 rng(11);
  const Eigen::VectorXd point = RandomPoint(problem_.get(), &rng);
  const std::vector<double> x(point.data(), point.data() + point.size());
  const double a = GetParam().a, b = GetParam().b;

  WalkingStepProblem same(options_, a, b);
  const std::vector<double> y = same.Resample(*problem_, x);
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    EXPECT_NEAR(y[i], x[i], 1e-9) << "variable " << i;
  }
  EXPECT_DOUBLE_EQ(y.back(), same.ComplementarityResidual(y));

  WalkingStepOptions fine_options = options_;
  fine_options.task.num_nodes = 2 * options_.task.num_nodes + 3;
  fine_options.task.num_control_points =
      2 * options_.task.num_control_points + 1;
  WalkingStepProblem fine(fine_options, a, b);
  const std::vector<double> z = fine.Resample(*problem_, x);
  ASSERT_EQ(static_cast<int>(z.size()), fine.nlp().num_variables());
  EXPECT_EQ(z[fine.sl_index()], x[problem_->sl_index()]);
  EXPECT_DOUBLE_EQ(z[fine.slack_index()], fine.ComplementarityResidual(z));
  const double T = options_.task.period;
  for (int s = 0; s <= 100; ++s) {
    const double t = T * s / 100;
    const TrajectorySample from = problem_->Sample(x, t);
    const TrajectorySample to = fine.Sample(z, t);
    for (size_t j = 0; j < from.q.size(); ++j) {
      EXPECT_NEAR(to.q[j], from.q[j], 1e-3) << "t " << t << ", q " << j;
    }
  }
  for (const double t : {0.0, T}) {
    const TrajectorySample from = problem_->Sample(x, t);
    const TrajectorySample to = fine.Sample(z, t);
    for (size_t j = 0; j < from.q.size(); ++j) {
      EXPECT_NEAR(to.q[j], from.q[j], 1e-4) << "end " << t << ", q " << j;
      EXPECT_NEAR(to.qd[j], from.qd[j], 1e-2) << "end " << t << ", qd " << j;
    }
  }
  for (int h = 1; h < fine.num_nodes(); ++h) {
    const TrajectorySample from = problem_->Sample(x, fine.node_time(h));
    const TrajectorySample to = fine.Sample(z, fine.node_time(h));
    EXPECT_NEAR(to.lambda_x, from.lambda_x, 1e-9) << "node " << h;
    EXPECT_NEAR(to.lambda_y, from.lambda_y, 1e-9) << "node " << h;
  }

  WalkingStepOptions other_period = options_;
  other_period.task.period = 2.0 * T;
  WalkingStepProblem longer(other_period, a, b);
  EXPECT_THROW(longer.Resample(*problem_, x), std::invalid_argument);
}

// The library's own check (`walkopt check-gradients`): every row family, the
// objective and the Lagrangian's Hessian, far below the CLI's 1e-5 at the
// sharp default smoothing, where plain central differences reach 1.5e-5.
TEST(WalkingStepGradientsTest, EveryFamilyAgreesWithExtrapolatedDifferences) {
  const WalkingStepOptions options;
  GradientCheckReport report;
  ASSERT_TRUE(CheckWalkingStepGradients(options, {}, &report))
      << report.message;
  EXPECT_EQ(report.num_points, 4);
  std::vector<std::string> families;
  for (const GradientFamilyError& f : report.families) {
    families.push_back(f.family);
    EXPECT_LT(f.max_relative_error, 1e-7)
        << f.family << " at " << f.worst_entry;
  }
  for (const char* family :
       {"friction", "normal_force", "objective", "lagrangian_hessian"}) {
    EXPECT_NE(std::find(families.begin(), families.end(), family),
              families.end())
        << family;
  }
  GradientCheckOptions bad;
  bad.relative_step = 0.0;
  EXPECT_FALSE(CheckWalkingStepGradients(options, bad, &report));
  EXPECT_FALSE(report.message.empty());
  EXPECT_FALSE(CheckWalkingStepGradients(options, {}, nullptr));
}

// Every checker's out-parameters are optional, as IsValid's are.
TEST(WalkingStepProblemCheckTest, CanGuessTakesNullOutParameters) {
  WalkingStepOptions options;
  EXPECT_TRUE(WalkingStepProblem::CanGuess(options, nullptr));
  options.task.sl_guess = 5.0;  // beyond the legs' reach
  EXPECT_FALSE(WalkingStepProblem::CanGuess(options, nullptr));
  std::string key;
  EXPECT_FALSE(WalkingStepProblem::CanGuess(options, nullptr, &key));
  EXPECT_EQ(key, "task.sl_guess");
}

INSTANTIATE_TEST_SUITE_P(
    Models, WalkingStepProblemTest,
    ::testing::Values(
        ProblemCase{"biped_mild", &PlanarModel::SeedBiped, 1e3, 20.0, 19},
        ProblemCase{"biped_sharp", &PlanarModel::SeedBiped, 1e5, 100.0, 19},
        ProblemCase{"five_link", &PlanarModel::FiveLinkBiped, 1e3, 20.0, 7}),
    [](const ::testing::TestParamInfo<ProblemCase>& info) {
      return std::string(info.param.name);
    });

}  // namespace
}  // namespace walkopt
