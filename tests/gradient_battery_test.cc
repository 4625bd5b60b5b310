// One gradient battery over every templated functor of the physics core.
//
// Each case is a functor with `int num_inputs() const`, `int num_outputs()
// const` and `template <class T> void operator()(const T* x, T* y) const`,
// plus a sampler of random inputs. At every sample the battery checks that
//  - the ceres::Jet value equals the double value;
//  - the Jet Jacobian matches central finite differences of the double
//    function (step eps^(1/3), scaled per case where the function has a short
//    length scale);
//  - the nested Jet<Jet<double, N>, N> value and gradient equal the
//    first-order ones, and its Hessian matches central differences of the
//    Jet gradient and is symmetric;
//  - where a case declares inputs in which the functor is affine (jointly,
//    for fixed other inputs), every second derivative between two of them
//    is exactly zero: what AddStateBlock's curved_states rely on.
// The worst relative errors are printed and recorded as test properties.
// Adding a functor is one line in AllCases(). The functors scale by model
// constants with Scale (scalar.h); a test below holds it to the product
// with Constant<T> that it replaces.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "finite_difference.h"
#include "walking_step_functors.h"
#include "walkopt/contact_terms.h"
#include "walkopt/cubic_bspline.h"
#include "walkopt/inverse_dynamics.h"
#include "walkopt/kinematics.h"
#include "walkopt/planar_model.h"
#include "walkopt/scalar.h"

namespace walkopt {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

constexpr int kSamples = 20;
constexpr double kTolerance = 1e-6;
// Jet sizes: one small and one large, so that each templated algorithm is
// instantiated a few times only; unused derivative slots stay zero.
constexpr int kSmallJet = 4;
constexpr int kLargeJet = 32;

// ---------------------------------------------------------------- models --

// Inertias, a branch, a joint at its parent's proximal end, a tip inside a
// branch: every feature of PlanarModel that the presets leave out.
PlanarModel BranchedTree() {
  auto link = [](const char* name, int parent, double length, double mass,
                 double position, double inertia, bool at_proximal) {
    Link l;
    l.name = name;
    l.parent = parent;
    l.length = length;
    l.mass = mass;
    l.mass_position = position;
    l.inertia = inertia;
    l.attach_to_parent_proximal = at_proximal;
    return l;
  };
  return PlanarModel("branched_tree",
                     {link("a", -1, 0.7, 2.0, 0.3, 0.05, false),
                      link("b", 0, 0.5, 1.5, 0.5, 0.02, false),
                      link("c", 1, 0.4, 0.8, 0.1, 0.01, true),
                      link("d", 1, 0.6, 1.1, 0.45, 0.03, false),
                      link("e", 2, 0.3, 0.5, 0.3, 0.0, false)},
                     4, 9.81);
}

// -------------------------------------------------------------- functors --

// Heap scratch: a nested Jet KinematicsData is too large for the stack.
template <typename T>
std::unique_ptr<KinematicsData<T>> NewData() {
  return std::make_unique<KinematicsData<T>>();
}

// x = (q, qd, qdd) -> every field of KinematicsData.
struct KinematicsFunctor {
  PlanarModel model;
  int num_inputs() const { return 3 * model.num_coordinates(); }
  int num_outputs() const {
    const int n = model.num_links();
    return 3 * n + 6 * (n + 1) + 6 * n + 6 + 2;
  }
  template <typename T>
  void operator()(const T* x, T* y) const {
    const int nc = model.num_coordinates();
    const int n = model.num_links();
    auto data = NewData<T>();
    ComputeKinematics(model, x, x + nc, x + 2 * nc, data.get());
    auto put = [&y](const Point2<T>& p) {
      *y++ = p.x;
      *y++ = p.y;
    };
    for (int i = 0; i < n; ++i) {
      *y++ = data->phi[i];
      *y++ = data->phid[i];
      *y++ = data->phidd[i];
    }
    for (int i = 0; i <= n; ++i) {
      put(data->P[i]);
      put(data->Pd[i]);
      put(data->Pdd[i]);
    }
    for (int i = 0; i < n; ++i) {
      put(data->C[i]);
      put(data->Cd[i]);
      put(data->Cdd[i]);
    }
    put(data->G);
    put(data->Gd);
    put(data->Gdd);
    *y++ = data->H_G;
    *y++ = data->Hd_G;
  }
};

struct TipPositionFunctor {
  PlanarModel model;
  int num_inputs() const { return model.num_coordinates(); }
  int num_outputs() const { return 2; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    TipPosition(model, x, y);
  }
};

struct TipJacobianFunctor {
  PlanarModel model;
  int num_inputs() const { return model.num_coordinates(); }
  int num_outputs() const { return 2 * model.num_coordinates(); }
  template <typename T>
  void operator()(const T* x, T* y) const {
    TipJacobian(model, x, y);
  }
};

// x = (q, qd, qdd, lambda) -> tau.
struct InverseDynamicsFunctor {
  PlanarModel model;
  int num_inputs() const { return 3 * model.num_coordinates() + 2; }
  int num_outputs() const { return model.num_coordinates(); }
  template <typename T>
  void operator()(const T* x, T* y) const {
    const int nc = model.num_coordinates();
    auto data = NewData<T>();
    InverseDynamics(model, x, x + nc, x + 2 * nc, x + 3 * nc, y, data.get());
  }
};

// x = (q, qd, qdd, lambda) -> r7, with tau_3F from the inverse dynamics.
struct NormalForceResidualFunctor {
  PlanarModel model;
  double a;
  int num_inputs() const { return 3 * model.num_coordinates() + 2; }
  int num_outputs() const { return 1; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    const int nc = model.num_coordinates();
    const T* lambda = x + 3 * nc;
    auto data = NewData<T>();
    T tau[3 + PlanarModel::kMaxLinks];
    InverseDynamics(model, x, x + nc, x + 2 * nc, lambda, tau, data.get());
    y[0] = NormalForceResidual(model, *data, tau[2], lambda, a);
  }
};

// x = (q, qd, qdd, lambda, sl) -> every ContactTerms field.
struct ContactTermsFunctor {
  PlanarModel model;
  ContactCoefficients coefficients;
  int num_inputs() const { return 3 * model.num_coordinates() + 3; }
  int num_outputs() const { return 7; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    const int nc = model.num_coordinates();
    const T* lambda = x + 3 * nc;
    auto data = NewData<T>();
    T tau[3 + PlanarModel::kMaxLinks];
    InverseDynamics(model, x, x + nc, x + 2 * nc, lambda, tau, data.get());
    ContactTerms<T> terms;
    EvaluateContactTerms(model, coefficients, *data, tau, lambda, x[3 * nc + 2],
                         &terms);
    y[0] = terms.normal_force;
    y[1] = terms.friction;
    y[2] = terms.sliding_avoidance;
    y[3] = terms.stance_normal;
    y[4] = terms.swing_normal;
    y[5] = terms.stance_cone;
    y[6] = terms.swing_cone;
  }
};

struct ContactGateFunctor {
  double a;
  int num_inputs() const { return 1; }
  int num_outputs() const { return 1; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    y[0] = ContactGate(x[0], a);
  }
};

struct SlidingDirectionFunctor {
  double b;
  int num_inputs() const { return 1; }
  int num_outputs() const { return 1; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    y[0] = SlidingDirection(x[0], b);
  }
};

// x = (xd4, lambda_x, lambda_y).
struct FrictionResidualFunctor {
  double mu_dynamic, b;
  int num_inputs() const { return 3; }
  int num_outputs() const { return 1; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    y[0] = FrictionResidual(x[0], x + 1, mu_dynamic, b);
  }
};

// x = (normal, tangential).
struct FrictionConeFunctor {
  double mu_static;
  int num_inputs() const { return 2; }
  int num_outputs() const { return 1; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    y[0] = FrictionConeMargin(x[0], x[1], mu_static);
  }
};

// x = (lambda_y, x4, sl).
struct SlidingAvoidanceFunctor {
  int num_inputs() const { return 3; }
  int num_outputs() const { return 1; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    y[0] = SlidingAvoidanceResidual(x[0], x[1], x[2]);
  }
};

// x = control points -> (q, qd, qdd) at t.
struct BSplineFunctor {
  CubicBSpline spline;
  double t;
  int num_inputs() const { return spline.num_control_points(); }
  int num_outputs() const { return 3; }
  template <typename T>
  void operator()(const T* x, T* y) const {
    spline.Evaluate(x, t, &y[0], &y[1], &y[2]);
  }
};

// A node functor of the walking step (walking_step_functors.h) over the node
// state z, with the torque cost as residuals: the form the NLP's blocks
// differentiate over their curved states only.
template <class Constraints>
struct NodeFunctor {
  std::shared_ptr<const PlanarModel> model;
  bool lambda_is_variable = true;
  static constexpr int kMaxResiduals = PlanarModel::kMaxLinks;
  using Functor = walking::WithTorqueResiduals<Constraints, kMaxResiduals>;
  int num_inputs() const { return 3 * model->num_links() + 4; }
  int num_outputs() const {
    return Constraints::kNumOutputs + model->num_links();
  }
  template <typename T>
  void operator()(const T* z, T* y) const {
    walking::NodeContext node;
    node.model = model.get();
    node.lambda_is_variable = lambda_is_variable;
    node.contact.contact_sharpness = 2.0;  // mild, as for the terms above
    node.contact.sliding_sharpness = 3.0;
    node.clearance = 0.02;
    node.cost_weight = 1e-3;
    node.weight = model->total_mass() * model->gravity();
    node.length = 0.8;
    node.period = 0.5;
    T all[Functor::kNumOutputs];
    Functor{node}(z, all);
    std::copy(all, all + num_outputs(), y);
  }
};

// A boundary functor of the walking step (TipPlacement, TipVelocity) over
// the node state z.
template <class F>
struct BoundaryFunctor {
  std::shared_ptr<const PlanarModel> model;
  int num_inputs() const { return 3 * model->num_links() + 4; }
  int num_outputs() const { return F::kNumOutputs; }
  template <typename T>
  void operator()(const T* z, T* y) const {
    walking::NodeContext node;
    node.model = model.get();
    node.length = 0.8;
    node.period = 0.5;
    F{node}(z, y);
  }
};

// -------------------------------------------------------------- samplers --

using Sampler = std::function<Vector(std::mt19937*)>;

double Uniform(std::mt19937* rng, double low, double high) {
  return std::uniform_real_distribution<double>(low, high)(*rng);
}

// Blocks of uniform entries: {count, low, high}, in order.
struct Block {
  int count;
  double low, high;
};

Sampler Blocks(std::vector<Block> blocks) {
  return [blocks](std::mt19937* rng) {
    std::vector<double> x;
    for (const Block& block : blocks) {
      for (int k = 0; k < block.count; ++k) {
        x.push_back(Uniform(rng, block.low, block.high));
      }
    }
    return Vector(Eigen::Map<Vector>(x.data(), x.size()));
  };
}

constexpr double kPi = 3.14159265358979323846;

std::vector<Block> Configuration(const PlanarModel& model) {
  return {{2, -1.0, 1.0}, {model.num_coordinates() - 2, -kPi, kPi}};
}

// (q, qd, qdd[, lambda[, sl]]) of a model.
Sampler StateSampler(const PlanarModel& model, int extra_lambda, int extra_sl) {
  const int nc = model.num_coordinates();
  std::vector<Block> blocks = Configuration(model);
  blocks.push_back({nc, -3.0, 3.0});
  blocks.push_back({nc, -10.0, 10.0});
  if (extra_lambda > 0) blocks.push_back({extra_lambda, -200.0, 200.0});
  if (extra_sl > 0) blocks.push_back({extra_sl, 0.1, 0.6});
  return Blocks(blocks);
}

// A node state z: q, qd, qdd of the joints, lambda (units of M g), sl, the
// elastic slack.
Sampler NodeStateSampler(const PlanarModel& model) {
  const int n = model.num_links();
  return Blocks({{n, -kPi, kPi},
                 {n, -3.0, 3.0},
                 {n, -10.0, 10.0},
                 {2, -1.0, 1.0},
                 {1, 0.1, 0.6},
                 {1, 0.0, 0.1}});
}

// --------------------------------------------------------------- battery --

struct BatteryCase {
  std::string name;
  int num_inputs = 0;
  int jet_size = 0;  // N of the Jets; must be >= num_inputs
  double step = numdiff::DefaultCentralStep();   // for Jacobians
  double hessian_step = std::pow(2.2e-16, 0.2);  // Richardson, for Hessians
  Sampler sample;
  std::function<Vector(const Vector&)> evaluate;
  std::function<void(const Vector&, Vector*, Matrix*)> evaluate_jet;
  // Value, gradient (Jacobian) and per-output Hessians from nested Jets.
  std::function<void(const Vector&, Vector*, Matrix*, std::vector<Matrix>*)>
      evaluate_nested;
  std::vector<int> affine_inputs;  // the functor is affine in these jointly
};

BatteryCase Affine(BatteryCase c, int first, int count) {
  for (int k = first; k < first + count; ++k) c.affine_inputs.push_back(k);
  return c;
}

// qdd, lambda and the slack of a node state (NodeStateSampler).
BatteryCase NodeAffine(BatteryCase c, const PlanarModel& model) {
  const int n = model.num_links();
  c = Affine(std::move(c), 2 * n, n + 2);
  c.affine_inputs.push_back(3 * n + 3);
  return c;
}

template <int N, class Functor>
BatteryCase MakeCase(std::string name, Functor functor, Sampler sample,
                     double step_scale = 1.0) {
  using Jet = ceres::Jet<double, N>;
  using Nested = ceres::Jet<Jet, N>;
  BatteryCase c;
  c.name = std::move(name);
  c.num_inputs = functor.num_inputs();
  c.jet_size = N;
  c.step *= step_scale;
  c.hessian_step *= step_scale;
  c.sample = std::move(sample);
  const int n = functor.num_inputs();
  const int m = functor.num_outputs();
  c.evaluate = [functor, m](const Vector& x) {
    Vector y(m);
    functor(x.data(), y.data());
    return y;
  };
  c.evaluate_jet = [functor, n, m](const Vector& x, Vector* value,
                                   Matrix* jacobian) {
    std::vector<Jet> xj(n), yj(m);
    for (int i = 0; i < n; ++i) xj[i] = Jet(x[i], i);
    functor(xj.data(), yj.data());
    value->resize(m);
    jacobian->resize(m, n);
    for (int r = 0; r < m; ++r) {
      (*value)[r] = yj[r].a;
      jacobian->row(r) = yj[r].v.head(n).transpose();
    }
  };
  c.evaluate_nested = [functor, n, m](const Vector& x, Vector* value,
                                      Matrix* gradient,
                                      std::vector<Matrix>* hessians) {
    std::vector<Nested> xj(n), yj(m);
    for (int i = 0; i < n; ++i) xj[i] = Nested(Jet(x[i], i), i);
    functor(xj.data(), yj.data());
    value->resize(m);
    gradient->resize(m, n);
    hessians->assign(m, Matrix(n, n));
    for (int r = 0; r < m; ++r) {
      (*value)[r] = yj[r].a.a;
      gradient->row(r) = yj[r].a.v.head(n).transpose();
      for (int j = 0; j < n; ++j) {
        (*hessians)[r].row(j) = yj[r].v[j].v.head(n).transpose();
      }
    }
  };
  return c;
}

std::vector<BatteryCase> AllCases() {
  const PlanarModel pendulum = PlanarModel::DoublePendulum();
  const PlanarModel seed = PlanarModel::SeedBiped();
  const PlanarModel five = PlanarModel::FiveLinkBiped();
  const PlanarModel tree = BranchedTree();
  // Mild smoothing so that random states exercise both factors of r7 and
  // (8); the sharp table-1 values get their own scalar cases below.
  ContactCoefficients mild;
  mild.contact_sharpness = 2.0;
  mild.sliding_sharpness = 3.0;
  const ContactCoefficients sharp;
  constexpr int L = kLargeJet;
  constexpr int S = kSmallJet;
  const auto seed_ptr = std::make_shared<const PlanarModel>(seed);
  const auto five_ptr = std::make_shared<const PlanarModel>(five);
  const auto tree_ptr = std::make_shared<const PlanarModel>(tree);
  const int nc_seed = seed.num_coordinates();
  const int nc_tree = tree.num_coordinates();
  using walking::FirstNodeConstraints;
  using walking::InteriorNodeConstraints;
  using walking::LastNodeConstraints;
  auto gate_sampler = [](double a) {
    const double width = 3.0 / std::sqrt(a);
    return Blocks({{1, -width, width}});
  };
  return {
      MakeCase<L>("kinematics_pendulum", KinematicsFunctor{pendulum},
                  StateSampler(pendulum, 0, 0)),
      MakeCase<L>("kinematics_seed", KinematicsFunctor{seed},
                  StateSampler(seed, 0, 0)),
      MakeCase<L>("kinematics_five_link", KinematicsFunctor{five},
                  StateSampler(five, 0, 0)),
      MakeCase<L>("kinematics_tree", KinematicsFunctor{tree},
                  StateSampler(tree, 0, 0)),
      MakeCase<L>("tip_position_seed", TipPositionFunctor{seed},
                  Blocks(Configuration(seed))),
      MakeCase<L>("tip_position_tree", TipPositionFunctor{tree},
                  Blocks(Configuration(tree))),
      MakeCase<L>("tip_jacobian_seed", TipJacobianFunctor{seed},
                  Blocks(Configuration(seed))),
      MakeCase<L>("tip_jacobian_tree", TipJacobianFunctor{tree},
                  Blocks(Configuration(tree))),
      MakeCase<L>("inverse_dynamics_pendulum", InverseDynamicsFunctor{pendulum},
                  StateSampler(pendulum, 2, 0)),
      Affine(MakeCase<L>("inverse_dynamics_seed", InverseDynamicsFunctor{seed},
                         StateSampler(seed, 2, 0)),
             2 * nc_seed, nc_seed + 2),
      MakeCase<L>("inverse_dynamics_five_link", InverseDynamicsFunctor{five},
                  StateSampler(five, 2, 0)),
      Affine(MakeCase<L>("inverse_dynamics_tree", InverseDynamicsFunctor{tree},
                         StateSampler(tree, 2, 0)),
             2 * nc_tree, nc_tree + 2),
      Affine(
          MakeCase<L>("normal_force_residual_seed",
                      NormalForceResidualFunctor{seed, mild.contact_sharpness},
                      StateSampler(seed, 2, 0)),
          2 * nc_seed, nc_seed + 2),
      Affine(
          MakeCase<L>("normal_force_residual_tree",
                      NormalForceResidualFunctor{tree, mild.contact_sharpness},
                      StateSampler(tree, 2, 0)),
          2 * nc_tree, nc_tree + 2),
      MakeCase<L>("contact_terms_seed", ContactTermsFunctor{seed, mild},
                  StateSampler(seed, 2, 1)),
      MakeCase<L>("contact_terms_five_link", ContactTermsFunctor{five, mild},
                  StateSampler(five, 2, 1)),
      MakeCase<S>("contact_gate_mild", ContactGateFunctor{1e3},
                  gate_sampler(1e3), 1.0 / std::sqrt(1e3)),
      MakeCase<S>("contact_gate_sharp", ContactGateFunctor{1e5},
                  gate_sampler(1e5), 1.0 / std::sqrt(1e5)),
      MakeCase<S>("sliding_direction_mild", SlidingDirectionFunctor{20.0},
                  Blocks({{1, -0.15, 0.15}}), 1.0 / 20.0),
      MakeCase<S>("sliding_direction_sharp", SlidingDirectionFunctor{100.0},
                  Blocks({{1, -0.03, 0.03}}), 1.0 / 100.0),
      MakeCase<S>(
          "friction_residual_sharp",
          FrictionResidualFunctor{sharp.mu_dynamic, sharp.sliding_sharpness},
          Blocks({{1, -0.03, 0.03}, {2, -200.0, 200.0}}),
          1.0 / sharp.sliding_sharpness),
      MakeCase<S>("friction_cone", FrictionConeFunctor{sharp.mu_static},
                  Blocks({{2, -200.0, 200.0}})),
      MakeCase<S>("sliding_avoidance", SlidingAvoidanceFunctor{},
                  Blocks({{1, 0.0, 300.0}, {2, -0.6, 0.6}})),
      MakeCase<L>("bspline_start", BSplineFunctor{CubicBSpline(9, 0.5), 0.0},
                  Blocks({{9, -2.0, 2.0}})),
      MakeCase<L>("bspline_interior",
                  BSplineFunctor{CubicBSpline(9, 0.5), 0.2137},
                  Blocks({{9, -2.0, 2.0}})),
      MakeCase<L>("bspline_end", BSplineFunctor{CubicBSpline(6, 0.4), 0.4},
                  Blocks({{6, -2.0, 2.0}})),
      NodeAffine(MakeCase<L>("node_first_seed",
                             NodeFunctor<FirstNodeConstraints>{seed_ptr, false},
                             NodeStateSampler(seed)),
                 seed),
      NodeAffine(MakeCase<L>("node_interior_seed",
                             NodeFunctor<InteriorNodeConstraints>{seed_ptr},
                             NodeStateSampler(seed)),
                 seed),
      NodeAffine(MakeCase<L>("node_last_seed",
                             NodeFunctor<LastNodeConstraints>{seed_ptr},
                             NodeStateSampler(seed)),
                 seed),
      NodeAffine(MakeCase<L>("node_interior_five_link",
                             NodeFunctor<InteriorNodeConstraints>{five_ptr},
                             NodeStateSampler(five)),
                 five),
      NodeAffine(MakeCase<L>("tip_placement_seed",
                             BoundaryFunctor<walking::TipPlacement>{seed_ptr},
                             NodeStateSampler(seed)),
                 seed),
      NodeAffine(MakeCase<L>("tip_velocity_seed",
                             BoundaryFunctor<walking::TipVelocity>{seed_ptr},
                             NodeStateSampler(seed)),
                 seed),
      NodeAffine(MakeCase<L>("tip_velocity_tree",
                             BoundaryFunctor<walking::TipVelocity>{tree_ptr},
                             NodeStateSampler(tree)),
                 tree),
  };
}

class GradientBattery : public ::testing::TestWithParam<BatteryCase> {};

// Hessians from central differences of the first-order Jet gradient,
// stacked as rows (output r, input j).
Matrix StackedFiniteDifferenceHessians(const BatteryCase& c, const Vector& x,
                                       int num_outputs) {
  const int n = c.num_inputs;
  auto gradient = [&c, n, num_outputs](const Vector& point) {
    Vector value;
    Matrix jacobian;
    c.evaluate_jet(point, &value, &jacobian);
    Vector stacked(num_outputs * n);
    for (int r = 0; r < num_outputs; ++r) {
      stacked.segment(r * n, n) = jacobian.row(r).transpose();
    }
    return stacked;
  };
  return numdiff::RichardsonDifferenceJacobian(gradient, x, c.hessian_step);
}

Matrix Stack(const std::vector<Matrix>& hessians) {
  const int n = hessians.empty() ? 0 : static_cast<int>(hessians[0].rows());
  Matrix stacked(n * hessians.size(), n);
  for (size_t r = 0; r < hessians.size(); ++r) {
    stacked.middleRows(r * n, n) = hessians[r];
  }
  return stacked;
}

// Error relative to each row of the reference. Finite-difference rounding
// scales with the whole function, not with one row, so rows far below the
// matrix's largest entry get that entry times 1e-4 as their scale: errors
// below ~1e-10 of the function's scale are beneath the references'
// resolution and are not judged.
double MixedRelativeError(const Matrix& a, const Matrix& reference) {
  const double scale =
      reference.size() == 0 ? 0.0 : reference.cwiseAbs().maxCoeff();
  return numdiff::RowRelativeError(a, reference, std::max(1e-4 * scale, 1e-12));
}

TEST_P(GradientBattery, JetsMatchDoublesAndFiniteDifferences) {
  const BatteryCase& c = GetParam();
  double worst_jacobian = 0.0, worst_hessian = 0.0, worst_asymmetry = 0.0;
  for (int sample = 0; sample < kSamples; ++sample) {
    std::mt19937 rng(20240 + 7919 * sample);
    const Vector x = c.sample(&rng);
    ASSERT_EQ(x.size(), c.num_inputs) << c.name;
    ASSERT_LE(c.num_inputs, c.jet_size) << c.name << ": Jet too small";
    const Vector value = c.evaluate(x);
    ASSERT_TRUE(value.allFinite()) << c.name << " at " << x.transpose();

    Vector jet_value;
    Matrix jacobian;
    c.evaluate_jet(x, &jet_value, &jacobian);
    for (int r = 0; r < value.size(); ++r) {
      EXPECT_EQ(jet_value[r], value[r]) << c.name << " output " << r;
    }
    const Matrix fd = numdiff::CentralDifferenceJacobian(c.evaluate, x, c.step);
    const double jacobian_error = MixedRelativeError(jacobian, fd);
    EXPECT_LT(jacobian_error, kTolerance)
        << c.name << " sample " << sample << "\nJet:\n"
        << jacobian << "\nFD:\n"
        << fd;
    worst_jacobian = std::max(worst_jacobian, jacobian_error);

    Vector nested_value;
    Matrix nested_gradient;
    std::vector<Matrix> hessians;
    c.evaluate_nested(x, &nested_value, &nested_gradient, &hessians);
    for (int r = 0; r < value.size(); ++r) {
      EXPECT_EQ(nested_value[r], value[r]) << c.name << " output " << r;
    }
    EXPECT_LE(MixedRelativeError(nested_gradient, jacobian), 1e-14) << c.name;
    const Matrix stacked = Stack(hessians);
    const Matrix fd_hessian =
        StackedFiniteDifferenceHessians(c, x, static_cast<int>(value.size()));
    const double hessian_error = MixedRelativeError(stacked, fd_hessian);
    EXPECT_LT(hessian_error, kTolerance) << c.name << " sample " << sample;
    for (size_t r = 0; r < hessians.size(); ++r) {
      for (int i : c.affine_inputs) {
        for (int j : c.affine_inputs) {
          EXPECT_EQ(hessians[r](i, j), 0.0)
              << c.name << ": output " << r << " is not affine in inputs " << i
              << " and " << j;
        }
      }
    }
    worst_hessian = std::max(worst_hessian, hessian_error);
    const double hessian_scale = std::max(
        stacked.size() == 0 ? 0.0 : stacked.cwiseAbs().maxCoeff(), 1e-300);
    for (const Matrix& h : hessians) {
      worst_asymmetry =
          std::max(worst_asymmetry,
                   (h - h.transpose()).cwiseAbs().maxCoeff() / hessian_scale);
    }
  }
  EXPECT_LT(worst_asymmetry, 1e-12) << c.name;
  std::ostringstream report;
  report << std::scientific << std::setprecision(2) << std::left
         << std::setw(30) << c.name << " inputs " << std::setw(3)
         << c.num_inputs << " max rel. error: Jacobian " << worst_jacobian
         << ", Hessian " << worst_hessian << ", Hessian asymmetry "
         << worst_asymmetry;
  std::cout << "[battery] " << report.str() << "\n";
  RecordProperty("max_relative_error_jacobian", std::to_string(worst_jacobian));
  RecordProperty("max_relative_error_hessian", std::to_string(worst_hessian));
}

// Scale(c, x) is Constant<T>(c) * x without the product rule: the same
// value and derivative parts, bit for bit, at every nesting depth.
TEST(ScaleTest, EqualsTheProductWithAConstant) {
  using Jet = ceres::Jet<double, kSmallJet>;
  using Nested = ceres::Jet<Jet, kSmallJet>;
  std::mt19937 rng(4242);
  auto random = [&rng] { return Uniform(&rng, -3.0, 3.0); };
  auto random_jet = [&random] {
    Jet jet(random());
    for (int k = 0; k < kSmallJet; ++k) jet.v[k] = random();
    return jet;
  };
  for (int trial = 0; trial < 20; ++trial) {
    const double c = trial == 0 ? 0.0 : random();
    const double x = random();
    EXPECT_EQ(Scale(c, x), Constant<double>(c) * x);

    const Jet jet = random_jet();
    const Jet scaled = Scale(c, jet), product = Constant<Jet>(c) * jet;
    EXPECT_EQ(scaled.a, product.a);
    EXPECT_TRUE(scaled.v == product.v) << scaled << " " << product;

    Nested nested(random_jet());
    for (int k = 0; k < kSmallJet; ++k) nested.v[k] = random_jet();
    const Nested nested_scaled = Scale(c, nested);
    const Nested nested_product = Constant<Nested>(c) * nested;
    EXPECT_EQ(nested_scaled.a.a, nested_product.a.a);
    EXPECT_TRUE(nested_scaled.a.v == nested_product.a.v);
    for (int k = 0; k < kSmallJet; ++k) {
      EXPECT_EQ(nested_scaled.v[k].a, nested_product.v[k].a) << k;
      EXPECT_TRUE(nested_scaled.v[k].v == nested_product.v[k].v) << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PhysicsCore, GradientBattery,
                         ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<BatteryCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace walkopt
