#include "walkopt/forward_dynamics.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "walkopt/inverse_dynamics.h"
#include "walkopt/kinematics.h"

namespace walkopt {
namespace {

constexpr int kRoot = PlanarModel::kNumRootCoordinates;

// d(point mass of link k)/dq (2 x nc) and d(phi_k)/dq (1 x nc).
void MassJacobians(const PlanarModel& model, const KinematicsData<double>& data,
                   int k, Eigen::MatrixXd* position,
                   Eigen::RowVectorXd* angle) {
  const int nc = model.num_coordinates();
  position->setZero(2, nc);
  angle->setZero(nc);
  const Point2<double>& c = data.C[k];
  (*position)(0, 0) = 1.0;
  (*position)(1, 1) = 1.0;
  (*position)(0, 2) = -(c.y - data.P[0].y);
  (*position)(1, 2) = c.x - data.P[0].x;
  (*angle)(2) = 1.0;
  for (int j = 0; j < model.num_links(); ++j) {
    if (!model.InSubtree(k, j)) continue;
    const Point2<double>& joint = data.P[model.proximal_point(j)];
    (*position)(0, kRoot + j) = -(c.y - joint.y);
    (*position)(1, kRoot + j) = c.x - joint.x;
    (*angle)(kRoot + j) = 1.0;
  }
}

}  // namespace

void MassMatrix(const PlanarModel& model, const double* q, Eigen::MatrixXd* M) {
  const int nc = model.num_coordinates();
  M->setZero(nc, nc);
  KinematicsData<double> data;
  ComputeKinematics<double>(model, q, nullptr, nullptr, &data);
  if (data.num_links == 0) {
    M->setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  Eigen::MatrixXd position;
  Eigen::RowVectorXd angle;
  for (int k = 0; k < model.num_links(); ++k) {
    const Link& link = model.links()[k];
    MassJacobians(model, data, k, &position, &angle);
    *M += link.mass * position.transpose() * position +
          link.inertia * angle.transpose() * angle;
  }
}

void BiasForces(const PlanarModel& model, const double* q, const double* qd,
                Eigen::VectorXd* bias) {
  bias->resize(model.num_coordinates());
  KinematicsData<double> data;
  InverseDynamics<double>(model, q, qd, nullptr, nullptr, bias->data(), &data);
}

bool ForwardDynamics(const PlanarModel& model, const double* q,
                     const double* qd, const double* tau, const double* lambda,
                     const std::vector<bool>& locked, double* qdd) {
  const int nc = model.num_coordinates();
  if (!model.is_valid()) return false;
  if (!locked.empty() && static_cast<int>(locked.size()) != nc) return false;
  Eigen::MatrixXd M;
  Eigen::VectorXd bias;
  MassMatrix(model, q, &M);
  BiasForces(model, q, qd, &bias);
  Eigen::VectorXd rhs = -bias;
  if (tau != nullptr) rhs += Eigen::Map<const Eigen::VectorXd>(tau, nc);
  if (lambda != nullptr) {
    Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor> jacobian(2, nc);
    TipJacobian<double>(model, q, jacobian.data());
    rhs += jacobian.transpose() * Eigen::Vector2d(lambda[0], lambda[1]);
  }
  std::vector<int> free;
  for (int k = 0; k < nc; ++k) {
    if (locked.empty() || !locked[k]) free.push_back(k);
  }
  const int nf = static_cast<int>(free.size());
  Eigen::MatrixXd M_free(nf, nf);
  Eigen::VectorXd rhs_free(nf);
  for (int a = 0; a < nf; ++a) {
    rhs_free(a) = rhs(free[a]);
    for (int b = 0; b < nf; ++b) M_free(a, b) = M(free[a], free[b]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(M_free);
  if (llt.info() != Eigen::Success) return false;
  // A numerically singular block factors "successfully" with a tiny pivot.
  const Eigen::VectorXd pivots = llt.matrixLLT().diagonal();
  if (!(pivots.minCoeff() > 1e-7 * pivots.maxCoeff())) return false;
  const Eigen::VectorXd solution = llt.solve(rhs_free);
  for (int k = 0; k < nc; ++k) qdd[k] = 0.0;
  for (int a = 0; a < nf; ++a) qdd[free[a]] = solution(a);
  return true;
}

double KineticEnergy(const PlanarModel& model, const double* q,
                     const double* qd) {
  KinematicsData<double> data;
  ComputeKinematics<double>(model, q, qd, nullptr, &data);
  if (data.num_links == 0) return std::numeric_limits<double>::quiet_NaN();
  double energy = 0.0;
  for (int i = 0; i < model.num_links(); ++i) {
    const Link& link = model.links()[i];
    const Point2<double>& v = data.Cd[i];
    energy += 0.5 * link.mass * (v.x * v.x + v.y * v.y) +
              0.5 * link.inertia * data.phid[i] * data.phid[i];
  }
  return energy;
}

double PotentialEnergy(const PlanarModel& model, const double* q) {
  KinematicsData<double> data;
  ComputeKinematics<double>(model, q, nullptr, nullptr, &data);
  if (data.num_links == 0) return std::numeric_limits<double>::quiet_NaN();
  double energy = 0.0;
  for (int i = 0; i < model.num_links(); ++i) {
    energy += model.links()[i].mass * model.gravity() * data.C[i].y;
  }
  return energy;
}

}  // namespace walkopt
