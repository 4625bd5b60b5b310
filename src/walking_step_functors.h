// The per-node functors of the walking-step transcription (docs/formulation.md
// maps every seed equation to one of them). Each is evaluated by AutoDiffNlp
// with double, ceres::Jet and nested Jets over the node's local inputs only.
//
// Node input layout, for a model with n links (biped joints):
//   inputs[4 j + k], j < n, k < 4   control point first + k of joint j, where
//                                   first = spline.FirstControlPoint(t_h)
//   inputs[4 n], inputs[4 n + 1]    lambda_x, lambda_y at the node
//   inputs[4 n + 2]                 sl
//   inputs[4 n + 3]                 the elastic complementarity slack s
//   inputs[4 n + 4 ...]             padding up to the block size (ignored)
// At node 0 lambda is fixed at 0 and its slots are padding too.
//
// Node state layout. The node functors read the node's intrinsic state
// z = A u rather than the inputs u: the joints enter only through
// q, qd, qdd = basis weights times 4 control points, so the blocks are
// differentiated over 3 n + 4 values instead of 4 n + 4 (AddStateBlock,
// autodiff_nlp.h; A is NodeStateMap in walking_step_blocks.h):
//   z[j], z[n + j], z[2 n + j]      q, qd, qdd of joint j
//   z[3 n], z[3 n + 1]              lambda_x, lambda_y (units of M g; 0 at
//                                   node 0, where A has no entries for them)
//   z[3 n + 2]                      sl
//   z[3 n + 3]                      the elastic complementarity slack s
//   z[3 n + 4 ...]                  padding up to the state size (ignored)
//
// Scaling. lambda is a variable in units of the body weight M g, and every
// row is written dimensionless (forces over M g, lengths over the leg length
// L, velocities over L / T), so that all variables and rows are O(1): the
// cones, quadratic in the forces, would otherwise span ten decades.
#ifndef WALKOPT_WALKING_STEP_FUNCTORS_H_
#define WALKOPT_WALKING_STEP_FUNCTORS_H_

#include <cmath>

#include "walkopt/contact_terms.h"
#include "walkopt/inverse_dynamics.h"
#include "walkopt/kinematics.h"
#include "walkopt/planar_model.h"
#include "walkopt/scalar.h"

namespace walkopt {
namespace walking {

constexpr int kRoot = PlanarModel::kNumRootCoordinates;
constexpr int kMaxCoordinates = kRoot + PlanarModel::kMaxLinks;

// What every node functor knows of its node; immutable.
struct NodeContext {
  const PlanarModel* model = nullptr;  // owned by the problem
  double weights[3][4] = {};           // spline basis for q, qd, qdd
  bool lambda_is_variable = true;      // false at node 0
  ContactCoefficients contact;
  double clearance = 0.0;    // eps(t_h), m
  double cost_weight = 0.0;  // quadrature weight / normalization
  double weight = 1.0;       // M g, N: the unit of lambda
  double length = 1.0;       // L, m: the unit of lengths
  double period = 1.0;       // T, s: L / T is the unit of speed
  int num_links() const { return model->num_links(); }
};

template <typename T>
struct NodeState {
  T q[kMaxCoordinates];
  T qd[kMaxCoordinates];
  T qdd[kMaxCoordinates];
  T lambda[2];
  T sl;
  T slack;  // the elastic bound on the complementarity rows
};

// The node state z from the node's inputs u (both layouts above): what
// the state map A computes, written out. The blocks use A; this is for code
// that evaluates the functors on the input layout (NodeLayout).
template <typename T>
void StateFromInputs(const NodeContext& node, const T* in, T* z) {
  const int n = node.num_links();
  for (int j = 0; j < n; ++j) {
    for (int d = 0; d < 3; ++d) {
      T sum = Scale(node.weights[d][0], in[4 * j]);
      for (int k = 1; k < 4; ++k) {
        sum += Scale(node.weights[d][k], in[4 * j + k]);
      }
      z[d * n + j] = sum;
    }
  }
  const T zero = Constant<T>(0.0);
  z[3 * n] = node.lambda_is_variable ? in[4 * n] : zero;
  z[3 * n + 1] = node.lambda_is_variable ? in[4 * n + 1] : zero;
  z[3 * n + 2] = in[4 * n + 2];
  z[3 * n + 3] = in[4 * n + 3];
}

// The whole node state from z: joints (the root held at 0), lambda in N
// (0 at node 0) and sl.
template <typename T>
void GatherState(const NodeContext& node, const T* z, NodeState<T>* s) {
  const int n = node.num_links();
  for (int i = 0; i < kRoot; ++i) {
    s->q[i] = s->qd[i] = s->qdd[i] = Constant<T>(0.0);
  }
  for (int j = 0; j < n; ++j) {
    s->q[kRoot + j] = z[j];
    s->qd[kRoot + j] = z[n + j];
    s->qdd[kRoot + j] = z[2 * n + j];
  }
  if (node.lambda_is_variable) {
    s->lambda[0] = Scale(node.weight, z[3 * n]);
    s->lambda[1] = Scale(node.weight, z[3 * n + 1]);
  } else {
    s->lambda[0] = s->lambda[1] = Constant<T>(0.0);
  }
  s->sl = z[3 * n + 2];
  s->slack = z[3 * n + 3];
}

// phi_i(0) - phi_m(T) for a symmetric gait: 0 for a link that is its own
// mirror (a trunk); +-pi for a leg link traversed reversed by its mirror,
// on the branch continuous with walking: a stance-side link (the one of the
// pair nearer P0, so with the smaller index) points up at 0 where its
// mirror points down at T, +pi; its mirror -pi.
inline double MirrorShift(const PlanarModel& model, int i) {
  const Link& link = model.links()[i];
  if (link.mirror < 0 || !link.mirror_reversed) return 0.0;
  return i < link.mirror ? M_PI : -M_PI;
}

// Kinematics and inverse dynamics of one node. The scratch is large for
// nested Jets (kinematics.h), so it lives once per thread and scalar type.
template <typename T>
struct NodeDynamics {
  NodeState<T> state;
  KinematicsData<T> kinematics;
  T tau[kMaxCoordinates];

  // `z` is the node state (layout above).
  static NodeDynamics& Evaluate(const NodeContext& node, const T* z) {
    static thread_local NodeDynamics scratch;
    GatherState(node, z, &scratch.state);
    ComputeKinematics(*node.model, scratch.state.q, scratch.state.qd,
                      scratch.state.qdd, &scratch.kinematics);
    InverseDynamics(*node.model, scratch.kinematics, scratch.state.lambda,
                    scratch.tau);
    return scratch;
  }
};

// The reciprocals of the units that make each row dimensionless, applied
// with Scale (scalar.h).
struct Scales {
  explicit Scales(const NodeContext& node)
      : force(1.0 / node.weight),
        length(1.0 / node.length),
        moment(1.0 / (node.weight * node.length)),
        power(node.period / (node.weight * node.length)) {}
  double force, length, moment, power;
};

template <typename T>
Point2<T> Tip(const NodeContext& node, const KinematicsData<T>& k) {
  return Difference(k.P[node.model->tip_link() + 1], k.P[0]);
}

// The node's complementarity terms (6)-(8), dimensionless (see Scaling
// above); the cones are written as faces below, not from these terms.
template <typename T>
ContactTerms<T> ScaledContactTerms(const NodeContext& node,
                                   const NodeDynamics<T>& d) {
  ContactTerms<T> t;
  EvaluateContactTerms(*node.model, node.contact, d.kinematics, d.tau,
                       d.state.lambda, d.state.sl, &t);
  const Scales u(node);
  t.normal_force = Scale(u.moment, t.normal_force);
  t.friction = Scale(u.power, t.friction);
  t.sliding_avoidance = Scale(u.moment, t.sliding_avoidance);
  return t;
}

// The friction cone of a planar contact as its two faces, mu N - F >= 0 and
// mu N + F >= 0: exactly the cone mu N >= |F|, with gradients that do not
// vanish at N = F = 0 as those of the squared form mu^2 N^2 - F^2 do.
template <typename T>
void ConeFaces(const T& normal, const T& tangential, double mu, T* out) {
  const T normal_limit = Scale(mu, normal);
  out[0] = normal_limit - tangential;
  out[1] = normal_limit + tangential;
}

// A complementarity residual r relaxed by the elastic slack s >= 0 as
// r - s <= 0 and r + s >= 0 (|r| <= s).
template <typename T>
void Elastic(const T& residual, const T& slack, T* out) {
  out[0] = residual - slack;
  out[1] = residual + slack;
}

// The stance foot's unilateral contact (4) and friction cone faces (5):
// three rows.
template <typename T>
void StanceRows(const NodeContext& node, const NodeDynamics<T>& d, T* out) {
  const Scales u(node);
  out[0] = Scale(u.force, d.tau[1]);
  ConeFaces(out[0], Scale(u.force, d.tau[0]), node.contact.mu_static, out + 1);
}

// The swing foot's friction cone faces (5): two rows.
template <typename T>
void SwingConeRows(const NodeContext& node, const NodeDynamics<T>& d, T* out) {
  const Scales u(node);
  ConeFaces(Scale(u.force, d.state.lambda[1]),
            Scale(u.force, d.state.lambda[0]), node.contact.mu_static, out);
}

// Node 0: the stance foot's unilateral contact and friction cone, (4)-(5).
// lambda(0) = 0 makes every swing-foot term vanish identically there.
// Each node functor reads the node state z; Rows() writes its rows from the
// node's dynamics so that WithTorqueCost can share them.
struct FirstNodeConstraints {
  static constexpr int kNumOutputs = 3;
  NodeContext node;
  template <typename T>
  bool operator()(const T* z, T* out) const {
    Rows(node, NodeDynamics<T>::Evaluate(node, z), out);
    return true;
  }
  template <typename T>
  static void Rows(const NodeContext& node, const NodeDynamics<T>& d, T* out) {
    StanceRows(node, d, out);
  }
};

// Interior nodes: (7), (8), (6) elastic, |r| <= s (two rows each); swing
// cone faces (5), stance unilateral (4) and cone faces (5), swing-foot
// clearance (2) >= 0.
struct InteriorNodeConstraints {
  static constexpr int kNumOutputs = 12;
  NodeContext node;
  template <typename T>
  bool operator()(const T* z, T* out) const {
    Rows(node, NodeDynamics<T>::Evaluate(node, z), out);
    return true;
  }
  template <typename T>
  static void Rows(const NodeContext& node, const NodeDynamics<T>& d, T* out) {
    const ContactTerms<T> terms = ScaledContactTerms(node, d);
    const T& s = d.state.slack;
    Elastic(terms.normal_force, s, out);
    Elastic(terms.friction, s, out + 2);
    Elastic(terms.sliding_avoidance, s, out + 4);
    SwingConeRows(node, d, out + 6);
    StanceRows(node, d, out + 8);
    out[11] = Scale(Scales(node).length,
                    Tip(node, d.kinematics).y - Constant<T>(node.clearance));
  }
};

// Node N-1: (7), (8) elastic, swing cone faces (5), and the unloaded
// stance foot (3):
// tau_F(T) = 0. Clearance and sliding avoidance are implied there by
// P4(T) = (sl, 0) and are left out.
struct LastNodeConstraints {
  static constexpr int kNumOutputs = 9;
  NodeContext node;
  template <typename T>
  bool operator()(const T* z, T* out) const {
    Rows(node, NodeDynamics<T>::Evaluate(node, z), out);
    return true;
  }
  template <typename T>
  static void Rows(const NodeContext& node, const NodeDynamics<T>& d, T* out) {
    const ContactTerms<T> terms = ScaledContactTerms(node, d);
    const Scales u(node);
    Elastic(terms.normal_force, d.state.slack, out);
    Elastic(terms.friction, d.state.slack, out + 2);
    SwingConeRows(node, d, out + 4);
    out[6] = Scale(u.force, d.tau[0]);
    out[7] = Scale(u.force, d.tau[1]);
    out[8] = Scale(u.moment, d.tau[2]);
  }
};

// P4 = (sign sl, 0) at a boundary node, (2): sign = +1 at T, -1 at 0.
struct TipPlacement {
  static constexpr int kNumOutputs = 2;
  NodeContext node;
  double sign = 1.0;
  template <typename T>
  bool operator()(const T* z, T* out) const {
    static thread_local NodeState<T> s;  // large for nested Jets
    GatherState(node, z, &s);
    T tip[2];
    TipPosition(*node.model, s.q, tip);
    const double inverse_length = 1.0 / node.length;
    out[0] = Scale(inverse_length, tip[0] - Scale(sign, s.sl));
    out[1] = Scale(inverse_length, tip[1]);
    return true;
  }
};

// The swing foot's velocity at the node, over L / T: 0 at T for a landing
// at rest (task.soft_landing).
struct TipVelocity {
  static constexpr int kNumOutputs = 2;
  NodeContext node;
  template <typename T>
  bool operator()(const T* z, T* out) const {
    static thread_local NodeState<T> s;  // large for nested Jets
    static thread_local T jacobian[2 * kMaxCoordinates];
    GatherState(node, z, &s);
    TipJacobian(*node.model, s.q, jacobian);
    const int nc = node.model->num_coordinates();
    const double unit = node.period / node.length;
    for (int r = 0; r < 2; ++r) {
      T velocity = Constant<T>(0.0);
      for (int c = 0; c < nc; ++c) velocity += jacobian[r * nc + c] * s.qd[c];
      out[r] = Scale(unit, velocity);
    }
    return true;
  }
};

// The node's share of f0 = int sum_i tau_i^2 dt / (M^2 g^1.5 sl^2.5): the
// quadrature weight and M^2 g^1.5 are folded into node.cost_weight.
struct NodeTorqueCost {
  static constexpr int kNumOutputs = 1;
  NodeContext node;
  template <typename T>
  bool operator()(const T* z, T* value) const {
    return Cost(node, NodeDynamics<T>::Evaluate(node, z), value);
  }
  // False where sl <= 0 (outside the cost's domain).
  template <typename T>
  static bool Cost(const NodeContext& node, const NodeDynamics<T>& d,
                   T* value) {
    using std::sqrt;
    T sum = Constant<T>(0.0);
    for (int j = 0; j < node.num_links(); ++j) {
      sum += d.tau[kRoot + j] * d.tau[kRoot + j];
    }
    const T& sl = d.state.sl;
    if (!(ValueOf(sl) > 0.0)) return false;
    *value = Scale(node.cost_weight, sum) / (sl * sl * sqrt(sl));
    return true;
  }
  // The same share as 1/2 sum_j r_j^2, r_j = sqrt(2 w) tau_j / sl^1.25 for
  // the n joints; slots n ... kNumResiduals - 1 (padding) are 0.
  template <typename T, int kNumResiduals>
  static bool Residuals(const NodeContext& node, const NodeDynamics<T>& d,
                        T* r) {
    using std::sqrt;
    const T& sl = d.state.sl;
    if (!(ValueOf(sl) > 0.0)) return false;
    const T factor = Scale(std::sqrt(2.0 * node.cost_weight),
                           Constant<T>(1.0) / (sl * sqrt(sqrt(sl))));
    for (int j = 0; j < kNumResiduals; ++j) {
      r[j] =
          j < node.num_links() ? d.tau[kRoot + j] * factor : Constant<T>(0.0);
    }
    return true;
  }
};

// A node's constraint rows and its share of f0 in one functor (outputs: the
// rows, then the cost), so that the node's dynamics are evaluated, and
// differentiated, once for both. The blocks use WithTorqueResiduals below;
// the micro-benchmarks keep this form as their reference.
template <class Constraints>
struct WithTorqueCost {
  static constexpr int kNumOutputs = Constraints::kNumOutputs + 1;
  NodeContext node;
  template <typename T>
  bool operator()(const T* z, T* out) const {
    const NodeDynamics<T>& d = NodeDynamics<T>::Evaluate(node, z);
    Constraints::Rows(node, d, out);
    return NodeTorqueCost::Cost(node, d, out + Constraints::kNumOutputs);
  }
};

// WithTorqueCost with the cost as kNumResiduals torque residuals
// (NodeTorqueCost::Residuals), the form in which every output of a node
// functor is affine in qdd, lambda and the slack jointly: the blocks
// declare only q, qd and sl curved (NodeCurvedStates), which makes their
// Hessian cheaper.
template <class Constraints, int kNumResiduals>
struct WithTorqueResiduals {
  static constexpr int kNumOutputs = Constraints::kNumOutputs + kNumResiduals;
  NodeContext node;
  template <typename T>
  bool operator()(const T* z, T* out) const {
    const NodeDynamics<T>& d = NodeDynamics<T>::Evaluate(node, z);
    Constraints::Rows(node, d, out);
    return NodeTorqueCost::Residuals<T, kNumResiduals>(
        node, d, out + Constraints::kNumOutputs);
  }
};

// A node functor evaluated on the node's inputs u instead of its state:
// z = StateFromInputs(u) in T, then the functor. Differentiating this over
// u is what the blocks avoid; the micro-benchmarks measure the difference.
template <class Functor>
struct NodeLayout {
  Functor functor;
  template <typename T>
  bool operator()(const T* in, T* out) const {
    T z[3 * PlanarModel::kMaxLinks + 4];
    StateFromInputs(functor.node, in, z);
    return functor(z, out);
  }
};

// Symmetric gait for one link i: phi_i(0) = phi_m(T) + MirrorShift(i) and
// phidot_i(0) = phidot_m(T), m the link's mirror. Inputs: node 0's control
// points of every joint, then node N-1's, in the node layout (4 per joint),
// then padding. The rows are linear in the control points (the problem
// adds them with AddLinearConstraintBlock).
struct SymmetryConstraints {
  static constexpr int kNumOutputs = 2;
  NodeContext first;
  NodeContext last;
  int link = 0;
  template <typename T>
  bool operator()(const T* in, T* out) const {
    const PlanarModel& model = *first.model;
    const Link& self = model.links()[link];
    const int mirror = self.mirror < 0 ? link : self.mirror;
    const T* end_inputs = in + 4 * model.num_links();
    const double shift = MirrorShift(model, link);
    out[0] = AbsoluteAngle(first, in, link, 0) -
             AbsoluteAngle(last, end_inputs, mirror, 0) - Constant<T>(shift);
    out[1] = AbsoluteAngle(first, in, link, 1) -
             AbsoluteAngle(last, end_inputs, mirror, 1);
    return true;
  }

 private:
  // phi_i (derivative 0) or its rate (1): the relative angles summed along
  // the path from the root, rot0 being held at 0. Written without a
  // NodeState, which for the Jets of this wide block would be large.
  template <typename T>
  static T AbsoluteAngle(const NodeContext& node, const T* in, int i,
                         int derivative) {
    T sum = Constant<T>(0.0);
    for (int k = i; k >= 0; k = node.model->links()[k].parent) {
      for (int c = 0; c < 4; ++c) {
        sum += Scale(node.weights[derivative][c], in[4 * k + c]);
      }
    }
    return sum;
  }
};

// The elastic penalty pi s on the complementarity slack (linear).
struct ElasticPenalty {
  double penalty = 0.0;
  template <typename T>
  bool operator()(const T* in, T* value) const {
    *value = Scale(penalty, in[0]);
    return true;
  }
};

// A joint angle q[3 + j] at a node, for its limits: inputs are joint j's four
// control points (linear).
struct JointAngle {
  double weights[4] = {};
  template <typename T>
  bool operator()(const T* in, T* out) const {
    T sum = Scale(weights[0], in[0]);
    for (int k = 1; k < 4; ++k) sum += Scale(weights[k], in[k]);
    out[0] = sum;
    return true;
  }
};

}  // namespace walking
}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_FUNCTORS_H_
