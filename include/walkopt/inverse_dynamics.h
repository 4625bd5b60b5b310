// walkopt: inverse dynamics of a planar chain with an external force at its
// tip, templated on the scalar.
//
//   KinematicsData<T> data;
//   ComputeKinematics(model, q, qd, qdd, &data);
//   T tau[3 + PlanarModel::kMaxLinks];
//   InverseDynamics(model, data, lambda, tau);  // lambda: (lambda_x, lambda_y)
//
// computes the seed's eq. (1),
//   tau = M(q) qdd + V(q, qd) - sum_i J_i^T m_i g - J_tip^T lambda,
// with lambda the force the ground exerts on the tip's distal end (the swing
// ankle P4 of a biped), in N. tau has model.num_coordinates() entries:
// tau[0], tau[1] are the horizontal and normal ground reaction forces on the
// stance foot P0 (N), tau[2] the ground reaction torque about P0 (N m), and
// tau[3 + i] the torque that link i's parent exerts on it at its proximal
// joint (N m, counter-clockwise positive).
//
// The method is O(n): each link's point mass gets its d'Alembert force
// f_i = m_i (a_i + g e_y); the force and moment of every subtree are summed
// from the leaves to the root, and tau of a joint is the moment of its
// subtree about the joint (docs/model.md derives it). Pitfalls:
//  - With nothing between rot0 and the first joint, tau[2] == tau[3]: they
//    are the same moment (the seed's tau_3F = tau_1).
//  - data must come from ComputeKinematics with the same model; otherwise
//    (or for an invalid model) tau is NaN.
//  - A null lambda stands for zero.
#ifndef WALKOPT_INVERSE_DYNAMICS_H_
#define WALKOPT_INVERSE_DYNAMICS_H_

#include <cmath>

#include "walkopt/kinematics.h"
#include "walkopt/planar_model.h"
#include "walkopt/scalar.h"

namespace walkopt {

template <typename T>
void InverseDynamics(const PlanarModel& model, const KinematicsData<T>& data,
                     const T* lambda, T* tau) {
  constexpr int kRoot = PlanarModel::kNumRootCoordinates;
  const int n = model.num_links();
  if (data.num_links != n || !model.is_valid()) {
    for (int k = 0; k < model.num_coordinates(); ++k) {
      tau[k] = Constant<T>(std::nan(""));
    }
    return;
  }
  // Resultant force and moment about P0 of each link's subtree, seeded with
  // the link's own d'Alembert force (and the tip force on the tip link).
  Point2<T> force[PlanarModel::kMaxLinks];
  T moment[PlanarModel::kMaxLinks];
  const T g = Constant<T>(model.gravity());
  const Point2<T>& p0 = data.P[0];
  for (int i = 0; i < n; ++i) {
    const Link& link = model.links()[i];
    force[i] = {Scale(link.mass, data.Cdd[i].x),
                Scale(link.mass, data.Cdd[i].y + g)};
    moment[i] = Cross(Difference(data.C[i], p0), force[i]) +
                Scale(link.inertia, data.phidd[i]);
  }
  if (lambda != nullptr) {
    const int tip = model.tip_link();
    const Point2<T> external{lambda[0], lambda[1]};
    force[tip].x -= external.x;
    force[tip].y -= external.y;
    moment[tip] -= Cross(Difference(data.P[tip + 1], p0), external);
  }
  // Children have larger indices than parents: one backward sweep.
  Point2<T> root_force{T(), T()};
  T root_moment = T();
  for (int i = n - 1; i >= 0; --i) {
    const Point2<T> joint = Difference(data.P[model.proximal_point(i)], p0);
    tau[kRoot + i] = moment[i] - Cross(joint, force[i]);
    const int parent = model.links()[i].parent;
    Point2<T>& parent_force = parent < 0 ? root_force : force[parent];
    T& parent_moment = parent < 0 ? root_moment : moment[parent];
    parent_force.x += force[i].x;
    parent_force.y += force[i].y;
    parent_moment += moment[i];
  }
  tau[0] = root_force.x;
  tau[1] = root_force.y;
  tau[2] = root_moment;
}

// Kinematics and inverse dynamics in one call, for callers that need nothing
// else from the kinematics. `scratch` is overwritten.
template <typename T>
void InverseDynamics(const PlanarModel& model, const T* q, const T* qd,
                     const T* qdd, const T* lambda, T* tau,
                     KinematicsData<T>* scratch) {
  ComputeKinematics(model, q, qd, qdd, scratch);
  InverseDynamics(model, *scratch, lambda, tau);
}

}  // namespace walkopt

#endif  // WALKOPT_INVERSE_DYNAMICS_H_
