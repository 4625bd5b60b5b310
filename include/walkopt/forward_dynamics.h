// walkopt: the terms of M(q) qdd + h(q, qd) = tau + J_tip^T lambda, for
// double, and forward dynamics built on them.
//
//   Eigen::MatrixXd M;
//   Eigen::VectorXd h;
//   MassMatrix(model, q, &M);         // num_coordinates square
//   BiasForces(model, q, qd, &h);     // V(q, qd) - sum_i J_i^T m_i g
//   // locked[k]: coordinate k is held (qdd[k] = 0), e.g. a fixed root.
//   ForwardDynamics(model, q, qd, tau, lambda, locked, qdd);
//
// These are for tests, simulation and diagnostics; the optimization uses
// the O(n) InverseDynamics (inverse_dynamics.h) instead. M is assembled
// from the point-mass Jacobians, M = sum_i m_i J_i^T J_i + I_i Jphi_i^T
// Jphi_i, independently of InverseDynamics, which is what lets tests
// compare the two. Pitfall: M is only positive semi-definite whenever rot0
// and the first link's joint rotate the same bodies (the seed's chain);
// lock one of them.
#ifndef WALKOPT_FORWARD_DYNAMICS_H_
#define WALKOPT_FORWARD_DYNAMICS_H_

#include <Eigen/Core>
#include <vector>

#include "walkopt/planar_model.h"

namespace walkopt {

// Joint-space inertia matrix at q (num_coordinates entries). Resized.
void MassMatrix(const PlanarModel& model, const double* q, Eigen::MatrixXd* M);

// h(q, qd) = V(q, qd) - sum_i J_i^T m_i g: inverse dynamics at qdd = 0,
// lambda = 0. Resized.
void BiasForces(const PlanarModel& model, const double* q, const double* qd,
                Eigen::VectorXd* bias);

// Solves M qdd = tau + J_tip^T lambda - h for the coordinates that are not
// locked (locked ones get qdd = 0; their tau is then the constraint force
// and is not used). tau and lambda may be null (zero); locked may be empty
// (nothing locked) or have num_coordinates entries. False, with qdd
// untouched, for an invalid model, a locked vector of the wrong size, or a
// singular free block of M.
bool ForwardDynamics(const PlanarModel& model, const double* q,
                     const double* qd, const double* tau, const double* lambda,
                     const std::vector<bool>& locked, double* qdd);

// Kinetic energy 1/2 sum (m |v|^2 + I phid^2) and potential energy
// sum m g y of the point masses, J.
double KineticEnergy(const PlanarModel& model, const double* q,
                     const double* qd);
double PotentialEnergy(const PlanarModel& model, const double* q);

}  // namespace walkopt

#endif  // WALKOPT_FORWARD_DYNAMICS_H_
