// AutoDiffNlp::AddStateBlock: a functor over z = A u, differentiated over z
// and mapped back, with an optional objective output. Its derivatives are
// compared with central differences of its own values, and its values and
// derivatives with the same problem written with plain blocks (the functor
// computing A u itself, the objective a separate term). A block with curved
// states and objective residuals is compared with the same functor
// differentiated over all states, its objective the explicit 1/2 |r|^2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "finite_difference.h"
#include "walkopt/autodiff_nlp.h"

namespace walkopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kInputs = 5;  // two of them padding, one variable twice
constexpr int kState = 3;

// A: z0 = 2 u0 - u1, z1 = u1 + 0.5 u2, z2 = u4; u3 is padding.
const std::vector<double>& Map() {
  static const std::vector<double> map = {
      2.0, -1.0, 0.0, 0.0, 0.0,  //
      0.0, 1.0,  0.5, 0.0, 0.0,  //
      0.0, 0.0,  0.0, 0.0, 1.0,  //
  };
  return map;
}

// Two constraint rows and (last) an objective term, over z.
struct StateFunctor {
  template <class T>
  bool operator()(const T* z, T* out) const {
    using std::cos;
    using std::exp;
    using std::sin;
    out[0] = sin(z[0]) * z[1] + z[2] * z[2] * z[0];
    out[1] = exp(z[1] * z[2]) - z[0];
    out[2] = z[0] * z[0] * z[1] + cos(z[2]);
    return true;
  }
};

// The same over u: A u written out, then the functor; `output` picks the
// rows (0: both rows, 1: the objective).
template <int kOutput>
struct InputFunctor {
  template <class T>
  bool operator()(const T* u, T* out) const {
    T z[kState];
    for (int s = 0; s < kState; ++s) {
      z[s] = Constant<T>(0.0);
      for (int k = 0; k < kInputs; ++k) {
        const double a = Map()[s * kInputs + k];
        if (a != 0.0) z[s] += Constant<T>(a) * u[k];
      }
    }
    T all[3];
    StateFunctor()(z, all);
    if (kOutput == 0) {
      out[0] = all[0];
      out[1] = all[1];
    } else {
      out[0] = all[2];
    }
    return true;
  }
};

// Variables 0..3; the block reads {0, 1, 2, 3, 1}: u4 = x1 = u1.
const std::vector<int> kBlockInputs = {0, 1, 2, 3, 1};

void BuildStateProblem(AutoDiffNlp* nlp) {
  nlp->AddVariables(4, -kInf, kInf, 0.3, "x");
  StateBlockOptions block;
  block.family = "state";
  block.inputs = kBlockInputs;
  block.state_map = Map();
  block.lower = {0.0, -1.0};
  block.upper = {0.0, 1.0};
  block.adds_objective = true;
  nlp->AddStateBlock<kInputs, kState, 3>(block, StateFunctor());
}

void BuildPlainProblem(AutoDiffNlp* nlp) {
  nlp->AddVariables(4, -kInf, kInf, 0.3, "x");
  nlp->AddConstraintBlock<kInputs, 2>("state", InputFunctor<0>(), kBlockInputs,
                                      {0.0, -1.0}, {0.0, 1.0});
  nlp->AddObjectiveTerm<kInputs>(InputFunctor<1>(), kBlockInputs);
}

struct Triplets {
  std::vector<int> rows, cols;
  std::vector<double> values;
};

Eigen::MatrixXd DenseJacobian(AutoDiffNlp& nlp, const std::vector<double>& x) {
  Triplets t;
  const int nnz = nlp.num_jacobian_nonzeros();
  t.rows.resize(nnz);
  t.cols.resize(nnz);
  t.values.resize(nnz);
  nlp.GetJacobianStructure(t.rows.data(), t.cols.data());
  EXPECT_TRUE(nlp.EvalJacobian(x.data(), t.values.data()));
  Eigen::MatrixXd dense =
      Eigen::MatrixXd::Zero(nlp.num_constraints(), nlp.num_variables());
  for (int k = 0; k < nnz; ++k) dense(t.rows[k], t.cols[k]) += t.values[k];
  return dense;
}

Eigen::MatrixXd DenseHessian(AutoDiffNlp& nlp, const std::vector<double>& x,
                             double sigma, const std::vector<double>& y) {
  Triplets t;
  const int nnz = nlp.num_hessian_nonzeros();
  t.rows.resize(nnz);
  t.cols.resize(nnz);
  t.values.resize(nnz);
  nlp.GetHessianStructure(t.rows.data(), t.cols.data());
  EXPECT_TRUE(nlp.EvalHessian(x.data(), sigma, y.data(), t.values.data()));
  const int n = nlp.num_variables();
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < nnz; ++k) {
    EXPECT_GE(t.rows[k], t.cols[k]);
    dense(t.rows[k], t.cols[k]) += t.values[k];
    if (t.rows[k] != t.cols[k]) dense(t.cols[k], t.rows[k]) += t.values[k];
  }
  return dense;
}

Eigen::VectorXd ToEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size());
}

std::vector<double> RandomPoint(std::mt19937* rng, int n) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> x(n);
  for (double& value : x) value = uniform(*rng);
  return x;
}

TEST(AutoDiffStateBlockTest, DerivativesMatchFiniteDifferences) {
  AutoDiffNlp nlp;
  BuildStateProblem(&nlp);
  AutoDiffNlp reference;  // for the differences: values only
  BuildStateProblem(&reference);
  ASSERT_EQ(nlp.num_constraints(), 2);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<double> x = RandomPoint(&rng, 4);
    const std::vector<double> y = RandomPoint(&rng, 2);
    const double sigma = 0.7;

    auto f = [&](const Eigen::VectorXd& p) {
      Eigen::VectorXd value(1);
      EXPECT_TRUE(reference.EvalObjective(p.data(), value.data()));
      return value;
    };
    std::vector<double> gradient(4);
    ASSERT_TRUE(nlp.EvalGradient(x.data(), gradient.data()));
    const Eigen::MatrixXd fd_gradient =
        numdiff::CentralDifferenceJacobian(f, ToEigen(x));
    EXPECT_LT(numdiff::RowRelativeError(ToEigen(gradient).transpose(),
                                        fd_gradient, 1e-8),
              1e-8);

    auto c = [&](const Eigen::VectorXd& p) {
      Eigen::VectorXd value(2);
      EXPECT_TRUE(reference.EvalConstraints(p.data(), value.data()));
      return value;
    };
    EXPECT_LT(numdiff::RowRelativeError(
                  DenseJacobian(nlp, x),
                  numdiff::CentralDifferenceJacobian(c, ToEigen(x)), 1e-8),
              1e-8);

    // The Hessian of the Lagrangian against differences of its gradient.
    auto lagrangian_gradient = [&](const Eigen::VectorXd& p) {
      std::vector<double> point(p.data(), p.data() + p.size()), g(4);
      EXPECT_TRUE(reference.EvalGradient(point.data(), g.data()));
      const Eigen::MatrixXd jacobian = DenseJacobian(reference, point);
      return Eigen::VectorXd(sigma * ToEigen(g) +
                             jacobian.transpose() * ToEigen(y));
    };
    EXPECT_LT(numdiff::RowRelativeError(DenseHessian(nlp, x, sigma, y),
                                        numdiff::RichardsonDifferenceJacobian(
                                            lagrangian_gradient, ToEigen(x)),
                                        1e-8),
              1e-8);
  }
}

TEST(AutoDiffStateBlockTest, AgreesWithPlainBlocksAndATerm) {
  AutoDiffNlp state, plain;
  BuildStateProblem(&state);
  BuildPlainProblem(&plain);
  ASSERT_EQ(state.num_constraints(), plain.num_constraints());
  std::mt19937 rng(11);
  const std::vector<double> x = RandomPoint(&rng, 4);
  const std::vector<double> y = RandomPoint(&rng, 2);

  double f_state = 0.0, f_plain = 0.0;
  ASSERT_TRUE(state.EvalObjective(x.data(), &f_state));
  ASSERT_TRUE(plain.EvalObjective(x.data(), &f_plain));
  EXPECT_NEAR(f_state, f_plain, 1e-14 * std::max(1.0, std::abs(f_plain)));

  std::vector<double> c_state(2), c_plain(2), g_state(4), g_plain(4);
  ASSERT_TRUE(state.EvalConstraints(x.data(), c_state.data()));
  ASSERT_TRUE(plain.EvalConstraints(x.data(), c_plain.data()));
  ASSERT_TRUE(state.EvalGradient(x.data(), g_state.data()));
  ASSERT_TRUE(plain.EvalGradient(x.data(), g_plain.data()));
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(c_state[i], c_plain[i], 1e-14);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(g_state[j], g_plain[j], 1e-13);
  EXPECT_LT(
      (DenseJacobian(state, x) - DenseJacobian(plain, x)).cwiseAbs().maxCoeff(),
      1e-13);
  for (double sigma : {0.0, 1.3}) {
    EXPECT_LT(
        (DenseHessian(state, x, sigma, y) - DenseHessian(plain, x, sigma, y))
            .cwiseAbs()
            .maxCoeff(),
        1e-12)
        << "sigma = " << sigma;
  }
  // Zero weights everywhere: no second derivatives at all.
  EXPECT_EQ(DenseHessian(state, x, 0.0, {0.0, 0.0}).cwiseAbs().maxCoeff(), 0.0);
}

TEST(AutoDiffStateBlockTest, ObjectiveOnlyBlockAddsNoRows) {
  AutoDiffNlp nlp;
  nlp.AddVariables(4, -kInf, kInf, 0.3, "x");
  StateBlockOptions block;
  block.inputs = kBlockInputs;
  block.state_map = Map();
  block.adds_objective = true;
  // One output: only the objective (out[2] of StateFunctor is not written
  // by this functor, so use a one-output lambda).
  nlp.AddStateBlock<kInputs, kState, 1>(block, [](const auto* z, auto* out) {
    out[0] = z[0] * z[1] * z[2];
    return true;
  });
  EXPECT_EQ(nlp.num_constraints(), 0);
  EXPECT_EQ(nlp.num_jacobian_nonzeros(), 0);
  const std::vector<double> x = {0.5, -0.25, 2.0, 7.0};
  double f = 0.0;
  ASSERT_TRUE(nlp.EvalObjective(x.data(), &f));
  // z = (2 * 0.5 + 0.25, -0.25 + 1, -0.25).
  EXPECT_NEAR(f, 1.25 * 0.75 * -0.25, 1e-15);
  // Its term is not a residual: beside a residual term the objective is no
  // longer 1/2 |r|^2, so no Gauss-Newton Hessian may be built from r.
  AutoDiffNlp mixed;
  mixed.AddVariables(4, -kInf, kInf, 0.3, "x");
  mixed.AddResidualTerm<1, 1>(
      [](const auto* u, auto* r) {
        r[0] = u[0];
        return true;
      },
      {3});
  EXPECT_TRUE(mixed.has_residuals());
  mixed.AddStateBlock<kInputs, kState, 1>(block, [](const auto* z, auto* out) {
    out[0] = z[0] * z[1];
    return true;
  });
  EXPECT_FALSE(mixed.has_residuals());
}

TEST(AutoDiffStateBlockTest, BadStateMapThrowsWithTheFamily) {
  AutoDiffNlp nlp;
  nlp.AddVariables(4, -kInf, kInf, 0.3, "x");
  StateBlockOptions block;
  block.family = "dynamics";
  block.inputs = kBlockInputs;
  block.state_map = std::vector<double>(14, 1.0);
  block.lower = {0.0, 0.0};
  block.upper = {0.0, 0.0};
  block.adds_objective = true;
  try {
    nlp.AddStateBlock<kInputs, kState, 3>(block, StateFunctor());
    FAIL() << "a map of the wrong size was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dynamics"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("15"), std::string::npos);
  }
  block.state_map = Map();
  block.state_map[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((nlp.AddStateBlock<kInputs, kState, 3>(block, StateFunctor())),
               std::invalid_argument);
  block.state_map = Map();
  block.lower = {0.0};  // the rows are 2: the third output is the objective
  try {
    nlp.AddStateBlock<kInputs, kState, 3>(block, StateFunctor());
    FAIL() << "bounds of the wrong size were accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("AddStateBlock(\"dynamics\")"), std::string::npos)
        << message;
    EXPECT_NE(message.find("need 2 entries"), std::string::npos) << message;
    EXPECT_NE(message.find("the last output is the objective"),
              std::string::npos)
        << message;
  }
  block.lower = {0.0, 0.0};
  block.inputs.pop_back();
  try {
    nlp.AddStateBlock<kInputs, kState, 3>(block, StateFunctor());
    FAIL() << "too few inputs were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("AddStateBlock(\"dynamics\")"),
              std::string::npos)
        << e.what();
  }
  block.inputs = kBlockInputs;
  // After Finalize() any addition is the logic error of adding late, a bad
  // one as well (not the invalid_argument, itself a logic_error, of its map).
  nlp.Finalize();
  block.state_map = std::vector<double>(14, 1.0);
  try {
    nlp.AddStateBlock<kInputs, kState, 3>(block, StateFunctor());
    FAIL() << "an addition after Finalize() was accepted";
  } catch (const std::invalid_argument& e) {
    FAIL() << "the map was checked first: " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("the NLP is finalized"),
              std::string::npos)
        << e.what();
  }
}

// ---- Curved states and objective residuals --------------------------------

// Over 4 states: every output is affine in z2, z3 jointly for fixed z0, z1.
// Outputs: two rows, then two residuals.
struct PartlyAffineFunctor {
  template <class T>
  bool operator()(const T* z, T* out) const {
    using std::cos;
    using std::exp;
    using std::sin;
    out[0] = sin(z[0]) * z[2] + z[1] * z[1] * z[3] + exp(z[1]);
    out[1] = z[0] * z[1] + cos(z[0]) * (z[2] - Scale(2.0, z[3]));
    out[2] = z[0] * z[2] + z[1];
    out[3] = exp(z[0]) * z[3] - z[2] * z[1];
    return true;
  }
};

// The same rows and the objective 1/2 (r0^2 + r1^2) written out.
struct ExplicitObjectiveFunctor {
  template <class T>
  bool operator()(const T* z, T* out) const {
    T all[4];
    PartlyAffineFunctor()(z, all);
    out[0] = all[0];
    out[1] = all[1];
    out[2] = Scale(0.5, all[2] * all[2] + all[3] * all[3]);
    return true;
  }
};

// z0 = u0 + u1, z1 = u1, z2 = 2 u2 - u0, z3 = u3.
StateBlockOptions PartlyAffineBlock() {
  StateBlockOptions block;
  block.family = "partly_affine";
  block.inputs = {0, 1, 2, 3};
  block.state_map = {1.0,  1.0, 0.0, 0.0,  //
                     0.0,  1.0, 0.0, 0.0,  //
                     -1.0, 0.0, 2.0, 0.0,  //
                     0.0,  0.0, 0.0, 1.0};
  block.lower = {-1.0, 0.0};
  block.upper = {1.0, 0.0};
  block.adds_objective = true;
  return block;
}

// Curved states listed out of order, with one outer slot to spare.
void BuildCurvedProblem(AutoDiffNlp* nlp) {
  nlp->AddVariables(4, -kInf, kInf, 0.3, "x");
  StateBlockOptions block = PartlyAffineBlock();
  block.curved_states = {1, 0};
  block.objective_residuals = 2;
  nlp->AddStateBlock<4, 4, 4, 3>(block, PartlyAffineFunctor());
}

void BuildExplicitProblem(AutoDiffNlp* nlp) {
  nlp->AddVariables(4, -kInf, kInf, 0.3, "x");
  nlp->AddStateBlock<4, 4, 3>(PartlyAffineBlock(), ExplicitObjectiveFunctor());
}

TEST(AutoDiffStateBlockTest, CurvedStatesAndResidualsAgreeWithTheFullForm) {
  AutoDiffNlp curved, full;
  BuildCurvedProblem(&curved);
  BuildExplicitProblem(&full);
  ASSERT_EQ(curved.num_constraints(), 2);
  ASSERT_EQ(curved.num_hessian_nonzeros(), full.num_hessian_nonzeros());
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<double> x = RandomPoint(&rng, 4);
    const std::vector<double> y = RandomPoint(&rng, 2);
    double f_curved = 0.0, f_full = 0.0;
    ASSERT_TRUE(curved.EvalObjective(x.data(), &f_curved));
    ASSERT_TRUE(full.EvalObjective(x.data(), &f_full));
    EXPECT_NEAR(f_curved, f_full, 1e-14 * std::max(1.0, std::abs(f_full)));
    std::vector<double> g_curved(4), g_full(4);
    ASSERT_TRUE(curved.EvalGradient(x.data(), g_curved.data()));
    ASSERT_TRUE(full.EvalGradient(x.data(), g_full.data()));
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(g_curved[j], g_full[j], 1e-13);
    EXPECT_LT((DenseJacobian(curved, x) - DenseJacobian(full, x))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-13);
    for (double sigma : {0.0, 0.8}) {
      const Eigen::MatrixXd h = DenseHessian(curved, x, sigma, y);
      EXPECT_LT((h - DenseHessian(full, x, sigma, y)).cwiseAbs().maxCoeff(),
                1e-12)
          << "sigma = " << sigma;
      // And against differences of the exact gradient of the Lagrangian.
      auto lagrangian_gradient = [&](const Eigen::VectorXd& p) {
        std::vector<double> point(p.data(), p.data() + p.size()), g(4);
        EXPECT_TRUE(full.EvalGradient(point.data(), g.data()));
        const Eigen::MatrixXd jacobian = DenseJacobian(full, point);
        return Eigen::VectorXd(sigma * ToEigen(g) +
                               jacobian.transpose() * ToEigen(y));
      };
      EXPECT_LT(numdiff::RowRelativeError(h,
                                          numdiff::RichardsonDifferenceJacobian(
                                              lagrangian_gradient, ToEigen(x)),
                                          1e-8),
                1e-8);
    }
  }
}

TEST(AutoDiffStateBlockTest, BadCurvedStatesOrResidualsThrow) {
  auto add = [](const StateBlockOptions& block) {
    AutoDiffNlp nlp;
    nlp.AddVariables(4, -kInf, kInf, 0.3, "x");
    nlp.AddStateBlock<4, 4, 4, 2>(block, PartlyAffineFunctor());
  };
  auto message = [&](const StateBlockOptions& block) {
    try {
      add(block);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  StateBlockOptions block = PartlyAffineBlock();
  block.objective_residuals = 2;
  block.curved_states = {0, 1};
  EXPECT_NO_THROW(add(block));
  block.curved_states = {};
  EXPECT_NE(message(block).find("kNumCurved = 2 < kNumState = 4"),
            std::string::npos);
  block.curved_states = {0, 1, 2};
  EXPECT_NE(message(block).find("more than kNumCurved"), std::string::npos);
  block.curved_states = {0, 4};
  EXPECT_NE(message(block).find("curved state 4 is out of range [0, 4)"),
            std::string::npos);
  block.curved_states = {1, 1};
  EXPECT_NE(message(block).find("curved state 1 is repeated"),
            std::string::npos);
  block.curved_states = {0, 1};
  block.objective_residuals = 5;
  EXPECT_NE(message(block).find("objective_residuals"), std::string::npos);
  block.objective_residuals = 2;
  block.adds_objective = false;
  EXPECT_NE(message(block).find("partly_affine"), std::string::npos);
}

}  // namespace
}  // namespace walkopt
