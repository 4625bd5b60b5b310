// walkopt: positions, velocities and accelerations of a planar chain, its
// centre of mass and its angular momentum, templated on the scalar.
//
//   const PlanarModel model = PlanarModel::SeedBiped();
//   KinematicsData<double> data;
//   ComputeKinematics(model, q, qd, qdd, &data);   // 7 entries each
//   const Point2<double>& ankle = data.P[model.tip_link() + 1];  // P4
//   double hd = data.Hd_G;                          // dH_G/dt, N m
//
// q, qd and qdd have model.num_coordinates() entries, ordered (x0, y0, rot0,
// q_1 .. q_n) as in planar_model.h; SI units (m, rad, s, kg). The same call
// with T = ceres::Jet<double, N> (or a nested Jet) gives exact derivatives.
//
// KinematicsData has a fixed capacity (PlanarModel::kMaxLinks links) and
// never allocates, so it is cheap to build for any T. Pitfalls:
//  - Its size is about 150 scalars: ~2 kB for double but ~0.6 MB for a
//    nested Jet<Jet<double, 20>, 20>. Keep such a one on the heap (one per
//    thread, reused), not on the stack of a deep call.
//  - The model must be valid (PlanarModel::IsValid). For an invalid one
//    nothing is computed and num_links is 0; InverseDynamics and the tip
//    functions then return NaN, so the error cannot go unnoticed.
//  - A null qd (or qdd) stands for zeros.
//  - Only entries of existing links (and points P[0..n]) are meaningful.
#ifndef WALKOPT_KINEMATICS_H_
#define WALKOPT_KINEMATICS_H_

#include <cmath>

#include "walkopt/planar_model.h"
#include "walkopt/scalar.h"

namespace walkopt {

template <typename T>
struct KinematicsData {
  static constexpr int kMaxLinks = PlanarModel::kMaxLinks;
  static constexpr int kMaxPoints = kMaxLinks + 1;

  // Links filled by the last ComputeKinematics (0: nothing valid).
  int num_links = 0;

  // Per link i: absolute angle from +x, counter-clockwise, and its rates.
  T phi[kMaxLinks] = {};
  T phid[kMaxLinks] = {};
  T phidd[kMaxLinks] = {};
  T cos_phi[kMaxLinks] = {};
  T sin_phi[kMaxLinks] = {};

  // Joints: P[0] is the root P0, P[i + 1] the distal end of link i.
  Point2<T> P[kMaxPoints] = {};
  Point2<T> Pd[kMaxPoints] = {};
  Point2<T> Pdd[kMaxPoints] = {};

  // Point mass of link i.
  Point2<T> C[kMaxLinks] = {};
  Point2<T> Cd[kMaxLinks] = {};
  Point2<T> Cdd[kMaxLinks] = {};

  // Centre of mass of the whole chain.
  Point2<T> G = {};
  Point2<T> Gd = {};
  Point2<T> Gdd = {};

  // z angular momentum about G (point masses plus rotational inertia) and
  // its time derivative, kg m^2/s and N m.
  T H_G = T();
  T Hd_G = T();
};

namespace kinematics_internal {

template <typename T>
inline T EntryOrZero(const T* values, int k) {
  return values == nullptr ? T() : values[k];
}

// Position, velocity and acceleration of the point at distance `distance`
// along link i from its proximal joint point `a`.
template <typename T>
inline void PropagateAlongLink(const KinematicsData<T>& data, int i, int a,
                               double distance, Point2<T>* position,
                               Point2<T>* velocity, Point2<T>* acceleration) {
  const double d = distance;
  const T& c = data.cos_phi[i];
  const T& s = data.sin_phi[i];
  const T& w = data.phid[i];
  const T& wd = data.phidd[i];
  const T w2 = w * w;
  const T dw = Scale(d, w);
  position->x = data.P[a].x + Scale(d, c);
  position->y = data.P[a].y + Scale(d, s);
  // d/dt (c, s) = w (-s, c); d2/dt2 (c, s) = wd (-s, c) - w^2 (c, s).
  velocity->x = data.Pd[a].x - dw * s;
  velocity->y = data.Pd[a].y + dw * c;
  acceleration->x = data.Pdd[a].x - Scale(d, wd * s + w2 * c);
  acceleration->y = data.Pdd[a].y + Scale(d, wd * c - w2 * s);
}

template <typename T>
inline void ComputeLinkAngles(const PlanarModel& model, const T* q, const T* qd,
                              const T* qdd, KinematicsData<T>* data) {
  using std::cos;
  using std::sin;
  constexpr int kRoot = PlanarModel::kNumRootCoordinates;
  for (int i = 0; i < model.num_links(); ++i) {
    const int parent = model.links()[i].parent;
    const T base = parent < 0 ? q[2] : data->phi[parent];
    const T base_rate = parent < 0 ? EntryOrZero(qd, 2) : data->phid[parent];
    const T base_accel = parent < 0 ? EntryOrZero(qdd, 2) : data->phidd[parent];
    data->phi[i] = base + q[kRoot + i];
    data->phid[i] = base_rate + EntryOrZero(qd, kRoot + i);
    data->phidd[i] = base_accel + EntryOrZero(qdd, kRoot + i);
    data->cos_phi[i] = cos(data->phi[i]);
    data->sin_phi[i] = sin(data->phi[i]);
  }
}

template <typename T>
inline void ComputePoints(const PlanarModel& model, const T* q, const T* qd,
                          const T* qdd, KinematicsData<T>* data) {
  data->P[0] = {q[0], q[1]};
  data->Pd[0] = {EntryOrZero(qd, 0), EntryOrZero(qd, 1)};
  data->Pdd[0] = {EntryOrZero(qdd, 0), EntryOrZero(qdd, 1)};
  for (int i = 0; i < model.num_links(); ++i) {
    const Link& link = model.links()[i];
    const int a = model.proximal_point(i);
    PropagateAlongLink(*data, i, a, link.length, &data->P[i + 1],
                       &data->Pd[i + 1], &data->Pdd[i + 1]);
    PropagateAlongLink(*data, i, a, link.mass_position, &data->C[i],
                       &data->Cd[i], &data->Cdd[i]);
  }
}

template <typename T>
inline void ComputeCentreOfMass(const PlanarModel& model,
                                KinematicsData<T>* data) {
  Point2<T> g{T(), T()}, gd{T(), T()}, gdd{T(), T()};
  for (int i = 0; i < model.num_links(); ++i) {
    const double m = model.links()[i].mass;
    g.x += Scale(m, data->C[i].x);
    g.y += Scale(m, data->C[i].y);
    gd.x += Scale(m, data->Cd[i].x);
    gd.y += Scale(m, data->Cd[i].y);
    gdd.x += Scale(m, data->Cdd[i].x);
    gdd.y += Scale(m, data->Cdd[i].y);
  }
  const double inverse_mass = 1.0 / model.total_mass();
  data->G = {Scale(inverse_mass, g.x), Scale(inverse_mass, g.y)};
  data->Gd = {Scale(inverse_mass, gd.x), Scale(inverse_mass, gd.y)};
  data->Gdd = {Scale(inverse_mass, gdd.x), Scale(inverse_mass, gdd.y)};
}

// H_G = sum m (r - G) x v + I phid. Its derivative needs no velocity terms:
// sum m (v - Gd) x v = -Gd x sum m v = -Gd x M Gd = 0.
template <typename T>
inline void ComputeAngularMomentum(const PlanarModel& model,
                                   KinematicsData<T>* data) {
  T h = T(), hd = T();
  for (int i = 0; i < model.num_links(); ++i) {
    const Link& link = model.links()[i];
    const Point2<T> r = Difference(data->C[i], data->G);
    h += Scale(link.mass, Cross(r, data->Cd[i])) +
         Scale(link.inertia, data->phid[i]);
    hd += Scale(link.mass, Cross(r, data->Cdd[i])) +
          Scale(link.inertia, data->phidd[i]);
  }
  data->H_G = h;
  data->Hd_G = hd;
}

inline bool IsUsable(const PlanarModel& model) { return model.is_valid(); }

}  // namespace kinematics_internal

template <typename T>
void ComputeKinematics(const PlanarModel& model, const T* q, const T* qd,
                       const T* qdd, KinematicsData<T>* data) {
  namespace internal = kinematics_internal;
  data->num_links = 0;
  if (!internal::IsUsable(model)) return;
  internal::ComputeLinkAngles(model, q, qd, qdd, data);
  internal::ComputePoints(model, q, qd, qdd, data);
  internal::ComputeCentreOfMass(model, data);
  internal::ComputeAngularMomentum(model, data);
  data->num_links = model.num_links();
}

namespace kinematics_internal {

// Joint points only (no rates, no masses): what the tip functions need, in
// a few scalars rather than a whole KinematicsData.
template <typename T>
inline bool ComputeJointPositions(const PlanarModel& model, const T* q,
                                  Point2<T>* points) {
  using std::cos;
  using std::sin;
  if (!IsUsable(model)) return false;
  constexpr int kRoot = PlanarModel::kNumRootCoordinates;
  T phi[PlanarModel::kMaxLinks];
  points[0] = {q[0], q[1]};
  for (int i = 0; i < model.num_links(); ++i) {
    const Link& link = model.links()[i];
    phi[i] = (link.parent < 0 ? q[2] : phi[link.parent]) + q[kRoot + i];
    const Point2<T>& a = points[model.proximal_point(i)];
    points[i + 1] = {a.x + Scale(link.length, cos(phi[i])),
                     a.y + Scale(link.length, sin(phi[i]))};
  }
  return true;
}

}  // namespace kinematics_internal

// Position (x, y) of the tip: the distal end of model.tip_link(). NaN for an
// invalid model.
template <typename T>
void TipPosition(const PlanarModel& model, const T* q, T* position) {
  Point2<T> points[PlanarModel::kMaxLinks + 1];
  if (!kinematics_internal::ComputeJointPositions(model, q, points)) {
    position[0] = position[1] = Constant<T>(std::nan(""));
    return;
  }
  const Point2<T>& tip = points[model.tip_link() + 1];
  position[0] = tip.x;
  position[1] = tip.y;
}

// d(tip position)/dq, 2 x num_coordinates, row-major: jacobian[r * nc + c].
// Column rot0, and the column of every joint between P0 and the tip, is
// e_z x (P_tip - P_joint); the others are zero (a sparsity a caller can use:
// PlanarModel::InSubtree(tip_link, j)). NaN for an invalid model.
template <typename T>
void TipJacobian(const PlanarModel& model, const T* q, T* jacobian) {
  constexpr int kRoot = PlanarModel::kNumRootCoordinates;
  const int nc = model.num_coordinates();
  Point2<T> points[PlanarModel::kMaxLinks + 1];
  const bool ok = kinematics_internal::ComputeJointPositions(model, q, points);
  const T fill = ok ? T() : Constant<T>(std::nan(""));
  for (int k = 0; k < 2 * nc; ++k) jacobian[k] = fill;
  if (!ok) return;
  const int tip = model.tip_link();
  const Point2<T>& tip_point = points[tip + 1];
  jacobian[0] = Constant<T>(1.0);
  jacobian[nc + 1] = Constant<T>(1.0);
  const Point2<T> arm = Difference(tip_point, points[0]);
  jacobian[2] = -arm.y;
  jacobian[nc + 2] = arm.x;
  for (int j = 0; j < model.num_links(); ++j) {
    if (!model.InSubtree(tip, j)) continue;
    const Point2<T> r = Difference(tip_point, points[model.proximal_point(j)]);
    jacobian[kRoot + j] = -r.y;
    jacobian[nc + kRoot + j] = r.x;
  }
}

}  // namespace walkopt

#endif  // WALKOPT_KINEMATICS_H_
