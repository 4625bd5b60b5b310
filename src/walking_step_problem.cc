#include "walkopt/walking_step_problem.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "walking_step_blocks.h"
#include "walking_step_functors.h"
#include "walkopt/forward_dynamics.h"
#include "walkopt/inverse_dynamics.h"
#include "walkopt/kinematics.h"

namespace walkopt {
namespace {

using walking::BlockKind;
using walking::BlockRequest;
using walking::NodeContext;

constexpr double kInf = std::numeric_limits<double>::infinity();
// sl appears as sl^-2.5 in f0: keep it away from 0 even when v_min = 0.
constexpr double kMinHalfStep = 1e-3;

const WalkingStepOptions& Validated(const WalkingStepOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  return options;
}

// eps(t) = h 4 (t/T) (1 - t/T): zero at both ends, h at mid-step.
double Clearance(const StepTask& task, double t) {
  const double s = t / task.period;
  return task.clearance_height * 4.0 * s * (1.0 - s);
}

// Trapezoidal weights of the N nodes on [0, T].
double TrapezoidWeight(const StepTask& task, int node) {
  const double h = task.period / (task.num_nodes - 1);
  return (node == 0 || node == task.num_nodes - 1) ? 0.5 * h : h;
}

int AddRequest(const BlockRequest& request, int num_links, AutoDiffNlp* nlp) {
  if (walking::NodeBlockSize(num_links) == walking::kBipedNodeInputs) {
    return walking::AddNodeBlock<walking::kBipedNodeInputs>(request, nlp);
  }
  return walking::AddNodeBlock<walking::kPaddedNodeInputs>(request, nlp);
}

// The symmetry block's sizes: both boundary nodes' control points.
constexpr int kBipedSymmetryInputs = 2 * 4 * 4;
constexpr int kPaddedSymmetryInputs = 2 * 4 * PlanarModel::kMaxLinks;

// What the index functions throw for an index the problem does not have.
void CheckIndex(const char* what, int index, int size) {
  if (index < 0 || index >= size) {
    throw std::out_of_range(std::string("WalkingStepProblem: ") + what + " " +
                            std::to_string(index) + " is out of range [0, " +
                            std::to_string(size) + ")");
  }
}

}  // namespace

WalkingStepProblem::WalkingStepProblem(const WalkingStepOptions& options,
                                       double a, double b)
    : options_(Validated(options)),
      contact_sharpness_(a),
      sliding_sharpness_(b),
      spline_(options.task.num_control_points, options.task.period),
      num_joints_(options.model.num_links()),
      num_control_points_(options.task.num_control_points),
      nlp_(std::make_unique<AutoDiffNlp>()) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b)) {
    throw std::invalid_argument("contact and sliding sharpness must be > 0");
  }
  AddVariables();
  AddNodeBlocks();
  AddBoundaryBlocks();
  AddJointLimitBlocks();
  nlp_->AddLinearObjectiveTerm<1>(
      walking::ElasticPenalty{options_.contact.complementarity_penalty},
      {slack_index_});
  nlp_->Finalize();
  const std::vector<double> guess = InitialGuess();
  for (int j = 0; j < static_cast<int>(guess.size()); ++j) {
    nlp_->SetStartingPoint(j, guess[j]);
  }
}

double WalkingStepProblem::SlLower(const StepTask& task) {
  return std::max(task.min_speed * task.period, kMinHalfStep);
}

double WalkingStepProblem::node_time(int h) const {
  if (h == num_nodes() - 1) return options_.task.period;
  return options_.task.period * h / (num_nodes() - 1);
}

int WalkingStepProblem::control_point_index(int joint, int k) const {
  CheckIndex("joint", joint, num_joints_);
  CheckIndex("control point", k, num_control_points_);
  return joint * num_control_points_ + k;
}

int WalkingStepProblem::lambda_x_index(int node) const {
  CheckIndex("node", node, num_nodes());
  return node == 0 ? -1 : lambda_offset_ + 2 * (node - 1);
}

int WalkingStepProblem::lambda_y_index(int node) const {
  CheckIndex("node", node, num_nodes());
  return node == 0 ? -1 : lambda_offset_ + 2 * (node - 1) + 1;
}

std::string WalkingStepProblem::row_family(int i) const {
  CheckIndex("constraint row", i, nlp_->num_constraints());
  return nlp_->constraint_family(i);
}

int WalkingStepProblem::NumVariables(const WalkingStepOptions& options) {
  return options.model.num_links() * options.task.num_control_points +
         2 * (options.task.num_nodes - 1) + 2;
}

void WalkingStepProblem::AddVariables() {
  const int n = num_joints_ * num_control_points_;
  nlp_->AddVariables(n, -kInf, kInf, 0.0, "control_point");
  lambda_offset_ = n;
  for (int h = 1; h < num_nodes(); ++h) {
    // In units of the body weight M g (walking_step_functors.h, Scaling).
    nlp_->AddVariables(1, -kInf, kInf, 0.0, "lambda_x/Mg");
    // (4): the swing foot can only push.
    nlp_->AddVariables(1, 0.0, kInf, 0.0, "lambda_y/Mg");
  }
  const StepTask& task = options_.task;
  sl_lower_ = SlLower(task);
  sl_index_ = nlp_->AddVariables(1, sl_lower_, kInf,
                                 std::max(task.sl_guess, sl_lower_), "sl");
  slack_index_ = nlp_->AddVariables(1, 0.0, kInf, 0.0, "complementarity_slack");
  assert(nlp_->num_variables() == NumVariables(options_));
}

// The node's control points, lambda and sl, padded with sl's index (the
// functors never read the padding).
std::vector<int> WalkingStepProblem::NodeInputs(int node) const {
  const int first = spline_.FirstControlPoint(node_time(node));
  std::vector<int> inputs;
  for (int j = 0; j < num_joints_; ++j) {
    for (int k = 0; k < 4; ++k) {
      inputs.push_back(control_point_index(j, first + k));
    }
  }
  inputs.push_back(node == 0 ? sl_index_ : lambda_x_index(node));
  inputs.push_back(node == 0 ? sl_index_ : lambda_y_index(node));
  inputs.push_back(sl_index_);
  inputs.push_back(slack_index_);
  inputs.resize(walking::NodeBlockSize(num_joints_), sl_index_);
  return inputs;
}

// Names the rows just added, the last families.size() ones, in the NLP.
void WalkingStepProblem::NameRows(const std::vector<std::string>& families) {
  const int first = nlp_->num_constraints() - static_cast<int>(families.size());
  for (size_t k = 0; k < families.size(); ++k) {
    nlp_->SetConstraintFamily(first + static_cast<int>(k), families[k]);
  }
}

namespace {

// The unit of lengths in the scaled rows: the longest path from P0 to the
// end of a link (the stance leg plus whatever it carries).
double LegLength(const PlanarModel& model) {
  double longest = 0.0;
  for (int i = 0; i < model.num_links(); ++i) {
    double length = 0.0;
    for (int k = i; k >= 0; k = model.links()[k].parent) {
      length += model.links()[k].length;
    }
    longest = std::max(longest, length);
  }
  return longest > 0.0 ? longest : 1.0;
}

NodeContext MakeContext(const WalkingStepOptions& options,
                        const CubicBSpline& spline, double a, double b,
                        double t, bool lambda_is_variable) {
  NodeContext node;
  node.model = &options.model;
  spline.Basis(t, node.weights[0], node.weights[1], node.weights[2]);
  node.lambda_is_variable = lambda_is_variable;
  node.contact.mu_static = options.contact.mu_static;
  node.contact.mu_dynamic = options.contact.mu_dynamic;
  node.contact.contact_sharpness = a;
  node.contact.sliding_sharpness = b;
  node.clearance = Clearance(options.task, t);
  node.weight = options.model.total_mass() * options.model.gravity();
  node.length = LegLength(options.model);
  node.period = options.task.period;
  return node;
}

BlockRequest Request(BlockKind kind, const NodeContext& node,
                     std::vector<int> inputs, std::vector<double> lower,
                     std::vector<double> upper) {
  BlockRequest request;
  request.kind = kind;
  request.node = node;
  request.inputs = std::move(inputs);
  request.lower = std::move(lower);
  request.upper = std::move(upper);
  return request;
}

}  // namespace

void WalkingStepProblem::AddNodeBlocks() {
  const int last = num_nodes() - 1;
  const double mass = options_.model.total_mass();
  const double g = options_.model.gravity();
  // f0's normalization M^2 g^1.5 (sl^2.5 is in the functor).
  const double normalization = mass * mass * g * std::sqrt(g);
  for (int h = 0; h <= last; ++h) {
    NodeContext node = MakeContext(options_, spline_, contact_sharpness_,
                                   sliding_sharpness_, node_time(h), h > 0);
    // The node's share of f0 rides on its constraint block.
    node.cost_weight = TrapezoidWeight(options_.task, h) / normalization;
    const std::vector<int> inputs = NodeInputs(h);
    BlockRequest request;
    std::vector<std::string> rows;
    if (h == 0) {
      request = Request(BlockKind::kFirstNode, node, inputs, {0.0, 0.0, 0.0},
                        {kInf, kInf, kInf});
      request.family = "stance_contact";
      rows = {"stance_unilateral", "stance_friction_cone",
              "stance_friction_cone"};
    } else if (h < last) {
      request = Request(
          BlockKind::kInteriorNode, node, inputs,
          {-kInf, 0.0, -kInf, 0.0, -kInf, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
          {0.0, kInf, 0.0, kInf, 0.0, kInf, kInf, kInf, kInf, kInf, kInf,
           kInf});
      request.family = "node_contact";
      rows = {"normal_force",
              "normal_force",
              "friction",
              "friction",
              "sliding_avoidance",
              "sliding_avoidance",
              "swing_friction_cone",
              "swing_friction_cone",
              "stance_unilateral",
              "stance_friction_cone",
              "stance_friction_cone",
              "clearance"};
    } else {
      request = Request(BlockKind::kLastNode, node, inputs,
                        {-kInf, 0.0, -kInf, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
                        {0.0, kInf, 0.0, kInf, kInf, kInf, 0.0, 0.0, 0.0});
      request.family = "final_contact";
      rows = {"normal_force",    "normal_force",        "friction",
              "friction",        "swing_friction_cone", "swing_friction_cone",
              "final_unloading", "final_unloading",     "final_unloading"};
    }
    AddRequest(request, num_joints_, nlp_.get());
    NameRows(rows);
  }
}

namespace {

// True when P4(0) = (-sl, 0) follows from P4(T) = (sl, 0) and the mirrored
// posture: every link is traversed reversed by its mirror (whose length
// PlanarModel::IsValid makes equal to its own), as on the seed's biped.
bool StartPlacementIsImplied(const PlanarModel& model) {
  for (const Link& link : model.links()) {
    if (link.mirror < 0 || !link.mirror_reversed) return false;
  }
  return true;
}

}  // namespace

void WalkingStepProblem::AddBoundaryBlocks() {
  const int last = num_nodes() - 1;
  const NodeContext first_node = MakeContext(
      options_, spline_, contact_sharpness_, sliding_sharpness_, 0.0, false);
  const NodeContext last_node =
      MakeContext(options_, spline_, contact_sharpness_, sliding_sharpness_,
                  options_.task.period, true);

  BlockRequest end = Request(BlockKind::kTipPlacement, last_node,
                             NodeInputs(last), {0.0, 0.0}, {0.0, 0.0});
  end.family = "foot_placement";
  AddRequest(end, num_joints_, nlp_.get());
  NameRows({"foot_placement", "foot_placement"});
  if (options_.task.soft_landing) {
    BlockRequest landing = Request(BlockKind::kTipVelocity, last_node,
                                   NodeInputs(last), {0.0, 0.0}, {0.0, 0.0});
    landing.family = "landing_velocity";
    AddRequest(landing, num_joints_, nlp_.get());
    NameRows({"landing_velocity", "landing_velocity"});
  }
  if (!StartPlacementIsImplied(options_.model)) {
    BlockRequest start = Request(BlockKind::kTipPlacement, first_node,
                                 NodeInputs(0), {0.0, 0.0}, {0.0, 0.0});
    start.sign = -1.0;
    start.family = "foot_placement";
    AddRequest(start, num_joints_, nlp_.get());
    NameRows({"foot_placement", "foot_placement"});
  }

  // Symmetry: both boundary nodes' control points, 4 per joint each. The
  // rows are linear in them: no Hessian, a Jacobian taken once.
  // (TipPlacement is not linear: the tip depends on the angles by cos, sin.)
  std::vector<int> inputs;
  for (int node : {0, last}) {
    const int first = spline_.FirstControlPoint(node_time(node));
    for (int j = 0; j < num_joints_; ++j) {
      for (int k = 0; k < 4; ++k) {
        inputs.push_back(control_point_index(j, first + k));
      }
    }
  }
  for (int i = 0; i < num_joints_; ++i) {
    walking::SymmetryConstraints symmetry{first_node, last_node, i};
    if (num_joints_ == 4) {
      nlp_->AddLinearConstraintBlock<kBipedSymmetryInputs, 2>(
          "symmetry", symmetry, inputs, {0.0, 0.0}, {0.0, 0.0});
    } else {
      std::vector<int> padded = inputs;
      padded.resize(kPaddedSymmetryInputs, inputs.back());
      nlp_->AddLinearConstraintBlock<kPaddedSymmetryInputs, 2>(
          "symmetry", symmetry, padded, {0.0, 0.0}, {0.0, 0.0});
    }
    NameRows({"symmetry_posture", "symmetry_velocity"});
  }
}

void WalkingStepProblem::AddJointLimitBlocks() {
  if (!options_.task.joint_limits) return;
  for (int j = 0; j < num_joints_; ++j) {
    const Link& link = options_.model.links()[j];
    if (!std::isfinite(link.joint_min) && !std::isfinite(link.joint_max)) {
      continue;
    }
    for (int h = 0; h < num_nodes(); ++h) {
      const double t = node_time(h);
      walking::JointAngle angle;
      double rate[4], accel[4];
      spline_.Basis(t, angle.weights, rate, accel);
      const int first = spline_.FirstControlPoint(t);
      std::vector<int> inputs;
      for (int k = 0; k < 4; ++k) {
        inputs.push_back(control_point_index(j, first + k));
      }
      nlp_->AddLinearConstraintBlock<4, 1>("joint_limits", angle, inputs,
                                           {link.joint_min}, {link.joint_max});
      NameRows({"joint_limits"});
    }
  }
}

void WalkingStepProblem::CheckSize(const std::vector<double>& x,
                                   const char* function) const {
  if (static_cast<int>(x.size()) != nlp_->num_variables()) {
    throw std::invalid_argument(
        std::string("WalkingStepProblem::") + function + ": x has " +
        std::to_string(x.size()) + " entries, the problem " +
        std::to_string(nlp_->num_variables()) + " variables");
  }
}

TrajectorySample WalkingStepProblem::Sample(const std::vector<double>& x,
                                            double t) const {
  CheckSize(x, "Sample");
  if (std::isnan(t)) {
    throw std::invalid_argument("WalkingStepProblem::Sample: t is NaN");
  }
  t = std::clamp(t, 0.0, options_.task.period);
  const PlanarModel& model = options_.model;
  const int nc = model.num_coordinates();
  TrajectorySample s;
  s.t = t;
  s.q.assign(nc, 0.0);
  s.qd.assign(nc, 0.0);
  s.qdd.assign(nc, 0.0);
  s.tau.assign(nc, 0.0);
  for (int j = 0; j < num_joints_; ++j) {
    const double* points = &x[control_point_index(j, 0)];
    spline_.Evaluate(points, t, &s.q[walking::kRoot + j],
                     &s.qd[walking::kRoot + j], &s.qdd[walking::kRoot + j]);
  }
  const std::array<double, 2> lambda =
      Lambda(x, t, model.total_mass() * model.gravity());
  s.lambda_x = lambda[0];
  s.lambda_y = lambda[1];

  KinematicsData<double> k;
  ComputeKinematics(model, s.q.data(), s.qd.data(), s.qdd.data(), &k);
  const double force[2] = {s.lambda_x, s.lambda_y};
  InverseDynamics(model, k, force, s.tau.data());
  const int tip = model.tip_link() + 1;
  s.foot_x = k.P[tip].x;
  s.foot_y = k.P[tip].y;
  s.foot_xd = k.Pd[tip].x;
  s.foot_yd = k.Pd[tip].y;
  s.clearance = Clearance(options_.task, t);
  s.com_x = k.G.x;
  s.com_y = k.G.y;
  s.kinetic_energy = KineticEnergy(model, s.q.data(), s.qd.data());
  return s;
}

std::array<double, 2> WalkingStepProblem::Lambda(const std::vector<double>& x,
                                                 double t, double scale) const {
  const double position =
      std::clamp(t / options_.task.period, 0.0, 1.0) * (num_nodes() - 1);
  const int left = std::min(static_cast<int>(position), num_nodes() - 2);
  const double w = position - left;
  auto at = [&](int node, int axis) {
    const int index = axis == 0 ? lambda_x_index(node) : lambda_y_index(node);
    return index < 0 ? 0.0 : scale * x[index];
  };
  return {(1.0 - w) * at(left, 0) + w * at(left + 1, 0),
          (1.0 - w) * at(left, 1) + w * at(left + 1, 1)};
}

double WalkingStepProblem::TorqueCost(const std::vector<double>& x) const {
  CheckSize(x, "TorqueCost");
  const double mass = options_.model.total_mass();
  const double g = options_.model.gravity();
  const double sl = x[sl_index_];
  double integral = 0.0;
  for (int h = 0; h < num_nodes(); ++h) {
    const TrajectorySample s = Sample(x, node_time(h));
    double sum = 0.0;
    for (int j = 0; j < num_joints_; ++j) {
      sum += s.tau[walking::kRoot + j] * s.tau[walking::kRoot + j];
    }
    integral += TrapezoidWeight(options_.task, h) * sum;
  }
  return integral / (mass * mass * std::pow(g, 1.5) * std::pow(sl, 2.5));
}

double WalkingStepProblem::CostOfTransport(const std::vector<double>& x) const {
  CheckSize(x, "CostOfTransport");
  const double mass = options_.model.total_mass();
  const double g = options_.model.gravity();
  double integral = 0.0;
  for (int h = 0; h < num_nodes(); ++h) {
    const TrajectorySample s = Sample(x, node_time(h));
    double power = 0.0;
    for (int j = 0; j < num_joints_; ++j) {
      power += std::abs(s.tau[walking::kRoot + j] * s.qd[walking::kRoot + j]);
    }
    integral += TrapezoidWeight(options_.task, h) * power;
  }
  return integral / (mass * g * x[sl_index_]);
}

double WalkingStepProblem::ComplementarityResidual(
    std::vector<double> x) const {
  CheckSize(x, "ComplementarityResidual");
  x[slack_index_] = 0.0;
  std::vector<double> c(nlp_->num_constraints());
  if (!nlp_->EvalConstraints(x.data(), c.data())) return 0.0;
  double worst = 0.0;
  for (size_t i = 0; i < c.size(); ++i) {
    const std::string f = nlp_->constraint_family(i);
    if (f == "normal_force" || f == "friction" || f == "sliding_avoidance") {
      worst = std::max(worst, std::abs(c[i]));
    }
  }
  return worst;
}

std::vector<ConstraintFamilyViolation> WalkingStepProblem::Violations(
    std::vector<double> x) const {
  CheckSize(x, "Violations");
  x[slack_index_] = 0.0;  // the violations of the unrelaxed rows
  const int m = nlp_->num_constraints();
  const int n = nlp_->num_variables();
  std::vector<double> xl(n), xu(n), cl(m), cu(m), c(m);
  nlp_->GetBounds(xl.data(), xu.data(), cl.data(), cu.data());
  const bool finite = nlp_->EvalConstraints(x.data(), c.data());
  std::vector<ConstraintFamilyViolation> result;
  auto record = [&result](const std::string& family, double violation) {
    for (ConstraintFamilyViolation& v : result) {
      if (v.family == family) {
        v.max_violation = std::max(v.max_violation, violation);
        return;
      }
    }
    result.push_back({family, violation});
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < m; ++i) {
    const double v = finite ? std::max({cl[i] - c[i], c[i] - cu[i], 0.0}) : nan;
    record(nlp_->constraint_family(static_cast<int>(i)), v);
  }
  double bounds = 0.0;
  for (int j = 0; j < n; ++j) {
    bounds = std::max({bounds, xl[j] - x[j], x[j] - xu[j]});
  }
  record("bounds", bounds);
  return result;
}

}  // namespace walkopt
